#include "grft/body/adaptive3d.hpp"

#include <memory>

#include "grft/error.hpp"
#include "../refine.hpp"

namespace grft {

AdaptiveResult3D evaluate_to_tolerance(const std::function<TriMesh(int)>& mesh_at, const Medium3D& medium,
                                       const Pose& X_WB, const Twist& V_WB, const EvalOptions& opt, double rel_tol,
                                       int start, int max_resolution) {
  require_positive(rel_tol, "tolerance");
  require(rel_tol < 1.0, "tolerance must be below 1 (a relative error)");
  require(start >= 1 && max_resolution >= 4 * start, "resolution range: start >= 1 and max_resolution >= 4 start");
  std::size_t elements = 0;  // of the last mesh evaluated: the accepted one
  const auto at = [&](int n) {
    const Evaluator ev(std::make_shared<const Surface>(mesh_at(n)), medium);
    auto ws = ev.make_workspace();
    elements = ev.surface().size();
    return ev.evaluate(X_WB, V_WB, opt, ws);
  };
  const auto change = [](const Wrench3D& a, const Wrench3D& b) { return (a.F - b.F).norm(); };
  const auto mag = [](const Wrench3D& w) { return w.F.norm(); };
  const auto f = detail::refine<Wrench3D>(at, change, mag, start, max_resolution, rel_tol, 2.0);
  AdaptiveResult3D r;
  r.wrench = f.value;
  r.resolution = f.n;
  r.elements = elements;
  r.error_estimate = f.estimate;
  r.converged = f.converged;
  return r;
}

}  // namespace grft
