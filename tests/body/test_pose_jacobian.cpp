// Evaluator::jacobian (issue 36): the hot path's wrench and its pose and twist derivatives from
// the same arithmetic, checked against evaluate() itself and its central differences.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <random>

#include "grft/angles.hpp"
#include "grft/body/evaluator.hpp"
#include "grft/body/gradient3d.hpp"
#include "laws3d.hpp"
#include "test_common.hpp"

using namespace grft;
using Eigen::Vector3d;
namespace P = grft::primitives;
using test::Vec6;

namespace {

// The four laws and the 6-vector wrench: laws3d.hpp.
using test::stack;
constexpr int kLaws = test::kLaws3D;
Medium3D law(int which) { return test::law3d(which); }
const char* law_name(int which) { return test::law3d_name(which); }

struct Scene {
  Pose X;
  Twist V;
  EvalOptions opt;
};
// Turned at random, cutting the free surface, translating and spinning at random (every element
// its own velocity, some clipped); the table law moves horizontally and turns about z only.
Scene random_scene(std::mt19937& rng, int which, bool about_origin) {
  std::uniform_real_distribution<double> U(-1, 1);
  Scene s;
  s.X.R_WB = test::random_rotation(rng);
  s.X.p_WB = Vector3d(0.01 * U(rng), 0.01 * U(rng), -0.006 + 0.003 * U(rng));
  s.V.v_WB = Vector3d(0.1 + 0.02 * U(rng), 0.03 * U(rng), -0.02 + 0.01 * U(rng));
  s.V.w_WB = Vector3d(2 * U(rng), 2 * U(rng), 2 * U(rng));
  if (which == 0) {
    s.V.v_WB.z() = 0;
    s.V.w_WB = Vector3d(0, 0, s.V.w_WB.z());
  }
  if (!about_origin) s.opt.moment_point = Vector3d(0.05, -0.02, 0.01);
  return s;
}

double largest(const WrenchJacobianBlock& b) { return std::max(b.cwiseAbs().maxCoeff(), 1e-300); }

}  // namespace

TEST_CASE("evaluator Jacobian: its wrench is evaluate()'s, counts and flags included", "[evaluator][jacobian]") {
  // A turning body: the same per-element arithmetic in another order (dual numbers, world-frame
  // sums): rounding, kSumRounding of |F| and |M|. Translating without turning, evaluate() takes
  // the motion-frame form of each law: the same tables for the plate table, the 3D-RFT and a
  // generic table (its row p_gamma = 0), so rounding again; Li's speed fractions there come
  // from their diamond-angle tables, within their resampling error of the tables stress()
  // reads (1.1-4.2e-7 of |F| per element, docs/performance.md): kLiFrames.
  const double kSumRounding = 1e-12, kLiFrames = 1e-6;
  std::mt19937 rng(3);
  const TriMesh meshes[2] = {P::sphere(0.02, 24, 13), P::cylinder(0.02, 0.06, 24, 3)};
  for (int which = 0; which < kLaws; ++which)
    for (const TriMesh& m : meshes)
      for (int trial = 0; trial < 3; ++trial) {
        INFO(law_name(which) << " trial " << trial);
        Scene s = random_scene(rng, which, trial != 1);
        if (trial == 2) s.V.w_WB.setZero();  // translating: the motion-frame kernel
        if (trial == 2 && which == 0) s.V.v_WB.z() = 0.0;
        const Evaluator ev(std::make_shared<const Surface>(m), law(which));
        auto ws = ev.make_workspace();
        const Wrench3D w = ev.evaluate(s.X, s.V, s.opt, ws);
        const PoseTwistJacobian J = ev.jacobian(s.X, s.V, s.opt);
        REQUIRE(w.leading > 0);
        REQUIRE(w.clipped > 0);
        CHECK(J.wrench.leading == w.leading);
        CHECK(J.wrench.clipped == w.clipped);
        CHECK(J.wrench.outside_model == w.outside_model);
        CHECK(J.wrench.flags == w.flags);
        CHECK((J.wrench.point - w.point).norm() == 0.0);
        const double tol = trial == 2 && which == 1 ? kLiFrames : kSumRounding;
        CHECK((J.wrench.F - w.F).norm() <= tol * w.F.norm());
        CHECK((J.wrench.M - w.M).norm() <= tol * w.M.norm());
      }
}

