#pragma once
/// \file body/adaptive3d.hpp
/// An error target as an input in 3D: the cheapest resolution of a parametric body (a
/// primitive) whose estimated discretisation error of |F| is below a relative tolerance, by
/// successive refinement. Builds meshes and evaluators: a set-up call, not for the hot path.
#include <functional>

#include "grft/body/evaluator.hpp"
#include "grft/body/trimesh.hpp"

namespace grft {

struct AdaptiveResult3D {
  Wrench3D wrench;             ///< at the chosen resolution
  int resolution = 0;          ///< the value passed to mesh_at for the result
  std::size_t elements = 0;    ///< its element count
  double error_estimate = 0;   ///< estimated relative error of |F|
  bool converged = false;      ///< false if max_resolution was reached first
};

/// mesh_at(n) gives the body at resolution n (segments around a curved primitive, cells along a
/// box edge; the element count grows with n). Doubles n from `start`: with three successive
/// results F_n, F_2n, F_4n and changes d1 = |F_2n - F_n|, d2 = |F_4n - F_2n|, F_4n is accepted
/// once the estimate 2 d2 / |F_4n| <= rel_tol and either d1 / d2 >= 2 (a convergent method in
/// its asymptotic regime: the remaining error is about d2 / (d1/d2 - 1) <= d2) or
/// d2 <= 1e-12 |F_4n| (exact bodies, such as a translating box, converge at once). The factor 2
/// over the 2D rule (adaptive2d.hpp) is a safety factor: in 3D a leading boundary that cuts
/// across facets makes the convergence first order with a ratio that wanders about 2 (measured
/// on a tilted cylinder: true error 1.07 d2), where d2 alone is not a bound. A test checks that
/// the estimate bounds the true error on the primitives against the quadrature references.
/// A zero force (body out of the medium, at rest) is exact: estimate 0. Refinement stops with
/// converged = false at max_resolution. Throws InputError for a bad tolerance or range.
AdaptiveResult3D evaluate_to_tolerance(const std::function<TriMesh(int)>& mesh_at, const Medium3D& medium,
                                       const Pose& X_WB, const Twist& V_WB, const EvalOptions& opt, double rel_tol,
                                       int start = 16, int max_resolution = 2048);

}  // namespace grft
