#pragma once
/// \file dem/contact.hpp
/// The paper's contact law (Ding, Gravish & Goldman, PRL 2011, "Experiment and simulation";
/// after Lee & Herrmann 1993) and what follows from it: the Hertz collision time that sets the
/// time step, and a binary collision integrated exactly as the DEM integrates it.
///
/// Normal force, with delta >= 0 the overlap and delta_dot its rate (> 0 while approaching):
///   F_n = max(0, k delta^{3/2} + G_n delta_dot delta^{1/2})
/// (the paper writes -G_n v_n delta^{1/2} with v_n the separation rate). ContactLaw::hooke
/// selects the linear (Hookean) normal law instead. The paper is silent on
/// two points, which grft fixes here: F_n is never attractive (clamped at 0 while the grains
/// separate fast), and the Coulomb force F_s = mu F_n opposing the slip velocity v_s at the
/// contact point is regularised as |v_s| -> 0:
///   F_s = -mu F_n v_s / max(|v_s|, v_reg),
/// i.e. full Coulomb above the named slip speed v_reg and a linear (viscous) law below it, so
/// the force is continuous and the explicit integration stays stable (its effective damping
/// mu F_n / v_reg must be resolved by the time step). There is no tangential spring.

#include <cmath>

namespace grft::dem {

/// Contact-law constants (SI). Defaults are the paper's.
struct ContactLaw {
  double k = 2.0e6;        ///< Hertz stiffness (kg s^-2 m^-1/2)
  double gn = 15.0;        ///< normal viscoelastic constant G_n (kg s^-1 m^-1/2)
  double mu_pp = 0.1;      ///< particle-particle friction
  double mu_pi = 0.27;     ///< particle-intruder friction (walls are frictionless)
  double slip_speed = 5e-3;  ///< v_reg: Coulomb regularisation speed (m/s), see file comment
  /// Hertz from the grains' material instead of the paper's one k: with E > 0 every contact has
  /// its own stiffness (4/3) E* sqrt(R*) (R* = r_i r_j / (r_i + r_j); E* = E / (2 (1 - nu^2))
  /// between two grains of the material, E / (1 - nu^2) against the rigid walls and intruder,
  /// taken flat there: R* = r_i), as LAMMPS's hertz/material and LIGGGHTS's hertz models. k is
  /// then the small-small pair's, for reports. 0: the paper's constant k.
  double youngs_modulus = 0.0;   ///< E (Pa)
  double poisson_ratio = 0.0;    ///< nu, in (-1, 0.5)
  /// The tangential law between grains: the paper's regularised Coulomb (above), or a history
  /// spring with a Coulomb cap (Cundall & Strack 1979; Mindlin's stiffness ratio): each contact
  /// keeps its tangential displacement xi, turned onto the tangent plane and advanced by the
  /// slip velocity every step; F_t = -(k_t xi + g_t v_t), k_t = tangential_ratio (3/2) k sqrt(delta)
  /// (the normal law's tangent stiffness times the ratio; Mindlin: 2 (1 - nu) / (2 - nu)),
  /// g_t = G_n sqrt(delta); if |F_t| > mu F_n it is scaled to mu F_n and xi reset to match.
  /// Grain-intruder contacts take the same spring with mu_pi and the grain's stiffness on the
  /// body (each contact continues its grain's spring of the last step whose normal is within
  /// kMergeAngle of its own, so a grain sliding over the flat internal edges of a face grid keeps
  /// it); walls are frictionless.
  bool history = false;
  double tangential_ratio = 6.0 / 7.0;  ///< Mindlin's 2 (1 - nu) / (2 - nu) at nu = 0.25
  /// Rolling resistance, the constant directional torque model (LIGGGHTS's `rolling_friction
  /// cdt`; Ai et al. 2011's model A), regularised as the Coulomb force is: on grain i of a
  /// contact with normal n,
  ///   M_r = -mu_roll R* F_e w_t / max(|w_t|, v_reg / R*),
  /// with F_e = k delta^{3/2} the elastic normal force, R* = r_i r_j / (r_i + r_j) (r_i against
  /// the intruder), w_t the relative angular velocity w_i - w_j (w_i - w_intruder) with its
  /// component along n removed (twisting is not resisted), and +M_r on j (on the intruder).
  /// Below the rolling speed R* |w_t| = v_reg the torque is viscous, so it is continuous and
  /// vanishes at rest. 0, the paper's law: the grains roll freely. Walls are frictionless and
  /// get none.
  double mu_roll = 0.0;
  /// false: the grains do not turn (their angular velocities are held at 0 and the torques act
  /// on nothing), so every contact slides: the controlled experiment that isolates the grains'
  /// rolling (docs/dem.md, "The paper's claims"). true, the paper's law: solid spheres that turn.
  bool grain_rotation = true;
  /// The Hookean normal law instead of Hertz's (Silbert et al. 2001's Hookean set, LAMMPS's
  /// gran/hooke/history, LIGGGHTS's hooke; the law most DEM studies start from):
  ///   F_n = max(0, k delta + G_n delta_dot),
  /// k then in N/m and G_n in kg/s, the same for every pair and the walls; the history spring's
  /// k_t = tangential_ratio k (the linear law's tangent stiffness times the ratio) and its damping
  /// G_n. Not with a material law (E, nu give Hertz's stiffness).
  bool hooke = false;

