// Fuzz target: the real-time evaluator fed arbitrary poses, twists, surface heights and speed
// floors (raw doubles: NaN, inf, 1e308, denormals, non-rotations). It must not crash or throw,
// and it must never return a non-finite wrench.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "grft/body/evaluator.hpp"
#include "grft/media/wedge_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const auto surf = std::make_shared<const grft::Surface>(grft::primitives::sphere(0.02, 12, 7));
  static const grft::Evaluator evs[4] = {
      grft::Evaluator(surf, grft::PlateTable3D(grft::WedgeModel().to_table(5.0))), grft::Evaluator(surf, grft::Li3D()),
      grft::Evaluator(surf, grft::Rft3D()),
      grft::Evaluator(surf, grft::Generic3D(grft::GenericTable::from_li2013(grft::Li2013(), 30.0)))};
  double x[21] = {};
  std::memcpy(x, data, std::min(size, sizeof x));
  const int which = size > sizeof x ? data[sizeof x] % 4 : 0;
  const bool rotate = size > sizeof x + 1 && (data[sizeof x + 1] & 1);
  grft::Pose X;
  if (rotate)
    for (int k = 0; k < 9; ++k) X.R_WB(k / 3, k % 3) = x[k];
  X.p_WB = Eigen::Vector3d(x[9], x[10], x[11]);
  grft::Twist V;
  V.v_WB = Eigen::Vector3d(x[12], x[13], x[14]);
  V.w_WB = Eigen::Vector3d(x[15], x[16], x[17]);
  grft::EvalOptions o;
  o.surface_z = x[18];
  o.speed_floor = std::abs(x[19]);
  static thread_local grft::Evaluator::Workspace ws[4] = {evs[0].make_workspace(), evs[1].make_workspace(),
                                                         evs[2].make_workspace(), evs[3].make_workspace()};
  const grft::Wrench3D w = evs[which].evaluate(X, V, o, ws[which]);
  if (!w.F.allFinite() || !w.M.allFinite()) std::abort();
  return 0;
}
