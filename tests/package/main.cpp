// Built against an installed grft through find_package without components (and with CGAL
// hidden from CMake): the lift order of the paper's rods (grft::core), the same lift from the
// installed wedge table in grft_DATA_DIR, and a grain-grain collision's restitution from the
// DEM (grft::dem) against its independent ODE integration.
#include <grft/dem/contact.hpp>
#include <grft/grft.hpp>

#include <cmath>
#include <string>

int main() {
  using namespace grft;
  const Medium2D m = WedgeModel().to_table(1.0);
  const Placement2D at{0.04, 0.1};
  const double c = integrate(m, CrossSection::cylinder(0.0254).discretise(128), at).Fz;
  const Medium2D shipped = PlateTable::read_csv(std::string(GRFT_DATA_DIR) + "/tables/wedge_ding2011.csv");
  const double c2 = integrate(shipped, CrossSection::cylinder(0.0254).discretise(128), at).Fz;
  const double s = integrate(m, CrossSection::square(0.0254).discretise(128), at).Fz;
  const double h = integrate(m, CrossSection::half_cylinder(0.0254).discretise(128), at).Fz;
  const dem::ContactLaw law;
  const double m_eff = 1.746e-5, dt = dem::hertz_collision(law.k, m_eff, 0.5).duration / 40;
  const double e_dem = dem::collide_verlet(law, m_eff, 0.4, dt).restitution;
  const double e_ode = dem::collide_ode(law, m_eff, 0.4).restitution;
  // The shipped table is the wedge model tabulated every degree: the same lift to 1e-9.
  return (c > s && s > 0 && 0 > h && std::abs(c2 - c) <= 1e-9 * c && std::abs(e_dem - e_ode) < 1e-3 * e_ode) ? 0 : 1;
}
