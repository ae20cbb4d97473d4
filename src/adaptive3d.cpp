#include "grft/adaptive3d.hpp"

#include <memory>

#include "grft/error.hpp"

namespace grft {

AdaptiveResult3D evaluate_to_tolerance(const std::function<TriMesh(int)>& mesh_at, const Medium3D& medium,
                                       const Pose& X_WB, const Twist& V_WB, const EvalOptions& opt, double rel_tol,
                                       int start, int max_resolution) {
  require_positive(rel_tol, "tolerance");
  require(rel_tol < 1.0, "tolerance must be below 1 (a relative error)");
  require(start >= 1 && max_resolution >= 4 * start, "resolution range: start >= 1 and max_resolution >= 4 start");
  const auto at = [&](int n, std::size_t* elements) {
    const Evaluator ev(std::make_shared<const Surface>(mesh_at(n)), medium);
    auto ws = ev.make_workspace();
    if (elements) *elements = ev.surface().size();
    return ev.evaluate(X_WB, V_WB, opt, ws);
  };
  AdaptiveResult3D r;
  int n = start;
  Wrench3D w0 = at(n, nullptr), w1 = at(2 * n, nullptr);
  while (4 * n <= max_resolution) {
    const Wrench3D w2 = at(4 * n, &r.elements);
    const double mag = w2.F.norm(), d1 = (w1.F - w0.F).norm(), d2 = (w2.F - w1.F).norm();
    r.wrench = w2;
    r.resolution = 4 * n;
    r.error_estimate = mag > 0.0 ? 2.0 * d2 / mag : 0.0;
    if (mag == 0.0 || (r.error_estimate <= rel_tol && (d2 <= 0.5 * d1 || d2 <= 1e-12 * mag))) {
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
