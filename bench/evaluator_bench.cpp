// Hot-path speed: a 10,000-element sphere (r = 2 cm), centre on the free surface (half
// submerged), moving horizontally, one core, double precision. For each model: grft's
// evaluator against a straightforward per-element-trigonometry version of the same law,
// timed in the same run; time per element is reported as the counter "per_element".
// Model 3 is the shipped DEM generic table (Generic3D); BM_motion times every law but the
// plate table in three motions. BM_face_order: the same sphere with its faces shuffled or reordered (issue 17's
// target). Also the batch call (64 states) on 1 and 2 threads, and BM_speedup: grft and the straightforward wrench
// alternated within each iteration (the ratio least exposed to the shared machine's drifts).
//   build/release/bench/grft_bench_evaluator --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <random>

#include "grft/body/gradient3d.hpp"
#include "straightforward.hpp"

namespace {
using namespace grft;

const TriMesh& sphere_mesh() {
  static const TriMesh m = primitives::sphere(0.02, 100, 51);
  return m;
}
const std::shared_ptr<const Surface>& sphere() {
  static const auto s = std::make_shared<const Surface>(sphere_mesh());
  return s;
}
const PlateTable& table() {
  static const PlateTable t = WedgeModel().to_table(1.0);
  return t;
}
// The shipped DEM generic table (model 3): Li's decomposition with a measured table instead of
// Li's series.
const Generic3D& generic() {
  static const Generic3D g(
      GenericTable::read_csv(std::string(GRFT_SOURCE_DIR) + "/data/tables/generic_glass_ding2011.csv"));
  return g;
}
Medium3D medium(int m) {
  if (m == 0) return PlateTable3D(table());
  if (m == 1) return Li3D();
  if (m == 3) return generic();
  return Rft3D();
}
void per_element(benchmark::State& st) {
  st.counters["per_element"] =
      benchmark::Counter(static_cast<double>(sphere()->size()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// The sphere's faces in another order: range(1) = 0 as generated (rings), 1 shuffled
// (a fixed seed), 2 reversed within each ring and rings interleaved (every other ring first).
// The evaluator clusters its elements from their geometry, so the order should not matter
// (issue 17: within 15% of the best order's ns/element).
const std::shared_ptr<const Surface>& sphere_in_order(int order) {
  static std::shared_ptr<const Surface> s[3];
  if (!s[order]) {
    TriMesh m = sphere_mesh();
    if (order == 1) {
      std::mt19937 g(5);
      std::shuffle(m.faces.begin(), m.faces.end(), g);
    } else if (order == 2) {
      const std::size_t ring = 2 * 100, n = m.faces.size();
      std::vector<std::array<int, 3>> f;
      for (int pass = 0; pass < 2; ++pass)
        for (std::size_t r0 = pass * ring; r0 < n; r0 += 2 * ring)
          for (std::size_t i = std::min(n, r0 + ring); i-- > r0;) f.push_back(m.faces[i]);
      m.faces = f;
    }
    s[order] = std::make_shared<const Surface>(m);
  }
  return s[order];
}

void BM_face_order(benchmark::State& st) {
  const auto& S = sphere_in_order(static_cast<int>(st.range(1)));
  const Evaluator ev(S, medium(static_cast<int>(st.range(0))));
  auto ws = ev.make_workspace();
  Pose X;
  Twist V;
  V.v_WB = Eigen::Vector3d(0.1, 0.0, 0.0);
  for (auto _ : st) benchmark::DoNotOptimize(ev.evaluate(X, V, {}, ws));
  st.counters["per_element"] = benchmark::Counter(
      static_cast<double>(S->size()), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_grft(benchmark::State& st) {
  const Evaluator ev(sphere(), medium(static_cast<int>(st.range(0))));
  auto ws = ev.make_workspace();
  Pose X;
  Twist V;
  V.v_WB = Eigen::Vector3d(0.1, 0.0, 0.0);
  for (auto _ : st) benchmark::DoNotOptimize(ev.evaluate(X, V, {}, ws));
  per_element(st);
}

// Every law in three motions of the same half-submerged sphere: range(1) = 0 horizontal (the
// motion-frame kernel), 1 moving 45 degrees down, 2 translating and spinning (both the general
// kernel, where each element's direction gamma differs for the table lookups). The generic
// table's target (issue 19): at Li's cost, at most 2 ns per element.
// BM_motion's motions: 0 horizontal, 1 45 degrees down, 2 translating and spinning.
Twist motion_twist(int motion) {
  Twist V;
  V.v_WB = motion == 1 ? Eigen::Vector3d(0.0707, 0.0, -0.0707) : Eigen::Vector3d(0.1, 0.0, 0.0);
  if (motion == 2) V.w_WB = Eigen::Vector3d(0.5, -2.0, 1.0);
  return V;
}
void BM_motion(benchmark::State& st) {
  const Evaluator ev(sphere(), medium(static_cast<int>(st.range(0))));
  auto ws = ev.make_workspace();
  Pose X;
  const Twist V = motion_twist(static_cast<int>(st.range(1)));
  for (auto _ : st) benchmark::DoNotOptimize(ev.evaluate(X, V, {}, ws));
  per_element(st);
}

// Two evaluators timed alternately within every iteration (4 evaluations each), so that the
// shared machine's drifts fall on both: counters `a` and `b` (ns per element) and their ratio.
void alternate(benchmark::State& st, const Evaluator& ea, const Evaluator& eb, const Twist& V, const char* a,
               const char* b) {
  using clock = std::chrono::steady_clock;
  auto wa = ea.make_workspace(), wb = eb.make_workspace();
  const Pose X;
  double ta = 0, tb = 0;
  for (auto _ : st) {
    const auto t0 = clock::now();
    for (int r = 0; r < 4; ++r) benchmark::DoNotOptimize(ea.evaluate(X, V, {}, wa));
    const auto t1 = clock::now();
    for (int r = 0; r < 4; ++r) benchmark::DoNotOptimize(eb.evaluate(X, V, {}, wb));
    const auto t2 = clock::now();
    ta += std::chrono::duration<double, std::nano>(t1 - t0).count() / 4;
    tb += std::chrono::duration<double, std::nano>(t2 - t1).count() / 4;
  }
  const double per = static_cast<double>(st.iterations()) * static_cast<double>(sphere()->size());
  st.counters[a] = ta / per;
  st.counters[b] = tb / per;
  st.counters["ratio"] = ta / tb;
}

// The generic table against Li 2013 (the baseline: "at Li's cost"), alternated within
// every iteration so that the shared machine's drifts fall on both: counters generic and li
// (ns per element) and their ratio. range(0) the motion, as BM_motion.
void BM_generic_vs_li(benchmark::State& st) {
  const Evaluator eg(sphere(), medium(3)), el(sphere(), medium(1));
  Twist V;
  const int motion = static_cast<int>(st.range(0));
  V.v_WB = motion == 1 ? Eigen::Vector3d(0.0707, 0.0, -0.0707) : Eigen::Vector3d(0.1, 0.0, 0.0);
  if (motion == 2) V.w_WB = Eigen::Vector3d(0.5, -2.0, 1.0);
  alternate(st, eg, el, V, "generic", "li");
}

// Li 2013 with its default tension rule (clipped) against the law as published (allowed),
// alternated as BM_generic_vs_li: the rule's cost on the hot path. range(0) the motion.
void BM_li_tension(benchmark::State& st) {
  const Evaluator ec(sphere(), Li3D()),
      ea(sphere(), Li3D(Li2013(Li2013::kZetaGlassBeads, Li2013Coefficients::generic(), TensionRule::allowed)));
  Twist V;
  V.v_WB = st.range(0) == 1 ? Eigen::Vector3d(0.0707, 0.0, -0.0707) : Eigen::Vector3d(0.1, 0.0, 0.0);
  alternate(st, ec, ea, V, "clipped", "allowed");
}

// The straightforward version of the same law: range(0) the model, range(1) = 1 with the torque
// too (grft's outputs), 0 the force alone.
void BM_straightforward(benchmark::State& st) {
  const auto els = bench::elements_of(*sphere());
  const double p[3] = {0, 0, 0}, v[3] = {0.1, 0, 0};
  const int m = static_cast<int>(st.range(0));
  const bool torque = st.range(1) != 0;
  const bench::TableNaive tn{&table()};
  const bench::LiNaive ln;
  const bench::RftNaive rn;
  for (auto _ : st) {
    if (torque) {
      const auto w = m == 0   ? bench::wrench(els, p, v, tn)
                     : m == 1 ? bench::wrench(els, p, v, ln)
                              : bench::wrench(els, p, v, rn);
      benchmark::DoNotOptimize(w);
    } else {
      const Eigen::Vector3d F = m == 0   ? bench::drag(els, p, v, tn)
                                : m == 1 ? bench::drag(els, p, v, ln)
                                         : bench::drag(els, p, v, rn);
      benchmark::DoNotOptimize(F);
    }
  }
  per_element(st);
}

// grft, the straightforward wrench and the straightforward force alternated within every
// iteration, so that the machine's drifts (other tenants) fall on all alike: counters grft,
// straightforward (the wrench) and force_only (ns per element), and the ratios speedup and
// speedup_force. range(0) the model.
void BM_speedup(benchmark::State& st) {
  using clock = std::chrono::steady_clock;
  const int m = static_cast<int>(st.range(0));
  const Evaluator ev(sphere(), medium(m));
  auto ws = ev.make_workspace();
  Pose X;
  Twist V;
  V.v_WB = Eigen::Vector3d(0.1, 0.0, 0.0);
  const auto els = bench::elements_of(*sphere());
  const double p[3] = {0, 0, 0}, v[3] = {0.1, 0, 0};
  const bench::TableNaive tn{&table()};
  const bench::LiNaive ln;
  const bench::RftNaive rn;
  constexpr int kGrftCalls = 8;  // the baseline is ~10x slower: comparable time per side
  double tg = 0, ts = 0, tf = 0;
  for (auto _ : st) {
    const auto t0 = clock::now();
    for (int r = 0; r < kGrftCalls; ++r) benchmark::DoNotOptimize(ev.evaluate(X, V, {}, ws));
    const auto t1 = clock::now();
    const auto w = m == 0   ? bench::wrench(els, p, v, tn)
                   : m == 1 ? bench::wrench(els, p, v, ln)
                            : bench::wrench(els, p, v, rn);
    benchmark::DoNotOptimize(w);
    const auto t2 = clock::now();
    const auto F = m == 0   ? bench::drag(els, p, v, tn)
                   : m == 1 ? bench::drag(els, p, v, ln)
                            : bench::drag(els, p, v, rn);
    benchmark::DoNotOptimize(F);
    const auto t3 = clock::now();
    tg += std::chrono::duration<double, std::nano>(t1 - t0).count() / kGrftCalls;
    ts += std::chrono::duration<double, std::nano>(t2 - t1).count();
    tf += std::chrono::duration<double, std::nano>(t3 - t2).count();
  }
  const double per = static_cast<double>(st.iterations()) * static_cast<double>(sphere()->size());
  st.counters["grft"] = tg / per;
  st.counters["straightforward"] = ts / per;  // the wrench, as grft
  st.counters["speedup"] = ts / tg;
  st.counters["force_only"] = tf / per;  // the force alone
  st.counters["speedup_force"] = tf / tg;
}

// The gradient (wrench_jacobian: value and 6 x 12 pose/twist derivatives, plus 6 x 3V vertex
// derivatives when range(1) = 1) of the same scene on one thread, for the cost against
// BM_grft's value-only call.
void BM_jacobian(benchmark::State& st) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
  const Medium3D med = medium(static_cast<int>(st.range(0)));
  Pose X;
  Twist V;
  V.v_WB = Eigen::Vector3d(0.1, 0.0, 0.0);
  const bool vertices = st.range(1) != 0;
  for (auto _ : st) benchmark::DoNotOptimize(wrench_jacobian(sphere_mesh(), med, X, V, {}, vertices));
  per_element(st);
}

// The evaluator's own Jacobian (issue 36: at most 15 evaluations for pose and twist, 30 with
// the vertex block), timed alternately with evaluate() on the same state within every iteration
// (the shared machine's drifts fall on both): counters evaluate and jacobian (ns per element)
// and evaluations, their ratio. range(0) the model, range(1) the motion (BM_motion's).
void jacobian_against_evaluate(benchmark::State& st, bool with_vertices) {
  using clock = std::chrono::steady_clock;
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
  const Evaluator ev(sphere(), medium(static_cast<int>(st.range(0))));
  auto ws = ev.make_workspace();
  const Pose X;
  const Twist V = motion_twist(static_cast<int>(st.range(1)));
  Eigen::Matrix<double, 6, Eigen::Dynamic> vertices(6, 3 * static_cast<Eigen::Index>(sphere()->mesh_vertices()));
  double te = 0, tj = 0;
  for (auto _ : st) {
    const auto t0 = clock::now();
    for (int r = 0; r < 4; ++r) benchmark::DoNotOptimize(ev.evaluate(X, V, {}, ws));
    const auto t1 = clock::now();
    if (with_vertices) benchmark::DoNotOptimize(ev.jacobian(X, V, {}, vertices));
    else benchmark::DoNotOptimize(ev.jacobian(X, V, {}));
    const auto t2 = clock::now();
    te += std::chrono::duration<double, std::nano>(t1 - t0).count() / 4;
    tj += std::chrono::duration<double, std::nano>(t2 - t1).count();
  }
  const double per = static_cast<double>(st.iterations()) * static_cast<double>(sphere()->size());
  st.counters["evaluate"] = te / per;
  st.counters["jacobian"] = tj / per;
  st.counters["evaluations"] = tj / te;
}
void BM_pose_jacobian(benchmark::State& st) { jacobian_against_evaluate(st, false); }
void BM_vertex_jacobian(benchmark::State& st) { jacobian_against_evaluate(st, true); }

void BM_batch(benchmark::State& st) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(st.range(0)));
  const Evaluator ev(sphere(), Rft3D());
  std::vector<Pose> X(64);
  std::vector<Twist> V(64);
  for (int i = 0; i < 64; ++i) {
    X[i].p_WB.z() = -0.001 * (i % 10);
    V[i].v_WB = Eigen::Vector3d(0.1, 0.001 * i, 0);
  }
  std::vector<Wrench3D> out(64);
  for (auto _ : st) {
    ev.evaluate_batch(X.data(), V.data(), 64, {}, out.data());
    benchmark::DoNotOptimize(out.data());
  }
  st.counters["per_element"] =
      benchmark::Counter(64.0 * static_cast<double>(sphere()->size()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// Agreement of the two versions (printed once): the fast kernels' resampling and the exact
// clipping at the surface against the straightforward centroid-depth sum.
void report_agreement() {
  const auto els = bench::elements_of(*sphere());
  const double p[3] = {0, 0, -0.03}, v[3] = {0.1, 0, 0};  // fully submerged: same element set
  Pose X;
  X.p_WB.z() = -0.03;
  Twist V;
  V.v_WB = Eigen::Vector3d(0.1, 0, 0);
  const char* names[] = {"table", "li2013", "rft3d"};
  for (int m = 0; m < 3; ++m) {
    const Evaluator ev(sphere(), medium(m));
    auto ws = ev.make_workspace();
    const Wrench3D a = ev.evaluate(X, V, {}, ws);
    const auto b = m == 0 ? bench::wrench(els, p, v, bench::TableNaive{&table()})
                   : m == 1 ? bench::wrench(els, p, v, bench::LiNaive())
                            : bench::wrench(els, p, v, bench::RftNaive());
    // The torque differs also by the exact lever of the depth-weighted load (grft) against the
    // centroid's (the straightforward sum): a term of the elements' second moments.
    std::printf(
        "# %s: |F_grft - F_straightforward| / |F| = %.2e, |M_grft - M_straightforward| / |M| = %.2e (sphere fully "
        "submerged)\n",
        names[m], (a.F - b[0]).norm() / b[0].norm(), (a.M - b[1]).norm() / b[1].norm());
  }
  // Li 2013 with tension allowed on both sides: the same comparison without the rule.
  const Li2013 allowed(Li2013::kZetaGlassBeads, Li2013Coefficients::generic(), TensionRule::allowed);
  const Evaluator ev(sphere(), Li3D(allowed));
  auto ws = ev.make_workspace();
  const Wrench3D a = ev.evaluate(X, V, {}, ws);
  bench::LiNaive naive;
  naive.li = allowed;
  const auto b = bench::wrench(els, p, v, naive);
  std::printf(
      "# li2013, tension allowed: |F_grft - F_straightforward| / |F| = %.2e, |M_grft - M_straightforward| / |M| = "
      "%.2e\n",
      (a.F - b[0]).norm() / b[0].norm(), (a.M - b[1]).norm() / b[1].norm());
  // Every motion BM_motion times, half submerged: the hot path against the per-face evaluation
  // with the exact laws (wrench_jacobian's value: every face on its own, exact interpolants,
  // no spans or resampled grids): the resampling error of each law's tables in each kernel.
  const char* motions[] = {"horizontal", "45 deg down", "translating and spinning"};
  const char* law_names[] = {"table", "li2013", "rft3d", "generic"};
  for (int m = 1; m <= 3; ++m)
    for (int motion = 0; motion < 3; ++motion) {
      const Evaluator e(sphere(), medium(m));
      auto w = e.make_workspace();
      const Pose X0;
      const Twist V0 = motion_twist(motion);
      const Wrench3D fast = e.evaluate(X0, V0, {}, w);
      const Wrench3D exact = wrench_jacobian(sphere_mesh(), medium(m), X0, V0, {}, false).wrench;
      std::printf("# %s, %s: |F_grft - F_exact| / |F| = %.2e, |M_grft - M_exact| / |M| = %.2e (half submerged)\n",
                  law_names[m], motions[motion], (fast.F - exact.F).norm() / exact.F.norm(),
                  (fast.M - exact.M).norm() / exact.M.norm());
    }
}
}  // namespace

BENCHMARK(BM_grft)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->ArgName("model");
BENCHMARK(BM_motion)->ArgsProduct({{1, 2, 3}, {0, 1, 2}})->ArgNames({"model", "motion"});
BENCHMARK(BM_generic_vs_li)->Arg(0)->Arg(1)->Arg(2)->ArgName("motion");
BENCHMARK(BM_li_tension)->Arg(0)->Arg(1)->ArgName("motion");
BENCHMARK(BM_face_order)->ArgsProduct({{0, 1, 2}, {0, 1, 2}})->ArgNames({"model", "order"});
BENCHMARK(BM_straightforward)->ArgsProduct({{0, 1, 2}, {0, 1}})->ArgNames({"model", "torque"});
BENCHMARK(BM_speedup)->Arg(0)->Arg(1)->Arg(2)->ArgName("model");
BENCHMARK(BM_jacobian)->ArgsProduct({{0, 1, 2, 3}, {0, 1}})->ArgNames({"model", "vertices"});
BENCHMARK(BM_pose_jacobian)->Args({0, 0})->ArgsProduct({{1, 2, 3}, {0, 1, 2}})->ArgNames({"model", "motion"});
BENCHMARK(BM_vertex_jacobian)->Args({0, 0})->ArgsProduct({{1, 2, 3}, {0, 1, 2}})->ArgNames({"model", "motion"});
BENCHMARK(BM_batch)->Arg(1)->Arg(2)->ArgName("threads")->UseRealTime();

int main(int argc, char** argv) {
  report_agreement();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
