#pragma once
/// \file body/evaluator.hpp
/// The real-time hot path: an evaluator built once from a shared immutable Surface and a
/// Medium3D; evaluate() allocates nothing, throws nothing, and calls no GSL or CGAL.
///
/// Frames and names (Drake style): X_WB = (R_WB, p_WB) is the body's pose in the world W;
/// v_WB, w_WB are the linear velocity of the body origin Bo and the angular velocity, both in
/// W. Each element's velocity is v_WB + w_WB x (c_W - p_WB) at its centroid. z is up; the free
/// surface is z = surface_z; depth = surface_z - z; elements above it feel nothing.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "grft/media/medium3d.hpp"
#include "grft/body/surface.hpp"

namespace grft {

struct Pose {
  Eigen::Matrix3d R_WB = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
};

struct Twist {
  Eigen::Vector3d v_WB = Eigen::Vector3d::Zero();  ///< velocity of the body origin (m/s), world
  Eigen::Vector3d w_WB = Eigen::Vector3d::Zero();  ///< angular velocity (rad/s), world
};

/// Status bits of one evaluation (never an exception on the hot path).
enum EvalFlags : std::uint32_t {
  kEvalOk = 0,
  kNonFiniteInput = 1u << 0,   ///< pose, twist or surface height not finite: the wrench is zero
  /// Some leading, submerged elements moved out of the horizontal (|v_z| > kHorizontalTolerance
  /// |v|, 0.57 deg) under a horizontal-only law (the plate table). They feel nothing: the
  /// wrench is that of the other elements (zero for a body pressed straight down), and
  /// Wrench3D::outside_model counts them. Li3D and Rft3D cover any motion.
  kOutsideModel = 1u << 1,
  kSpeedBelowFloor = 1u << 2,  ///< some elements were (nearly) at rest and felt nothing
  kBadRotation = 1u << 3,      ///< R_WB is not a rotation (kRotationTolerance, det <= 0): zero wrench
  kOverflow = 1u << 4,         ///< finite inputs gave a non-finite sum (values near 1e308): zero wrench
  kBadOption = 1u << 5,        ///< an option out of range (speed_floor < 0, lead_ramp not in [0, 1)): zero wrench
  /// The body has holes (accepted by SurfaceOptions::allow_open): the wrench is that of its
  /// faces as oriented, and the medium's reach into the body through the holes is not modelled.
  kOpenSurface = 1u << 6,
};

/// R_WB counts as a rotation when max |R^T R - I| <= kRotationTolerance and det R > 0. The
/// evaluator uses R as given (no re-orthonormalisation on the hot path), so a non-orthogonality
/// e moves normals, lever arms and hence the wrench by O(e) relative: 1e-4 keeps that at the
/// laws' own tabulation error (9.5e-5 for the plate table, 1.1e-4 for Li's speed fractions)
/// and accepts a rotation rebuilt from single-precision data (about 1e-7 off); a matrix
/// further off is a bug upstream, and gets a zero wrench with kBadRotation.
inline constexpr double kRotationTolerance = 1e-4;

/// Net force F (N) and torque M (N m) about `point`, in the world frame.
struct Wrench3D {
  Eigen::Vector3d F = Eigen::Vector3d::Zero();
  Eigen::Vector3d M = Eigen::Vector3d::Zero();
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  std::uint32_t flags = kEvalOk;
  int leading = 0;        ///< elements that were leading and (at least partly) submerged
  int clipped = 0;        ///< elements cut by the free surface
  int outside_model = 0;  ///< leading, submerged elements outside a horizontal-only law (no force; in `leading`)
  /// The same wrench about q: M_q = M_p + (p - q) x F.
  Wrench3D about(const Eigen::Vector3d& q) const;
};

struct EvalOptions {
  double surface_z = 0.0;
  /// World point for the torque; default the body origin p_WB.
  std::optional<Eigen::Vector3d> moment_point;
  /// Elements whose local speed is at or below this (m/s) feel nothing: the RFT stress depends
  /// on the direction of motion only, which is undefined at rest. Named regularisation.
  double speed_floor = 1e-9;
  /// Width w of a linear ramp of the leading weight in n . v_hat (dimensionless; 0: off). Off,
  /// each law's own rule applies (strict for the table and Li, n . v_hat > 1.4e-14; inclusive for
  /// the 3D-RFT, n . v_hat >= -1.4e-14), and a face's force jumps where n . v_hat crosses 0
  /// (a flat sole dragged with v_z = 0 or -1e-8 m/s). With w > 0 the force is continuous there:
  /// strict laws weigh an element by clamp(n . v_hat / w, 0, 1), inclusive laws by
  /// clamp(1 + n . v_hat / w, 0, 1) (LeadWeight); for controllers and optimisers. Its change
  /// against the rule is measured in docs/model.md. Must be finite, >= 0 and < 1.
  double lead_ramp = 0.0;
  /// The weight of a leading element that faces down (world n_z < 0): it carries this fraction
  /// of the law's force; 1 is the plain superposition. A correction for the shadow of the body
  /// above such elements (the paper's cylinder bottom, whose flow is obstructed by the body).
  /// Unset (the default): the law's own, default_underside_weight(medium), which the
  /// model-error benchmark chose per law on held-out cases (docs/model_error.md, "Shadowing"):
  /// 0.85 for a DEM generic table's whole plate (kDemWholeUndersideWeight), 1 for the others.
  /// Set: must be in (0, 1].
  std::optional<double> underside_weight;
};

/// The flags of a state before any element is looked at, the one rule evaluate() and
/// wrench_jacobian() share: kNonFiniteInput if the pose, twist, surface height, speed floor,
/// lead ramp, underside weight or moment point is not finite, else kBadOption if an option is
/// out of range, else
/// kBadRotation if R_WB is not a rotation, else kEvalOk. With
/// either flag both return a zero wrench (and zero derivatives), never an exception.
std::uint32_t state_flags(const Pose& X_WB, const Twist& V_WB, const EvalOptions& opt);

/// Rows of every derivative block: (F_x, F_y, F_z, M_x, M_y, M_z), world frame, N and N m.
using WrenchJacobianBlock = Eigen::Matrix<double, 6, 3>;

/// The wrench and its derivatives with respect to the pose and the twist (Evaluator::jacobian;
/// the blocks as in WrenchJacobian3D, gradient3d.hpp).
struct PoseTwistJacobian {
  Wrench3D wrench;
  WrenchJacobianBlock position;  ///< d/d p_WB (per m)
  /// d/d theta for R_WB = exp([theta]x) R_WB0 at theta = 0, p_WB held fixed: a small rotation
  /// about world-frame axes through the body origin (rad).
  WrenchJacobianBlock rotation;
  WrenchJacobianBlock velocity;  ///< d/d v_WB (per m/s)
  WrenchJacobianBlock omega;     ///< d/d w_WB (per rad/s)
};

class Evaluator {
 public:
  /// Per-thread scratch, sized for one evaluator's surface. Optional per-element output.
  class Workspace {
   public:
    /// Per-element world force (N) of the last evaluate() call (zero for inactive elements),
    /// by input index (Surface: the mesh's faces without the dropped ones).
    const std::vector<double>& fx() const { return fx_; }
    const std::vector<double>& fy() const { return fy_; }
    const std::vector<double>& fz() const { return fz_; }
    bool stores_elements() const { return store_; }