TEST_CASE("evaluator Jacobian: pose and twist derivatives against central differences of evaluate()",
          "[evaluator][jacobian]") {
  // Steps h = 1e-8 m, 1e-7 rad, 1e-8 m/s, 1e-6 rad/s, and h / 3: truncation ~(h / 2 cm)^2 below
  // 1e-12, rounding ~1e-16 |F| / h ~ 1e-8 of the block (measured 1e-10 to 4e-8). The lookups are
  // linear within each table interval and the laws have kinks of their own (the plate table's
  // at n_z = 0, the 3D-RFT's friction cap), so an element whose state crosses one inside the step
  // gives a quotient between two slopes: with steps 1e-6 rad such crossings were seen (errors
  // 1e-5 to 2e-2 of the block, gone at 1e-7). The smaller of the two steps' errors is checked,
  // against kFdTol = 1e-6 of the block's largest entry: a crossing inside both steps is unlikely,
  // and a wrong derivative misses at every step.
  const double kFdTol = 1e-6;
  const double step[4] = {1e-8, 1e-7, 1e-8, 1e-6};
  std::mt19937 rng(11);
  const TriMesh meshes[2] = {P::sphere(0.02, 20, 11), P::ellipsoid(0.025, 0.015, 0.01, 20, 11)};
  int checked = 0;
  for (int which = 0; which < kLaws; ++which)
    for (const TriMesh& m : meshes)
      for (int trial = 0; trial < 2; ++trial) {
        const Scene s = random_scene(rng, which, trial == 0);
        const Evaluator ev(std::make_shared<const Surface>(m), law(which));
        auto ws = ev.make_workspace();
        const auto at = [&](const Scene& x) { return stack(ev.evaluate(x.X, x.V, x.opt, ws)); };
        const PoseTwistJacobian J = ev.jacobian(s.X, s.V, s.opt);
        REQUIRE(J.wrench.flags == kEvalOk);
        const WrenchJacobianBlock* blocks[4] = {&J.position, &J.rotation, &J.velocity, &J.omega};
        for (int b = 0; b < 4; ++b)
          for (int k = 0; k < 3; ++k) {
            // The table is for horizontal motion: no vertical velocity, no turning but about z.
            if (which == 0 && ((b == 2 && k == 2) || (b == 3 && k < 2))) continue;
            INFO(law_name(which) << " block " << b << " column " << k << " trial " << trial);
            const Vec6 an = blocks[b]->col(k);
            double err = INFINITY;
            for (double h : {step[b], step[b] / 3}) {
              Scene a = s, c = s;
              if (b == 0) a.X.p_WB[k] += h, c.X.p_WB[k] -= h;
              if (b == 1) {
                a.X.R_WB = Eigen::AngleAxisd(h, Vector3d::Unit(k)) * s.X.R_WB;
                c.X.R_WB = Eigen::AngleAxisd(-h, Vector3d::Unit(k)) * s.X.R_WB;
              }
              if (b == 2) a.V.v_WB[k] += h, c.V.v_WB[k] -= h;
              if (b == 3) a.V.w_WB[k] += h, c.V.w_WB[k] -= h;
              const Vec6 fd = (at(a) - at(c)) / (2 * h);
              INFO("analytic " << an.transpose() << "\ncentral  " << fd.transpose());
              err = std::min(err, (an - fd).cwiseAbs().maxCoeff());
            }
            CHECK(err <= kFdTol * largest(*blocks[b]));
            ++checked;
          }
      }
  CHECK(checked == 2 * 2 * (9 + 3 * 12));
}

