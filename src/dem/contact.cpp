#include "grft/dem/contact.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "grft/error.hpp"

namespace grft::dem {

void ContactLaw::validate() const {
  require_positive(k, "contact law k");
  require_non_negative(gn, "contact law G_n");
  require_non_negative(mu_pp, "contact law mu_pp");
  require_non_negative(mu_pi, "contact law mu_pi");
  require_positive(slip_speed, "contact law slip_speed (Coulomb regularisation speed, m/s)");
}

double normal_force(const ContactLaw& law, double delta, double delta_dot) {
  if (!(delta > 0.0)) return 0.0;
  const double s = std::sqrt(delta);
  const double f = law.k * delta * s + law.gn * delta_dot * s;
  return f > 0.0 ? f : 0.0;
}

HertzCollision hertz_collision(double k, double m_eff, double v) {
  require_positive(k, "Hertz stiffness k");
  require_positive(m_eff, "effective mass");
  require_positive(v, "impact speed");
  // (1/2) m v^2 = (2/5) k delta_max^{5/2}.
  const double dmax = std::pow(5.0 * m_eff * v * v / (4.0 * k), 0.4);
  // I = int_0^1 (1 - u^{5/2})^{-1/2} du = (2/5) B(2/5, 1/2) = (2/5) G(2/5) G(1/2) / G(9/10).
  const double I = 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  return {dmax, 2.0 * dmax / v * I};
}

CollisionResult collide_verlet(const ContactLaw& law, double m_eff, double v, double dt) {
  require_positive(m_eff, "effective mass");
  require_positive(v, "impact speed");
  require_positive(dt, "time step");
  // delta is the overlap, u = d delta / dt. Start at first touch, as the DEM's step does it:
  // half kick, drift, force at the new overlap and the predicted rate uh + (dt/2) a_old,
  // half kick with the new force.
  double delta = 0.0, u = v, a = 0.0, t = 0.0, dmax = 0.0;
  bool touched = false;
  const long max_steps = 100000000L;
  for (long s = 0; s < max_steps; ++s) {
    const double uh = u + 0.5 * dt * a;
    delta += dt * uh;
    t += dt;
    a = -normal_force(law, delta, uh + 0.5 * dt * a) / m_eff;
    u = uh + 0.5 * dt * a;
    if (delta > 0.0) touched = true;
    dmax = std::max(dmax, delta);
    if (touched && delta <= 0.0) {
      // Interpolate the crossing of delta = 0 within the last step.
      const double tc = t - (-delta) / std::max(std::abs(uh), std::numeric_limits<double>::min());
      return {-u / v, tc, dmax};
    }
  }
  throw NumericalError("collide_verlet: no separation after 1e8 steps (dt too small?)");
}

}  // namespace grft::dem
