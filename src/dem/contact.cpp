#include "grft/dem/contact.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "grft/error.hpp"

namespace grft::dem {

void ContactLaw::validate() const {
  require_positive(k, "contact law k");
  require(std::isfinite(youngs_modulus) && youngs_modulus >= 0.0,
          "contact law Young's modulus must be >= 0 Pa (0: the paper's k)");
  require(!material() || (std::isfinite(poisson_ratio) && poisson_ratio > -1.0 && poisson_ratio < 0.5),
          "contact law Poisson's ratio must be in (-1, 0.5)");
  require(std::isfinite(tangential_ratio) && tangential_ratio > 0.0 && tangential_ratio <= 2.0,
          "contact law tangential_ratio (k_t over the normal tangent stiffness) must be in (0, 2]");
  require_non_negative(gn, "contact law G_n");
  require_non_negative(mu_pp, "contact law mu_pp");
  require_non_negative(mu_pi, "contact law mu_pi");
  require_positive(slip_speed, "contact law slip_speed (Coulomb regularisation speed, m/s)");
  require(std::isfinite(mu_roll) && mu_roll >= 0.0 && mu_roll <= 1.0,
          "contact law mu_roll (rolling resistance) must be in [0, 1] (0: the paper's law, free rolling)");
  require(!(hooke && material()),
          "contact law: the Hookean normal law takes its spring constant k (N/m); a Young's modulus gives Hertz's "
          "stiffness: give one or the other");
}

double normal_force(const ContactLaw& law, double delta, double delta_dot) {
  return normal_force(law.k, law.gn, delta, delta_dot, law.hooke);
}

double normal_force(double k, double gn, double delta, double delta_dot, bool hooke) {
  if (!(delta > 0.0)) return 0.0;
  const double s = hooke ? 1.0 : std::sqrt(delta);
  const double f = k * delta * s + gn * delta_dot * s;
  return f > 0.0 ? f : 0.0;
}

double ContactLaw::e_star_43(bool wall) const {
  if (!material()) return 0.0;
  const double e1 = youngs_modulus / (1.0 - poisson_ratio * poisson_ratio);
  return 4.0 / 3.0 * (wall ? e1 : 0.5 * e1);
}

double ContactLaw::pair_k(double r_i, double r_j) const {
  if (!material()) return k;
  return r_j > 0.0 ? e_star_43(false) * std::sqrt(r_i * r_j / (r_i + r_j)) : e_star_43(true) * std::sqrt(r_i);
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

double elastic_energy(double k, double delta, bool hooke) {
  if (!(delta > 0.0)) return 0.0;
  return hooke ? 0.5 * k * delta * delta : 0.4 * k * delta * delta * std::sqrt(delta);
}

HertzCollision undamped_collision(const ContactLaw& law, double k, double m_eff, double v) {
  if (!law.hooke) return hertz_collision(k, m_eff, v);
  require_positive(k, "Hooke stiffness k");
  require_positive(m_eff, "effective mass");
  require_positive(v, "impact speed");
  const double w = std::sqrt(k / m_eff);
  return {v / w, 3.14159265358979323846 / w};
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