  /// Throws InputError naming the parameter unless k > 0, gn >= 0, mu >= 0, slip_speed > 0,
  /// E >= 0, nu in (-1, 0.5) when E > 0, tangential_ratio in (0, 2] and mu_roll in [0, 1], and
  /// the Hookean law without a material.
  void validate() const;
  bool material() const { return youngs_modulus > 0.0; }
  /// (4/3) E* of a grain-grain pair (r_j > 0) or of a grain on a wall (r_j = 0); 0 for the
  /// paper's law.
  double e_star_43(bool wall) const;
  /// The Hertz stiffness of a contact of radii r_i and r_j (r_j = 0: a wall or the intruder):
  /// k for the paper's law (and the Hookean one's spring constant), (4/3) E* sqrt(R*) for a
  /// material law.
  double pair_k(double r_i, double r_j) const;
  /// The normal law's power of the overlap under its damping, delta^{1/2} (Hertz) or 1 (Hooke):
  /// F_n = (k delta + G_n delta_dot) * overlap_factor(delta).
  double overlap_factor(double delta) const { return hooke ? 1.0 : std::sqrt(delta); }
  /// The normal law's tangent stiffness dF_e/d delta over k overlap_factor(delta), which the
  /// history spring's stiffness takes times tangential_ratio: 3/2 (Hertz) or 1 (Hooke).
  double tangent_factor() const { return hooke ? 1.0 : 1.5; }
};

/// F_n for overlap delta (m) and overlap rate delta_dot (m/s); 0 for delta <= 0. The law's k
/// (Hertz or Hooke).
double normal_force(const ContactLaw& law, double delta, double delta_dot);
/// The same with the contact's stiffness k (ContactLaw::pair_k); Hertz's law unless hooke.
double normal_force(double k, double gn, double delta, double delta_dot, bool hooke = false);
/// The elastic energy stored at overlap delta: (2/5) k delta^{5/2} (Hertz) or k delta^2 / 2.
double elastic_energy(double k, double delta, bool hooke);

/// Undamped Hertz collision of effective mass m_eff (kg) at approach speed v (m/s):
/// maximum overlap (5 m v^2 / 4 k)^{2/5} and duration 2 (delta_max / v) I, with
/// I = int_0^1 (1 - u^{5/2})^{-1/2} du = B(2/5, 1/2) / (5/2) = 1.4716...
struct HertzCollision {
  double max_overlap;   ///< m
  double duration;      ///< s
};
HertzCollision hertz_collision(double k, double m_eff, double v);
/// The undamped collision under `law`'s normal law with stiffness k: hertz_collision, or for the
/// Hookean law delta_max = v sqrt(m_eff / k) and duration pi sqrt(m_eff / k) (any speed).
HertzCollision undamped_collision(const ContactLaw& law, double k, double m_eff, double v);

/// Result of one head-on binary collision.
struct CollisionResult {
  double restitution;   ///< separation speed / approach speed
  double duration;      ///< contact time (s)
  double max_overlap;   ///< m
};

/// Head-on collision of effective mass m_eff approaching at v with the damped law, integrated
/// with the DEM's own velocity-Verlet step dt (s): what the DEM does for a grain pair.
CollisionResult collide_verlet(const ContactLaw& law, double m_eff, double v, double dt);

/// The same collision integrated independently: GSL's adaptive Runge-Kutta-Prince-Dormand
/// (8,9) on m_eff delta'' = -F_n(delta, delta') with relative and absolute error 1e-12, the
/// separation time found by bisection. The reference the DEM's collisions are tested against.
CollisionResult collide_ode(const ContactLaw& law, double m_eff, double v);

}  // namespace grft::dem