TEST_CASE("evaluator Jacobian: a lead ramp and an underside weight are differentiated as evaluate() weighs them",
          "[evaluator][jacobian]") {
  // A sphere moving 11 degrees down with a ramp of 0.2 (the elements near the leading boundary
  // weigh in smoothly) and an underside weight of 0.9; central differences (step 1e-8) as above.
  const double kFdTol = 1e-6, h = 1e-8;
  const TriMesh m = P::sphere(0.02, 24, 13);
  Pose X;
  X.p_WB.z() = -0.005;
  EvalOptions o;
  o.lead_ramp = 0.2;
  o.underside_weight = 0.9;
  const Twist V{Vector3d(0.1, 0.01, -0.02), Vector3d(0.3, -0.2, 0.5)};
  for (int which : {1, 2, 3}) {
    INFO(law_name(which));
    const Evaluator ev(std::make_shared<const Surface>(m), law(which));
    auto ws = ev.make_workspace();
    const PoseTwistJacobian J = ev.jacobian(X, V, o);
    EvalOptions plain = o;
    plain.lead_ramp = 0.0;
    CHECK((ev.jacobian(X, V, plain).velocity - J.velocity).cwiseAbs().maxCoeff() > 1e-3 * largest(J.velocity));
    for (int c = 0; c < 3; ++c) {
      Twist a = V, b = V;
      a.v_WB[c] += h;
      b.v_WB[c] -= h;
      const Vec6 fd = (stack(ev.evaluate(X, a, o, ws)) - stack(ev.evaluate(X, b, o, ws))) / (2 * h);
      CHECK((J.velocity.col(c) - fd).cwiseAbs().maxCoeff() <= kFdTol * largest(J.velocity));
      Pose pa = X, pb = X;
      pa.p_WB[c] += h;
      pb.p_WB[c] -= h;
      const Vec6 fp = (stack(ev.evaluate(pa, V, o, ws)) - stack(ev.evaluate(pb, V, o, ws))) / (2 * h);
      CHECK((J.position.col(c) - fp).cwiseAbs().maxCoeff() <= kFdTol * largest(J.position));
    }
  }
}

TEST_CASE("evaluator Jacobian: it converges to the exact-law Jacobian as the laws' tables refine",
          "[evaluator][jacobian]") {
  // wrench_jacobian differentiates the exact laws (Steffen, tanh); the hot path's are linear
  // between their nodes, whose slopes differ from the exact ones by O(node spacing): measured at
  // the default grids (2049 for the table, 1025 for Li's speed fractions) up to 1.0% of the
  // rotation block here (2.5% in other seeded scenes: elements near the table's kink at n_z = 0,
  // Li's f23 steep near 1) and 0.1-0.7% of the twist blocks. The reference is the exact Jacobian,
  // the check its convergence: with four times the nodes every block that differs by more than
  // kFloor must come at least kConvergence times closer (first order gives 4; measured 5.7 to
  // 28), the others stay below kFloor, and the default grids' difference is bounded by kDefault.
  // The 3D-RFT has no table: to the sum's rounding, kSumRounding.
  const double kFloor = 1e-3, kConvergence = 2.0, kDefault = 5e-2, kSumRounding = 1e-9;
  std::mt19937 rng(29);
  const TriMesh m = P::sphere(0.02, 24, 13);
  const auto worst = [](const PoseTwistJacobian& J, const WrenchJacobian3D& E) {
    const WrenchJacobianBlock* a[4] = {&J.position, &J.rotation, &J.velocity, &J.omega};
    const WrenchJacobianBlock* b[4] = {&E.position, &E.rotation, &E.velocity, &E.omega};
    std::array<double, 4> r{};
    for (int k = 0; k < 4; ++k) r[k] = (*a[k] - *b[k]).cwiseAbs().maxCoeff() / largest(*b[k]);
    return r;
  };
  for (int trial = 0; trial < 2; ++trial)
    for (int which = 0; which < 3; ++which) {
      INFO(law_name(which) << " trial " << trial);
      const Scene s = random_scene(rng, which, trial == 0);
      const Medium3D med = law(which);
      const WrenchJacobian3D E = wrench_jacobian(m, med, s.X, s.V, s.opt, false);
      const auto coarse = worst(Evaluator(std::make_shared<const Surface>(m), med).jacobian(s.X, s.V, s.opt), E);
      if (which == 2) {
        for (double e : coarse) CHECK(e <= kSumRounding);
        continue;
      }
      const Medium3D fine = which == 0 ? Medium3D(PlateTable3D(test::wedge_table(), 4 * 2048 + 1))
                                       : Medium3D(Li3D(Li2013(), 4 * 1024 + 1));
      const auto refined = worst(Evaluator(std::make_shared<const Surface>(m), fine).jacobian(s.X, s.V, s.opt), E);
      for (int k = 0; k < 4; ++k) {
        INFO("block " << k << ": " << coarse[k] << " at the default grid, " << refined[k] << " refined");
        CHECK(coarse[k] <= kDefault);
        if (coarse[k] > kFloor) CHECK(refined[k] * kConvergence <= coarse[k]);
        else CHECK(refined[k] <= kFloor);
      }
    }
}

