#include "interp.hpp"

#include <gsl/gsl_interp.h>

#include <gsl/gsl_errno.h>

#include "grft/error.hpp"
#include "gsl_support.hpp"

namespace grft::detail {

SteffenInterp::SteffenInterp(std::vector<double> x, std::vector<double> y)
    : x_(std::move(x)), y_(std::move(y)) {
  gsl_quiet();
  interp_ = gsl_interp_alloc(gsl_interp_steffen, x_.size());
  if (!interp_) throw NumericalError("gsl_interp_alloc(steffen) failed: need >= 3 nodes");
  const int st = gsl_interp_init(interp_, x_.data(), y_.data(), x_.size());
  if (st != GSL_SUCCESS) {
    gsl_interp_free(interp_);
    gsl_check(st, "gsl_interp_init(steffen)");
  }
}

SteffenInterp::~SteffenInterp() { gsl_interp_free(interp_); }

double SteffenInterp::operator()(double x) const {
  return gsl_interp_eval(interp_, x_.data(), y_.data(), x, nullptr);
}

double SteffenInterp::derivative(double x) const {
  return gsl_interp_eval_deriv(interp_, x_.data(), y_.data(), x, nullptr);
}

}  // namespace grft::detail
