#include "grft/plane/adaptive2d.hpp"

#include <cmath>

#include "grft/error.hpp"
#include "../refine.hpp"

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
  // Three successive resolutions N, 2N, 4N (detail::refine): accept F_4N once d2 / |F_4N| <= tol
  // and d1 / d2 >= 2 (the asymptotic regime of a convergent method): the remaining error is
  // then about d2 / (r - 1) <= d2.
  const auto at = [&](int segments) { return integrate(medium, section.discretise(segments), where, opt); };
  const auto change = [](const Wrench2D& a, const Wrench2D& b) { return std::hypot(a.Fx - b.Fx, a.Fz - b.Fz); };
  const auto mag = [](const Wrench2D& w) { return std::hypot(w.Fx, w.Fz); };
  const auto f = detail::refine<Wrench2D>(at, change, mag, 16, max_segments, rel_tol, 1.0);
  r.wrench = f.value;
  r.segments = f.n;
  r.error_estimate = f.estimate;
  r.converged = f.converged;
  return r;
}

}  // namespace grft
