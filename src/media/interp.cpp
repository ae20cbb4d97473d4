#include "interp.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "grft/error.hpp"
#include "../gsl_support.hpp"

namespace grft::detail {

SteffenInterp::SteffenInterp(std::vector<double> x, std::vector<double> y)
    : x_(std::move(x)), y_(std::move(y)), m_(x_.size()) {
  gsl_quiet();
  if (x_.size() < 3 || x_.size() != y_.size()) throw NumericalError("Steffen interpolation needs >= 3 nodes");
  std::unique_ptr<gsl_interp, void (*)(gsl_interp*)> in(gsl_interp_alloc(gsl_interp_steffen, x_.size()),
                                                         gsl_interp_free);
  if (!in) throw NumericalError("gsl_interp_alloc(steffen) failed");
  gsl_check(gsl_interp_init(in.get(), x_.data(), y_.data(), x_.size()), "gsl_interp_init(steffen)");
  for (std::size_t i = 0; i < x_.size(); ++i) {
    double d = 0;
    gsl_check(gsl_interp_eval_deriv_e(in.get(), x_.data(), y_.data(), x_[i], nullptr, &d), "Steffen slope");
    m_[i] = d;
  }
  const double h = (x_.back() - x_.front()) / static_cast<double>(x_.size() - 1);
  uniform_ = true;
  for (std::size_t i = 0; i < x_.size() && uniform_; ++i)
    uniform_ = std::abs(x_[i] - (x_.front() + h * static_cast<double>(i))) <= 1e-12 * (std::abs(x_.back()) + h);
  inv_h_ = 1.0 / h;
}

double SteffenInterp::operator()(double x) const {
  const std::size_t n = x_.size();
  x = std::min(std::max(x, x_.front()), x_.back());
  std::size_t i;
  if (uniform_) {
    i = static_cast<std::size_t>((x - x_.front()) * inv_h_);
    if (i > n - 2) i = n - 2;
    // Rounding can put x just across a node: step to the interval that holds it.
    if (x < x_[i] && i > 0) --i;
    else if (x > x_[i + 1] && i + 2 < n) ++i;
  } else {
    i = static_cast<std::size_t>(std::upper_bound(x_.begin(), x_.end(), x) - x_.begin());
    i = i == 0 ? 0 : std::min(i - 1, n - 2);
  }
  const double h = x_[i + 1] - x_[i], t = (x - x_[i]) / h, u = 1.0 - t;
  const double y0 = y_[i], y1 = y_[i + 1];
  if (t >= 1.0) return y1;
  // Hermite form y0 + (y1 - y0) s(t) + h (m0 t u^2 - m1 t^2 u): exactly constant on a flat piece.
  const double p = y0 + (y1 - y0) * (t * t * (3.0 - 2.0 * t)) + h * t * u * (m_[i] * u - m_[i + 1] * t);
  // Steffen's pieces stay between their end values; the clamp only removes rounding excursions.
  return std::min(std::max(p, std::min(y0, y1)), std::max(y0, y1));
}

double SteffenInterp::derivative(double x) const {
  const std::size_t n = x_.size();
  x = std::min(std::max(x, x_.front()), x_.back());
  std::size_t i = static_cast<std::size_t>(std::upper_bound(x_.begin(), x_.end(), x) - x_.begin());
  i = i == 0 ? 0 : std::min(i - 1, n - 2);
  const double h = x_[i + 1] - x_[i], t = (x - x_[i]) / h, u = 1.0 - t;
  // d/dx of y0 + (y1 - y0)(3t^2 - 2t^3) + h (m0 t u^2 - m1 t^2 u), t = (x - x0)/h, u = 1 - t:
  // (y1 - y0) 6 t u / h + m0 (u^2 - 2 t u) - m1 (2 t u - t^2).
  const double ds = 6.0 * t * u / h;
  const double dq = m_[i] * (u * u - 2.0 * t * u) - m_[i + 1] * (2.0 * t * u - t * t);
  return (y_[i + 1] - y_[i]) * ds + dq;
}

}  // namespace grft::detail
