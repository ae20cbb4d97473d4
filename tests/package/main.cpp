// Built against an installed grft through find_package: the lift order of the paper's rods.
#include <grft/grft.hpp>

int main() {
  using namespace grft;
  const Medium2D m = WedgeModel().to_table(1.0);
  const Placement2D at{0.04, 0.1};
  const double c = integrate(m, CrossSection::cylinder(0.0254).discretise(128), at).Fz;
  const double s = integrate(m, CrossSection::square(0.0254).discretise(128), at).Fz;
  const double h = integrate(m, CrossSection::half_cylinder(0.0254).discretise(128), at).Fz;
  return (c > s && s > 0 && 0 > h) ? 0 : 1;
}