TEST_CASE("evaluator Jacobian: a bad state is flagged as evaluate() flags it, with zero blocks",
          "[evaluator][jacobian]") {
  const Evaluator ev(std::make_shared<const Surface>(P::sphere(0.02, 12, 7)), Rft3D());
  auto ws = ev.make_workspace();
  Pose X;
  X.p_WB.z() = -0.01;
  const Twist V{Vector3d(0.1, 0, 0), Vector3d::Zero()};
  Pose bent = X;
  bent.R_WB(0, 1) = 0.1;
  Twist nan = V;
  nan.v_WB.x() = NAN;
  EvalOptions bad_ramp;
  bad_ramp.lead_ramp = 1.5;
  const Twist rest{};
  struct Case {
    Pose X;
    Twist V;
    EvalOptions o;
  };
  for (const Case& c : {Case{bent, V, {}}, Case{X, nan, {}}, Case{X, V, bad_ramp}, Case{X, rest, {}}}) {
    const PoseTwistJacobian J = ev.jacobian(c.X, c.V, c.o);
    const Wrench3D w = ev.evaluate(c.X, c.V, c.o, ws);
    CHECK(J.wrench.flags == w.flags);
    CHECK(J.wrench.flags != kEvalOk);
    CHECK(J.wrench.F.norm() == 0.0);
    for (const WrenchJacobianBlock* b : {&J.position, &J.rotation, &J.velocity, &J.omega}) CHECK(b->norm() == 0.0);
  }
}

TEST_CASE("evaluator Jacobian: vertex derivatives against central differences of evaluate()",
          "[evaluator][jacobian][vertices]") {
  // Every vertex coordinate of a coarse sphere, tilted, translating and spinning, cut by the
  // surface: the mesh moved by +-h (1e-8 m on a 2 cm body, and h / 3 where h's quotient
  // straddles a kink, as above), a Surface and an evaluator built for each, evaluate() at the
  // same state. Tolerance kFdTol as above. The 3D-RFT has no tables: its block is also the
  // exact-law wrench_jacobian's to rounding (kSumRounding, 1e-9 of the block).
  const double kFdTol = 1e-6, kSumRounding = 1e-9;
  std::mt19937 rng(41);
  const TriMesh mesh = P::sphere(0.02, 10, 6);
  const Eigen::Index cols = 3 * static_cast<Eigen::Index>(mesh.vertices.size());
  int checked = 0;
  for (int which = 0; which < kLaws; ++which) {
    INFO(law_name(which));
    const Scene s = random_scene(rng, which, which % 2 == 0);
    const Medium3D med = law(which);
    const Evaluator ev(std::make_shared<const Surface>(mesh), med);
    Eigen::Matrix<double, 6, Eigen::Dynamic> Jv(6, cols);
    const PoseTwistJacobian J = ev.jacobian(s.X, s.V, s.opt, Jv);
    REQUIRE(J.wrench.flags == kEvalOk);
    REQUIRE(J.wrench.clipped > 0);
    // The pose and twist blocks are those of the call without vertices (another instantiation
    // of the same code: the compiler may contract its products differently, kSumRounding).
    const PoseTwistJacobian J0 = ev.jacobian(s.X, s.V, s.opt);
    CHECK((J.velocity - J0.velocity).norm() <= kSumRounding * J0.velocity.norm());
    CHECK((J.wrench.F - J0.wrench.F).norm() <= kSumRounding * J0.wrench.F.norm());
    const auto moved = [&](Eigen::Index col, double h) {
      TriMesh m = mesh;
      m.vertices[static_cast<std::size_t>(col / 3)][col % 3] += h;
      const Evaluator e(std::make_shared<const Surface>(m), med);
      auto ws = e.make_workspace();
      return stack(e.evaluate(s.X, s.V, s.opt, ws));
    };
    // The differences at both steps, the block's scale taken from them (not from the block
    // checked, which a wrong entry could inflate).
    Eigen::Matrix<double, 6, Eigen::Dynamic> fd1(6, cols), fd3(6, cols);
    for (Eigen::Index col = 0; col < cols; ++col) {
      fd1.col(col) = (moved(col, 1e-8) - moved(col, -1e-8)) / 2e-8;
      fd3.col(col) = (moved(col, 1e-8 / 3) - moved(col, -1e-8 / 3)) / (2e-8 / 3);
    }
    const double big = fd1.cwiseAbs().maxCoeff();
    REQUIRE(big > 0.0);
    for (Eigen::Index col = 0; col < cols; ++col) {
      const double err = std::min((Jv.col(col) - fd1.col(col)).cwiseAbs().maxCoeff(),
                                  (Jv.col(col) - fd3.col(col)).cwiseAbs().maxCoeff());
      INFO("column " << col << "\nanalytic " << Jv.col(col).transpose() << "\ncentral  " << fd1.col(col).transpose());
      CHECK(err <= kFdTol * big);
      ++checked;
    }
    if (which == 2) {
      const WrenchJacobian3D E = wrench_jacobian(mesh, med, s.X, s.V, s.opt, true);
      CHECK((Jv - E.vertices).cwiseAbs().maxCoeff() <= kSumRounding * big);
    }
  }
  CHECK(checked == kLaws * 3 * static_cast<int>(mesh.vertices.size()));
}

