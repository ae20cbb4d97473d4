// evaluate() allocates nothing: Eigen's runtime check plus a count of every operator new.
#define EIGEN_RUNTIME_NO_MALLOC
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <new>

#include "dem_fixtures.hpp"
#include "grft/dem/world.hpp"
#include "grft/body/evaluator.hpp"
#include "grft/plane/section.hpp"

#include <cmath>
#include "grft/media/wedge_model.hpp"
#include "grft/front/model.hpp"
#include "grft/grft_c.h"

#include <string>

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

TEST_CASE("evaluator: evaluate() and jacobian() allocate nothing, for every law, moving and rotating, clipped",
          "[evaluator][noalloc]") {
  auto surf = std::make_shared<const Surface>(primitives::sphere(0.02, 64, 33));
  const Generic3D generic(GenericTable::from_li2013(Li2013(), 15.0));
  for (const Medium3D& med : {Medium3D(PlateTable3D(WedgeModel().to_table(1.0))), Medium3D(Li3D()), Medium3D(Rft3D()),
                              Medium3D(generic)}) {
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
    // Its Jacobian (issue 36) too, with the vertex block in a matrix sized before.
    Eigen::internal::set_is_malloc_allowed(true);
    Eigen::Matrix<double, 6, Eigen::Dynamic> Jv(6, 3 * static_cast<Eigen::Index>(surf->mesh_vertices()));
    const long before_jacobian = g_news.load();
    Eigen::internal::set_is_malloc_allowed(false);
    PoseTwistJacobian J;
    for (int k = 0; k < 3; ++k) J = ev.jacobian(X, V, o);
    for (int k = 0; k < 2; ++k) J = ev.jacobian(X, V, o, Jv);
    Eigen::internal::set_is_malloc_allowed(true);
    CHECK(g_news.load() == before);
    CHECK(g_news.load() == before_jacobian);
    CHECK(w.clipped > 0);
    CHECK(Jv.norm() > 0);
    CHECK(w.F.norm() > 0);
    CHECK(J.wrench.clipped == w.clipped);
    CHECK(J.velocity.norm() > 0);
  }
}

TEST_CASE("C: grft_evaluate_ex allocates nothing, refusals of its options included (issue 37)", "[c][noalloc]") {
  // A good call, a struct not started from its _default (struct_size 0), one newer than the
  // library, and an underside weight out of range: each sets its flags and, for the refusals,
  // grft_last_error, without an operator new (the message is written into a fixed buffer).
  grft_evaluator* ev = grft_evaluator_sphere(0.02, 32, nullptr);
  REQUIRE(ev);
  const double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, p[3] = {0, 0, -0.03}, v[3] = {0.1, 0, 0}, w[3] = {0, 0, 0};
  grft_options good, zero, newer, weight;
  grft_options_default(&good);
  zero = good;
  zero.struct_size = 0;
  newer = good;
  newer.struct_size = sizeof(grft_options) + 8;
  weight = good;
  weight.underside_weight = 1.5;
  grft_wrench out;
  (void)grft_evaluate_ex(ev, R, p, v, w, &good, &out);  // warm: first-touch of the thread's buffer
  const long before = g_news.load();
  const int a = grft_evaluate_ex(ev, R, p, v, w, &good, &out);
  const double fx = out.force[0];
  const int b = grft_evaluate_ex(ev, R, p, v, w, &zero, &out);
  const long after = g_news.load();  // (the messages' strings are built after each count)
  const std::string msg_zero = grft_last_error();
  const long before2 = g_news.load();
  const int c = grft_evaluate_ex(ev, R, p, v, w, &newer, &out);
  const long after2 = g_news.load();
  const std::string msg_newer = grft_last_error();
  const long before3 = g_news.load();
  const int d = grft_evaluate_ex(ev, R, p, v, w, &weight, &out);
  const long after3 = g_news.load();
  const std::string msg_weight = grft_last_error();
#if GRFT_COUNT_NEW
  CHECK(after == before);
  CHECK(after2 == before2);
  CHECK(after3 == before3);
#endif
  CHECK(a == 0);
  CHECK(fx < 0);
  CHECK(b == GRFT_BAD_OPTION);
  CHECK(c == GRFT_BAD_OPTION);
  CHECK(d == GRFT_BAD_OPTION);
  CHECK(msg_zero.find("grft_options.struct_size is 0") != std::string::npos);
  CHECK(msg_newer.find("newer grft_c.h") != std::string::npos);
  CHECK(msg_weight.find(std::string("underside_weight ") + grft::kUndersideWeightRule + ", got 1.5") !=
        std::string::npos);
  grft_evaluator_free(ev);
}

