// Evaluator::jacobian: the state's checks and flags as evaluate()'s, the kernel
// (pose_jacobian_kernel.cpp: forward-mode dual numbers through the evaluator's own per-element
// arithmetic), and its sums into Eigen blocks. Not compiled for the native CPU (see
// pose_jacobian.hpp).
#include <cmath>

#include "grft/body/evaluator.hpp"
#include "pose_jacobian.hpp"

namespace grft {

namespace {
PoseTwistJacobian run(const Surface& surface, const Medium3D& medium, const Pose& X, const Twist& V,
                      const EvalOptions& opt, double* vertices);
}  // namespace

PoseTwistJacobian Evaluator::jacobian(const Pose& X, const Twist& V, const EvalOptions& opt) const noexcept {
  return run(*surface_, medium_, X, V, opt, nullptr);
}

PoseTwistJacobian Evaluator::jacobian(const Pose& X, const Twist& V, const EvalOptions& opt,
                                      Eigen::Matrix<double, 6, Eigen::Dynamic>& vertices) const noexcept {
  if (vertices.cols() != static_cast<Eigen::Index>(3 * surface_->mesh_vertices())) {
    PoseTwistJacobian J;
    J.wrench.point = opt.moment_point.value_or(X.p_WB);
    for (auto* b : {&J.position, &J.rotation, &J.velocity, &J.omega}) b->setZero();
    vertices.setZero();
    J.wrench.flags |= kBadOption;
    return J;
  }
  vertices.setZero();
  PoseTwistJacobian J = run(*surface_, medium_, X, V, opt, vertices.data());
  if (J.wrench.flags & (kNonFiniteInput | kBadRotation | kBadOption | kOverflow)) vertices.setZero();
  else if (!vertices.allFinite()) {
    vertices.setZero();
    J.wrench.F.setZero();
    J.wrench.M.setZero();
    for (auto* b : {&J.position, &J.rotation, &J.velocity, &J.omega}) b->setZero();
    J.wrench.flags |= kOverflow;
  }
  return J;
}

namespace {
PoseTwistJacobian run(const Surface& surface, const Medium3D& medium, const Pose& X, const Twist& V,
                      const EvalOptions& opt, double* vertices) {
  PoseTwistJacobian J;
  J.wrench.point = opt.moment_point.value_or(X.p_WB);
  for (auto* b : {&J.position, &J.rotation, &J.velocity, &J.omega}) b->setZero();
  if (const std::uint32_t bad = state_flags(X, V, opt)) {
    J.wrench.flags |= bad;
    return J;
  }
  if (!(V.w_WB.squaredNorm() > 0.0) && !(V.v_WB.norm() > opt.speed_floor)) {
    J.wrench.flags |= kSpeedBelowFloor;  // at rest: nothing carries force (as evaluate())
    return J;
  }
  detail::JacobianFrame f;
  detail::fill_kernel_state(f, X, V, opt, J.wrench.point,
                            opt.underside_weight.value_or(default_underside_weight(medium)));
  f.ramp = opt.lead_ramp;
  f.fixed_point = opt.moment_point.has_value();
  detail::JacobianSums s;
  s.vertices = vertices;
  detail::pose_jacobian_sweep(surface, medium, f, s);
  bool finite = true;
  WrenchJacobianBlock* blocks[4] = {&J.position, &J.rotation, &J.velocity, &J.omega};
  for (int r = 0; r < 6; ++r) {
    (r < 3 ? J.wrench.F[r] : J.wrench.M[r - 3]) = s.y[r][0];
    for (int b = 0; b < 4; ++b)
      for (int c = 0; c < 3; ++c) (*blocks[b])(r, c) = s.y[r][1 + 3 * b + c];
    for (double x : s.y[r]) finite = finite && std::isfinite(x);
  }
  if (!finite) {
    J.wrench.F.setZero();
    J.wrench.M.setZero();
    for (auto* b : blocks) b->setZero();
    J.wrench.flags |= kOverflow;
    return J;
  }
  J.wrench.leading = s.leading;
  J.wrench.clipped = s.clipped;
  J.wrench.outside_model = s.outside;
  if (s.outside) J.wrench.flags |= kOutsideModel;
  if (s.slow) J.wrench.flags |= kSpeedBelowFloor;
  if (surface.open()) J.wrench.flags |= kOpenSurface;
  return J;
}
}  // namespace

}  // namespace grft
