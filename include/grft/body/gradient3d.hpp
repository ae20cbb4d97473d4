#pragma once
/// \file body/gradient3d.hpp
/// Derivatives of the 3D wrench for optimisation and control: with respect to the pose, the
/// twist and every vertex of a fixed-topology mesh, by forward-mode automatic differentiation
/// (Eigen's AutoDiffScalar, 21 derivatives per element: 12 pose and twist, 9 for the element's
/// own vertices, scattered into the mesh's vertex columns).
///
/// What is differentiated: the evaluator's sum (the same leading test, centroid velocity,
/// exact free-surface clip, exact lever arm) with each law in its exact form: the plate table
/// through its Steffen interpolant at the angle alpha (not the hot path's resampled grid), Li
/// 2013 with its exact speed fractions (tanh, atanh), a generic table through its own Hermite
/// interpolant (not the hot path's bilinear grid) with the same exact speed fractions, the
/// 3D-RFT as on the hot path. The value returned therefore differs from Evaluator::evaluate by
/// the resampling error only (table about 1e-6, Li about 1e-7 relative, a generic table within
/// Generic3D::kResampleBound; 3D-RFT to rounding).
///
/// Non-smooth places (docs/embedding.md), where the derivative returned is one-sided:
/// - the leading switch: an element whose n . v crosses the grazing tolerance adds or removes
///   a finite force (a jump); the gradient is that of the current leading set;
/// - the free surface: the submerged integral of depth is C1 in the vertices (no kink);
/// - table rows: the Steffen interpolant is C1, so the derivative is continuous; a generic
///   table's Hermite interpolant is C1 as well, across its fold lines included;
/// - the 3D-RFT quadrant rule (n_z = 0 or n . r = 0) jumps, and its friction cap has a kink
///   (C0): the derivative of the active branch;
/// - Li 2013's gamma fold at a vertical element velocity, and the choice of e2 for a vertical
///   normal (both jumps of the law itself);
/// - a zero-derivative convention for |n_h| at a vertical normal (sqrt at 0).
#include <Eigen/Core>

#include "grft/body/evaluator.hpp"
#include "grft/media/medium3d.hpp"
#include "grft/body/trimesh.hpp"

namespace grft {

struct WrenchJacobian3D {
  Wrench3D wrench;                 ///< the value (exact laws; counts and flags as the evaluator's)
  WrenchJacobianBlock position;    ///< d/d p_WB (per m)
  /// d/d theta for R_WB = exp([theta]x) R_WB0 at theta = 0, p_WB held fixed: a small rotation
  /// theta (rad) about world-frame axes through the body origin (the body turns about its own
  /// origin; p_WB is a separate variable). Not a rotation about the world origin, which would
  /// move the body origin too (tests/c/test_c_refusals.cpp tells the two apart).
  WrenchJacobianBlock rotation;
  WrenchJacobianBlock velocity;  ///< d/d v_WB (per m/s)
  WrenchJacobianBlock omega;     ///< d/d w_WB (per rad/s)
  /// d/d (x_0, y_0, z_0, x_1, ...) of the body-frame vertices: 6 x 3 n_vertices; empty when
  /// not asked for.
  Eigen::Matrix<double, 6, Eigen::Dynamic> vertices;
};

/// Value and derivatives of the wrench on `mesh` (body frame) at the given state, under the
/// evaluator's conventions (Evaluator::evaluate, EvalOptions). The torque is about
/// opt.moment_point when given (a fixed world point), else about p_WB (which then moves with
/// the position). A state evaluate() flags (state_flags: non-finite pose, twist or options, R_WB
/// not a rotation) gives the same flag with a zero wrench and zero derivatives; a bad mesh
/// (empty, a face index out of range, a non-finite vertex) throws InputError. Faces of zero
/// area carry no force (as in Surface). Every face given is integrated: the body checks
/// Surface makes (closed, outward, inner shells left out) are not repeated here, so pass the
/// faces an evaluator of the same mesh uses, body_faces(mesh) (surface.hpp), as the C API and
/// Python do. Not for the hot path: it allocates (the vertex block)
/// and costs some 170-230 times an evaluate() call (5-6.5 ms on a 10,000-element sphere, one
/// core; grft_bench_evaluator BM_jacobian); it runs on all cores (TBB).
WrenchJacobian3D wrench_jacobian(const TriMesh& mesh, const Medium3D& medium, const Pose& X_WB, const Twist& V_WB,
                                 const EvalOptions& opt = EvalOptions(), bool vertex_derivatives = true);

}  // namespace grft
