#pragma once
/// \file body/kernel_state.hpp (internal)
/// A state as the 3D kernels read it, in plain arrays: the evaluator's (evaluator.cpp) and its
/// Jacobian's (pose_jacobian_kernel.cpp) frames both start from it, filled by one function.
#include <Eigen/Core>

#include "grft/body/evaluator.hpp"

namespace grft::detail {

struct KernelState {
  double R[9];                    ///< R_WB, row-major
  double p[3], v[3], w[3], q[3];  ///< p_WB, v_WB, w_WB, the torque's point
  double h, floor2;               ///< the free surface's height, the speed floor squared
  double under;                   ///< the underside weight the evaluation takes
};

/// The state of a call, q the torque's point and `under` the underside weight (the option, or
/// the law's own). Internal linkage: the evaluator's translation unit is compiled for the native
/// CPU, the Jacobian's wrapper is not, and each keeps its own copy.
static inline void fill_kernel_state(KernelState& s, const Pose& X, const Twist& V, const EvalOptions& opt,
                              const Eigen::Vector3d& q, double under) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) s.R[3 * r + c] = X.R_WB(r, c);
  for (int k = 0; k < 3; ++k) {
    s.p[k] = X.p_WB[k];
    s.v[k] = V.v_WB[k];
    s.w[k] = V.w_WB[k];
    s.q[k] = q[k];
  }
  s.h = opt.surface_z;
  s.floor2 = opt.speed_floor * opt.speed_floor;
  s.under = under;
}

}  // namespace grft::detail
