#include "grft/adaptive2d.hpp"

#include <cmath>

#include "grft/error.hpp"

namespace grft {

AdaptiveResult2D integrate_to_tolerance(const Medium2D& medium, const CrossSection& section, const Placement2D& where,
                                        double rel_tol, const Options2D& opt, int max_segments) {
  require_positive(rel_tol, "tolerance");
  require(rel_tol < 1.0, "tolerance must be below 1 (a relative error)");
  require(max_segments >= 32, "max_segments must be at least 32");
  AdaptiveResult2D r;
  if (section.is_polygonal()) {
    r.wrench = integrate(medium, section.discretise(3), where, opt);
    r.converged = true;
    return r;
  }
  // Three successive resolutions N, 2N, 4N: changes d1 = |F_2N - F_N|, d2 = |F_4N - F_2N|.
  // Accept F_4N once d2 <= tol and the ratio r = d1 / d2 >= 2 (the asymptotic regime of a
  // convergent method): the remaining error is then about d2 / (r - 1) <= d2.
  const auto change = [](const Wrench2D& a, const Wrench2D& b) { return std::hypot(a.Fx - b.Fx, a.Fz - b.Fz); };
  int n = 16;
  Wrench2D w0 = integrate(medium, section.discretise(n), where, opt);
  Wrench2D w1 = integrate(medium, section.discretise(2 * n), where, opt);
  while (4 * n <= max_segments) {
    const Wrench2D w2 = integrate(medium, section.discretise(4 * n), where, opt);
    const double mag = std::hypot(w2.Fx, w2.Fz);
    const double d1 = change(w1, w0), d2 = change(w2, w1);
    r.wrench = w2;
    r.segments = 4 * n;
    r.error_estimate = mag > 0.0 ? d2 / mag : 0.0;
    if (mag == 0.0 || (r.error_estimate <= rel_tol && d2 <= 0.5 * d1)) {
      r.converged = true;
      return r;
    }
    w0 = w1;
    w1 = w2;
    n *= 2;
  }
  return r;
}

}  // namespace grft
