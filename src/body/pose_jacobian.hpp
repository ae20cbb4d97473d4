#pragma once
/// \file body/pose_jacobian.hpp (internal)
/// The Jacobian kernel's plain-array interface (pose_jacobian_kernel.cpp, compiled for the
/// native CPU like the evaluator's kernels) and its caller, Evaluator::jacobian
/// (pose_jacobian.cpp, not: it fills Eigen fixed-size blocks, whose alignment a native build
/// may choose differently from its callers'). Tangent slots: 0-2 p_WB, 3-5 theta (a small
/// rotation about world axes through the body origin), 6-8 v_WB, 9-11 w_WB.
#include "grft/body/surface.hpp"
#include "grft/media/medium3d.hpp"
#include "kernel_state.hpp"

namespace grft::detail {

inline constexpr int kJacobianSlots = 12;

struct JacobianFrame : KernelState {
  double ramp;       // EvalOptions::lead_ramp
  bool fixed_point;  // the torque about a fixed world point (moment_point), else about p_WB
};

struct JacobianSums {
  // Per row (F_x, F_y, F_z, M_x, M_y, M_z): the value, then its 12 derivatives.
  double y[6][1 + kJacobianSlots] = {};
  int leading = 0, clipped = 0, outside = 0, slow = 0;
  /// In: 6 x 3 n_vertices, column-major and zeroed, for the derivatives with respect to the
  /// mesh's vertices (Surface::vertex_id), added into it; or null for none.
  double* vertices = nullptr;
};

void pose_jacobian_sweep(const Surface& S, const Medium3D& medium, const JacobianFrame& f, JacobianSums& out);

}  // namespace grft::detail