TEST_CASE("dem: World::step allocates nothing once its lists have grown, rebuilds included", "[dem][noalloc]") {
  // A small column of grains falling onto the floor and a plate driven into it: contacts,
  // walls, the intruder and many neighbour-list rebuilds. One thread (the TBB arena is not used).
  // Both tangential laws: the history spring keeps springs on the pairs and on the intruder's
  // contacts (World::body_spring), whose lists must not grow once the run has sized them.
  const bool history = GENERATE(false, true);
  INFO((history ? "history spring" : "regularised Coulomb"));
  dem::Grains g;
  const dem::GrainSpec spec;
  for (int i = 0; i < 200; ++i) {
    const double r = i % 2 ? 1.7e-3 : 1.5e-3;
    g.add(0.01 + 0.0036 * (i % 20), 0.002 + 0.004 * ((i / 20) % 3), 0.003 + 0.0036 * (i / 20), r, spec.mass(2 * r));
  }
  dem::Numerics num;
  num.max_overlap = 0.05;
  dem::ContactLaw law;
  law.history = history;
  dem::World w(dem::Box{0.08, 0.012}, spec, law, num, std::move(g));
  auto plate = std::make_unique<dem::Intruder>(CrossSection::plate(0.01, 3.2e-4, 1.0));
  plate->position = {0.04, 0.045};   // above the column, driven down into it
  plate->velocity = {0.05, -0.5};
  plate->leading_normal = {std::sin(1.0), -std::cos(1.0)};
  w.set_intruder(std::move(plate));
  w.record_contacts(true);
  // First pass: lists, buffers and the contact record grow to the sizes this run needs. The
  // counted pass replays the same run from the same state (the DEM is deterministic), so any
  // allocation it makes is one the step makes every time, not growth.
  const dem::Grains start = w.grains();
  const Eigen::Vector2d p0 = w.intruder()->position;
  w.step(4000);
  const long rebuilds = w.rebuilds();
  w.grains_mut() = start;
  w.intruder()->position = p0;
  const long before = g_news.load();
  w.step(4000);
  const long after = g_news.load();  // read before any CHECK: Catch allocates
  CHECK(w.rebuilds() > rebuilds + 1);  // the counted steps include rebuilds
#if GRFT_COUNT_NEW
  CHECK(after == before);
#else
  (void)before;
  (void)after;
#endif
}

#if GRFT_COUNT_NEW
// (Not registered under the sanitizers, where operator new is not counted: the sleeping paths
// are exercised there by tests/dem/test_world_sleep.cpp.)
TEST_CASE("dem: World::step allocates nothing with sleeping grains, waking and extra pairs included",
          "[dem][noalloc]") {
  // A settled bed (tests/dem's small bed: about 600 grains) falls asleep; a grain dropped onto it
  // wakes grains between builds (their pairs with sleeping grains become extra pairs) and the
  // bed falls asleep again. The counted pass replays the same run from the same grains: every
  // list then has the capacity the run needs, whatever the order in which grains sleep and wake.
  dem::Grains g = test::small_bed().world->grains();
  double top = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) top = std::max(top, g.z[i] + g.r[i]);
  const double r = 1.6e-3;
  g.add(6 * dem::kPD, 1.8 * dem::kPD, top + 0.015, r, dem::GrainSpec{}.mass(2 * r));
  const dem::World& bed = *test::small_bed().world;
  dem::World w(bed.box(), bed.spec(), bed.law(), bed.numerics(), g);
  w.set_gravity(bed.gravity());
  dem::SleepRule rule;
  rule.speed = 0.02;
  rule.force = 3.0;  // low: the impact wakes grains between builds
  rule.margin = 2.0;
  w.set_sleep(rule);
  std::size_t asleep = 0;  // the most asleep at once
  for (int k = 0; k < 170; ++k) {  // the grain lands after about 15,800 steps
    w.step(100);
    asleep = std::max(asleep, w.asleep_count());
  }
  const long wakes = w.wakes();
  w.grains_mut() = g;
  const long before = g_news.load();
  for (int k = 0; k < 170; ++k) w.step(100);
  const long after = g_news.load();
  INFO("at most " << asleep << " of " << g.size() << " asleep in the first pass, " << wakes << " wakes");
  REQUIRE(asleep > g.size() / 2);  // not vacuous: the bed slept, and the impact woke grains
  REQUIRE(wakes > 0);
  CHECK(w.wakes() > wakes);  // the replay woke grains again
  CHECK(after == before);
}
#endif