TEST_CASE("evaluator Jacobian: a vertex block of the wrong size is refused", "[evaluator][jacobian][vertices]") {
  const TriMesh mesh = P::sphere(0.02, 8, 5);
  const Evaluator ev(std::make_shared<const Surface>(mesh), Rft3D());
  Pose X;
  X.p_WB.z() = -0.01;
  const Twist V{Vector3d(0.1, 0, 0), Vector3d::Zero()};
  Eigen::Matrix<double, 6, Eigen::Dynamic> wrong(6, 3 * static_cast<Eigen::Index>(mesh.vertices.size()) - 3);
  wrong.setOnes();
  const PoseTwistJacobian J = ev.jacobian(X, V, {}, wrong);
  CHECK((J.wrench.flags & kBadOption) != 0);
  CHECK(J.velocity.norm() == 0.0);
  CHECK(wrong.norm() == 0.0);
  CHECK(ev.surface().mesh_vertices() == mesh.vertices.size());
}

TEST_CASE("evaluator Jacobian: a submerged box dragged along x, in closed form", "[evaluator][jacobian]") {
  // The hard case of faces exactly parallel to the motion (n . v = 0: the sides, top and bottom,
  // at the strict rule's switch) and exactly vertical (n_z = 0: the front face, at the plate
  // table's kink alpha = 90 deg, a node of its grid, so the resampled stress is the table's).
  // Only the front face (n = +x, area ly lz) leads, with k = (k_f, k_z) the table's horizontal
  // stress per depth at alpha = 90 deg and depth d = -z: F = A d k, dF/dp_z = -A k, dF/dv_x = 0
  // (speed does not matter), dF_y/dv_y = A d k_f / |v| (the direction u = v / |v| turns), and a
  // horizontal shift changes nothing. Named tolerance: the sum of a few dozen elements, kTol.
  const double lx = 0.03, ly = 0.02, lz = 0.01, z = -0.05, speed = 0.2;
  const Evaluator ev(std::make_shared<const Surface>(P::box(lx, ly, lz, 0.005)), law(0));
  Pose X;
  X.p_WB = Vector3d(0, 0, z);
  const Twist V{Vector3d(speed, 0, 0), Vector3d::Zero()};
  const PoseTwistJacobian J = ev.jacobian(X, V, {});
  const auto k = test::wedge_table().horizontal_per_depth(kPi / 2);
  const double A = ly * lz, d = -z;
  const double kTol = 1e-12;
  REQUIRE(J.wrench.flags == kEvalOk);
  CHECK(J.wrench.F.x() == Approx(A * d * k[0]).epsilon(kTol));
  CHECK(J.wrench.F.z() == Approx(A * d * k[1]).epsilon(kTol));
  CHECK(J.position(0, 2) == Approx(-A * k[0]).epsilon(kTol));
  CHECK(J.position(2, 2) == Approx(-A * k[1]).epsilon(kTol));
  CHECK(std::abs(J.velocity(0, 0)) <= kTol * A * d * std::abs(k[0]) / speed);
  CHECK(J.velocity(1, 1) == Approx(A * d * k[0] / speed).epsilon(kTol));
  CHECK(std::abs(J.position(0, 0)) <= kTol * A * std::abs(k[0]));
  CHECK(std::abs(J.position(1, 1)) <= kTol * A * std::abs(k[0]));
}
