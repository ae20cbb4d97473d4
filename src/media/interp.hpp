#pragma once
// Private: a 1D monotone interpolant (Steffen's method) owning copies of its nodes.
#include <vector>

namespace grft::detail {

/// Steffen's (1990) monotone piecewise cubic through (x_i, y_i): C1, never overshoots the
/// data (each piece stays between its two end values), exact at the nodes. Needs >= 3 nodes
/// with strictly increasing x. GSL (gsl_interp_steffen) builds it once; the node slopes it
/// yields define each piece as a cubic Hermite polynomial, which is the same cubic, so
/// evaluation needs no GSL call, no allocation, and is O(1) on uniformly spaced nodes
/// (binary search otherwise). Thread-safe. Evaluation clamps x into [x_0, x_{n-1}]; callers
/// range-check first.
class SteffenInterp {
 public:
  SteffenInterp(std::vector<double> x, std::vector<double> y);
  double operator()(double x) const;
  /// dy/dx of the same piecewise cubic (continuous: the interpolant is C1); clamped x as above,
  /// so 0 outside [x_0, x_{n-1}] is not implied: the end piece's slope is returned there.
  double derivative(double x) const;
  double x_min() const { return x_.front(); }
  double x_max() const { return x_.back(); }

 private:
  std::vector<double> x_, y_, m_;
  bool uniform_ = false;
  double inv_h_ = 0;  // 1 / spacing when uniform
};

}  // namespace grft::detail
