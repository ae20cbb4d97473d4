#pragma once
// Private: a 1D monotone interpolant (GSL's Steffen method) owning copies of its nodes.
#include <memory>
#include <vector>

#include <gsl/gsl_interp.h>

namespace grft::detail {

/// Steffen's (1990) monotone piecewise cubic through (x_i, y_i): C1, never overshoots the
/// data (each piece stays between its two end values), exact at the nodes. Needs >= 3 nodes
/// with strictly increasing x. Evaluation outside [x_0, x_{n-1}] is the caller's to prevent.
/// Thread-safe to evaluate concurrently (no shared accelerator).
class SteffenInterp {
 public:
  SteffenInterp(std::vector<double> x, std::vector<double> y);
  SteffenInterp(const SteffenInterp&) = delete;
  SteffenInterp& operator=(const SteffenInterp&) = delete;
  ~SteffenInterp();
  double operator()(double x) const;
  double derivative(double x) const;
  double x_min() const { return x_.front(); }
  double x_max() const { return x_.back(); }

 private:
  std::vector<double> x_, y_;
  gsl_interp* interp_ = nullptr;
};

}  // namespace grft::detail
