#pragma once
/// \file media/wedge_model.hpp
/// The paper's granular wedge force-balance model (Ding, Gravish & Goldman, PRL 2011, section
/// "Force model", Fig. 5). Gives sigma(alpha) on the leading face of a plate; tau = mu_eff sigma.
///
/// Regime P (alpha >= alpha_vp), the flowing band bounded by the plate:
///   sigma = W/(l w) cos(beta) sin(psi + gamma_r) / sin(alpha - beta - psi - gamma_r)
/// Regime VP (alpha < alpha_vp), the wedge between the plate and a virtual plane at alpha_vp:
///   sigma = W/(w l) cos(beta) sin(psi + gamma_r) / sin(alpha_vp - beta' - psi - gamma_r)
///           * sin(alpha_vp - beta' - gamma_r) / sin(alpha - beta - gamma_r)
/// with W = c sin(alpha), beta = atan(mu_eff(alpha)), beta' = beta(alpha_vp), psi the mean flow
/// angle and gamma_r the angle of repose (internal friction tan gamma_r). The two agree at
/// alpha = alpha_vp, so sigma is continuous there.
///
/// For some parameters the denominators vanish or change sign; the model finds those angles
/// when it is built (invalid_intervals()) and refuses to evaluate there (DomainError), so it
/// never returns an infinite, NaN or negative stress.
#include <functional>
#include <string>
#include <vector>

#include "grft/media/plate_table.hpp"

namespace grft {

/// Effective plate friction mu_eff(alpha) = tau/sigma, alpha in radians.
using MuEffFunction = std::function<double(double alpha)>;

/// Named parameters of the wedge model; SI units, angles in radians.
struct WedgeParameters {
  double c_N;              ///< weight scale of the up-flow region, W = c sin(alpha) (N)
  double flow_angle;       ///< mean flow angle psi-bar of the up-flow band (rad)
  double repose_angle;     ///< the paper's gamma: angle of repose, internal friction tan() (rad)
  double alpha_vp;         ///< angle of the virtual plane, the P/VP regime boundary (rad)
  double plate_length_m;   ///< plate length l along its long axis (m)
  double plate_width_m;    ///< plate width w in the plane of motion (m)
  double depth_m;          ///< depth of the plate centre for which c holds: the table's d (m)
  double mu_pi;            ///< particle-intruder friction, used by the default mu_eff curve

  /// The paper's values: c = 5.7 N, psi = 44 deg, gamma = 13 deg, alpha_vp = 97 deg,
  /// l = 31.3 PD, w = 7.94 PD, d = 12.5 PD, mu_pi = 0.27, PD = 3.2 mm.
  static WedgeParameters ding2011();
};

/// Default mu_eff curve meeting the paper's statements (-mu_pi near 0, zero near 60 degrees,
/// +mu_pi above 135): a monotone C1 piecewise cubic Hermite through (0, -mu_pi, slope 0),
/// (60 deg, 0, slope mu_pi/67.5 per degree), (135 deg, +mu_pi, slope 0), constant beyond 135.
double default_mu_eff(double alpha, double mu_pi);

/// mu_eff taken from a plate table (tau/sigma at its rows with sigma > 0, interpolated by
/// Steffen's method, held constant beyond the first and last such rows).
MuEffFunction mu_eff_from_table(const PlateTable& table);

class WedgeModel {
 public:
  /// A range of alpha (radians) where the model is not valid, and why.
  struct Interval {
    double lo, hi;
    std::string reason;
  };
  enum class Regime { VP, P };

  /// Validates parameters (InputError naming the parameter) and scans [0, pi] for angles where
  /// a denominator is <= 0. An empty mu_eff uses default_mu_eff(., p.mu_pi).
  explicit WedgeModel(const WedgeParameters& p = WedgeParameters::ding2011(), MuEffFunction mu_eff = {});

  const WedgeParameters& parameters() const { return p_; }
  const std::vector<Interval>& invalid_intervals() const { return invalid_; }
  bool valid_at(double alpha) const;
  /// Human-readable list of the invalid intervals (in degrees), or "valid on [0, 180] deg".
  std::string validity_report() const;

  Regime regime(double alpha) const { return alpha >= p_.alpha_vp ? Regime::P : Regime::VP; }
  double weight(double alpha) const;   ///< W(alpha) = c sin(alpha) (N)
  double mu_eff(double alpha) const;   ///< the friction curve in use
  /// Normal stress (Pa); throws DomainError where the model is invalid or alpha outside [0, pi].
  double sigma(double alpha) const;
  double tau(double alpha) const;      ///< mu_eff(alpha) * sigma(alpha) (Pa)

  /// Samples the model at alpha = 0, step, ..., 180 degrees (step must divide 180 into whole
  /// steps) into a PlateTable with source "wedge" and every parameter in its metadata.
  /// Throws DomainError listing the invalid intervals if the model is not valid everywhere.
  PlateTable to_table(double step_deg = 1.0) const;

 private:
  WedgeParameters p_;
  MuEffFunction mu_;
  bool default_mu_;
  std::vector<Interval> invalid_;
  double denominator(double alpha) const;  // the sign-deciding factor at alpha
};

}  // namespace grft