   private:
    friend class Evaluator;
    std::vector<double> fx_, fy_, fz_, scratch_;  // scratch_: the reordering to input index
    // pass 1: spans that may carry force, and spans of those near the free surface; 1 if the
    // cluster is proven wholly wet (by its box: Surface::cluster_box), else 0; and each
    // element's reach, its radius or 0 in a cluster proven wholly wet
    std::vector<std::size_t> run_begin_, run_end_, band_begin_, band_end_;
    std::vector<double> wet_cluster_, reach_;
    bool store_ = false;
    const Surface* surface_ = nullptr;  // the surface it was made for (evaluators may share it)
  };

  Evaluator(std::shared_ptr<const Surface> surface, Medium3D medium);

  /// Scratch for one thread; store_elements keeps per-element forces (for VTK output).
  Workspace make_workspace(bool store_elements = false) const;

  /// The wrench on the body. noexcept; no allocation; inputs that are not finite give a zero
  /// wrench with kNonFiniteInput set.
  Wrench3D evaluate(const Pose& X_WB, const Twist& V_WB, const EvalOptions& opt, Workspace& ws) const noexcept;

  /// The wrench and its derivatives with respect to the pose and the twist, from the hot
  /// path's own arithmetic: forward-mode dual numbers (the law on 6 tangents, the chain rule to
  /// the 12 of the pose and twist) through the same leading rule, lead ramp, normal slack, laws
  /// on their resampled tables, load and free-surface clip as evaluate(). The wrench is evaluate()'s: to rounding for a
  /// turning body or one moving out of the horizontal, to the laws' resampling error for a body translating
  /// horizontally (evaluate() then takes the motion-frame form of the law). The derivatives are exact within each table
  /// interval and one-sided where an element changes interval, leading state or wetness (gradient3d.hpp lists the laws'
  /// own kinks). Torque about opt.moment_point (fixed) or p_WB (moving with it), as wrench_jacobian. Flags as
  /// evaluate(); with kNonFiniteInput, kBadRotation, kBadOption or kOverflow every block is zero. noexcept, no
  /// allocation, one thread; its cost in evaluations per call: docs/performance.md (session 24).
  PoseTwistJacobian jacobian(const Pose& X_WB, const Twist& V_WB, const EvalOptions& opt) const noexcept;
  /// The same, and the derivatives with respect to every body-frame vertex coordinate of the
  /// mesh the surface was built from (shape optimisation; the columns of WrenchJacobian3D's
  /// `vertices`: x_0, y_0, z_0, x_1, ...), written into `vertices`, which must be 6 x 3
  /// Surface::mesh_vertices() (sized by the caller, so the call allocates nothing). A matrix of
  /// another size gets kBadOption and zero blocks. Each element's vertices move its normal,
  /// area, centroid and wet part; the slack of a float mesh's normals (Surface::slack) is held.
  PoseTwistJacobian jacobian(const Pose& X_WB, const Twist& V_WB, const EvalOptions& opt,
                             Eigen::Matrix<double, 6, Eigen::Dynamic>& vertices) const noexcept;

  /// Many states at once (a trajectory, or several bodies sharing this surface), on all cores
  /// (TBB). out must have room for n wrenches. surface_z: one free-surface height per state
  /// (n of them), or nullptr for opt.surface_z in every state. Allocates per-thread workspaces.
  void evaluate_batch(const Pose* X, const Twist* V, std::size_t n, const EvalOptions& opt, Wrench3D* out,
                      const double* surface_z = nullptr) const;

  const Surface& surface() const { return *surface_; }
  const Medium3D& medium() const { return medium_; }

 private:
  std::shared_ptr<const Surface> surface_;
  Medium3D medium_;
};

}  // namespace grft
