// evaluate() allocates nothing: Eigen's runtime check plus a count of every operator new.
#define EIGEN_RUNTIME_NO_MALLOC
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <new>

#include "grft/evaluator.hpp"
#include "grft/wedge_model.hpp"

namespace {
std::atomic<long> g_news{0};
}
// Under AddressSanitizer the runtime owns operator new; replacing it there trips ASan's
// alloc-dealloc checks. The count is proven in the release run; ASan still runs Eigen's check.
#if defined(__SANITIZE_ADDRESS__)
#define GRFT_COUNT_NEW 0
#else
#define GRFT_COUNT_NEW 1
#endif
#if GRFT_COUNT_NEW
void* operator new(std::size_t n) {
  ++g_news;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#endif

using namespace grft;

TEST_CASE("evaluator: evaluate() allocates nothing, for every law, moving and rotating, clipped", "[evaluator][noalloc]") {
  auto surf = std::make_shared<const Surface>(primitives::sphere(0.02, 64, 33));
  for (const Medium3D& med : {Medium3D(PlateTable3D(WedgeModel().to_table(1.0))), Medium3D(Li3D()), Medium3D(Rft3D())}) {
    const Evaluator ev(surf, med);
    auto ws = ev.make_workspace(true);
    Pose X;
    X.p_WB = Eigen::Vector3d(0.0, 0.0, -0.005);  // crossing the surface: the clip path runs
    Twist V;
    V.v_WB = Eigen::Vector3d(0.1, 0.02, 0.0);
    V.w_WB = Eigen::Vector3d(0.0, 0.0, 1.5);
    EvalOptions o;
    o.moment_point = Eigen::Vector3d(0.1, 0, 0);
    const long before = g_news.load();
    Eigen::internal::set_is_malloc_allowed(false);
    Wrench3D w;
    for (int k = 0; k < 10; ++k) w = ev.evaluate(X, V, o, ws);
    Eigen::internal::set_is_malloc_allowed(true);
    CHECK(g_news.load() == before);
    CHECK(w.clipped > 0);
    CHECK(w.F.norm() > 0);
  }
}
