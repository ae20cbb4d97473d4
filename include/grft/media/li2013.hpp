#pragma once
/// \file media/li2013.hpp
/// Li, Zhang & Goldman, Science 339:1408 (2013), "A terradynamics of legged locomotion on
/// granular media": the generic stress per unit depth on a small plate, as a 9-coefficient
/// Fourier fit in the attack angle beta and the intrusion angle gamma, times a medium scale zeta.
///
///   alpha_z = A00 + A10 cos 2b + B11 sin(2b + g) + B01 sin g + B-11 sin(g - 2b)
///   alpha_x = C11 cos(2b + g) + C01 cos g + C-11 cos(g - 2b) + D10 sin 2b
///
/// Li's frame: beta is the plate's angle from horizontal, gamma the velocity's angle from
/// horizontal (positive downward); at gamma = 0 the plate moves toward -x_Li, so alpha_x > 0 is
/// drag. The map to grft's convention (motion +x, plate angle alpha) is in horizontal_per_depth
/// and is the only place it is made: beta = alpha folded into [-pi/2, pi/2], gamma = 0,
/// f_x = -zeta alpha_x, f_z = zeta alpha_z.
#include <array>

#include "grft/media/plate_table.hpp"

namespace grft {

struct Li2013Coefficients {
  double A00, A10, B11, B01, Bm11, C11, C01, Cm11, D10;  ///< dimensionless (scaled by zeta)
  /// The published generic coefficients (N/cm^3 for zeta = 1): alpha_z(0, pi/2) = 1.
  static Li2013Coefficients generic();
};

/// What a leading element does where the law pulls its face outward (f . n > 0, n the outward
/// normal): `allowed` sums the law as published; `clipped` removes the outward normal part, so
/// the normal stress is clipped to zero in tension and the tangential part is kept:
/// f -> f - max(f . n, 0) n (continuous in n and v). Li 2013's default is `clipped`, by the DEM
/// (docs/model_error.md, "Tension on faces"): on the model-error benchmark's 13 two-dimensional
/// cases, split in two halves, it lowers the mean error from 43.3% to 34.2% (half A) and from
/// 45.5% to 38.9% (half B). Dropping the whole element in tension (normal and friction) did as
/// well on half B and worse on half A (36.3%), and it jumps where f . n crosses 0.
enum class TensionRule { allowed, clipped };
/// The rule's name as every front end spells it: "clipped" or "allowed".
inline const char* tension_name(TensionRule r) { return r == TensionRule::clipped ? "clipped" : "allowed"; }

class Li2013 {
 public:
  /// zeta: the medium's scale in N/m^3 (its own alpha_z(0, pi/2)). The default 0.33 N/cm^3 is
  /// the value used for glass beads by Treers et al. 2021.
  static constexpr double kZetaGlassBeads = 0.33e6;

  explicit Li2013(double zeta_N_per_m3 = kZetaGlassBeads,
                  const Li2013Coefficients& c = Li2013Coefficients::generic(),
                  TensionRule tension = TensionRule::clipped);

  /// (alpha_x, alpha_z) in Li's frame, dimensionless, at any beta and gamma (radians): gamma is
  /// folded into [-pi/2, pi/2] by the mirror beta -> -beta, gamma -> +-pi - gamma,
  /// alpha_x -> -alpha_x; beta into [-pi/2, pi/2] by +-pi (the fit is pi-periodic in beta).
  std::array<double, 2> generic(double beta, double gamma) const;

  /// Stress per unit depth (N/m^3) in grft's frame, (f_x, f_z), on a leading element with
  /// plate angle alpha in [0, pi] (outward normal (sin alpha, -cos alpha)), moving horizontally
  /// along +x; under the tension rule.
  std::array<double, 2> horizontal_per_depth(double alpha) const;
  /// The same for any plate angle alpha and direction gamma (Li's angle, positive downward):
  /// zeta (-alpha_x, alpha_z)(alpha, gamma), under the tension rule.
  std::array<double, 2> per_depth(double alpha, double gamma) const;
  TensionRule tension() const { return tension_; }

  /// Samples the horizontal-motion law into a plate table at reference depth d (source
  /// li2013): sigma = -f . n, tau = f . t with f = (f_x, f_z) * d, every step_deg degrees.
  PlateTable to_table(double depth_m, double step_deg = 1.0) const;

  double zeta() const { return zeta_; }
  const Li2013Coefficients& coefficients() const { return c_; }

 private:
  double zeta_;
  Li2013Coefficients c_;
  TensionRule tension_;
};

/// f - max(f . n, 0) n for the outward normal n = (sin alpha, -cos alpha) when `rule` clips, f
/// otherwise: the 2D form of TensionRule::clipped.
std::array<double, 2> apply_tension_rule(TensionRule rule, double alpha, std::array<double, 2> f);

/// Folds (beta, gamma) in radians into Li's domain [-pi/2, pi/2]^2: gamma beyond +-pi/2 by the
/// mirror x -> -x (beta -> -beta, gamma -> +-pi - gamma), then beta by the plate's period pi.
/// Returns the sign alpha_x takes: -1 after a mirror, else 1.
double fold_generic(double& beta, double& gamma);

}  // namespace grft
