#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <tbb/task_arena.h>

#include <cmath>
#include <functional>
#include <random>

#include "grft/angles.hpp"
#include "grft/error.hpp"
#include "grft/body/gradient3d.hpp"
#include "laws3d.hpp"
#include "test_common.hpp"

using namespace grft;
using Eigen::Matrix3d;
using Eigen::Vector3d;
namespace P = grft::primitives;
using test::Vec6;

namespace {

// The four laws and the 6-vector wrench: laws3d.hpp.
using test::stack;
constexpr int kLaws = test::kLaws3D;
Medium3D law(int which) { return test::law3d(which); }
const char* law_name(int which) { return test::law3d_name(which); }
Vec6 hot_path(const TriMesh& m, const Medium3D& med, const Pose& X, const Twist& V, const EvalOptions& o) {
  const Evaluator ev(std::make_shared<const Surface>(m), med);
  auto ws = ev.make_workspace();
  return stack(ev.evaluate(X, V, o, ws));
}
Vec6 exact(const TriMesh& m, const Medium3D& med, const Pose& X, const Twist& V, const EvalOptions& o) {
  return stack(wrench_jacobian(m, med, X, V, o, false).wrench);
}

// A body that cuts the free surface, turned at random, translating and spinning at random:
// every element has its own velocity, some are clipped.
struct Scene {
  TriMesh mesh;
  Pose X;
  Twist V;
  EvalOptions opt;
};
Scene random_scene(const TriMesh& mesh, std::mt19937& rng, bool about_origin) {
  std::uniform_real_distribution<double> U(-1, 1);
  Scene s;
  s.mesh = mesh;
  s.X.R_WB = test::random_rotation(rng);
  s.X.p_WB = Vector3d(0.01 * U(rng), 0.01 * U(rng), -0.006 + 0.003 * U(rng));
  s.V.v_WB = Vector3d(0.1 + 0.02 * U(rng), 0.03 * U(rng), -0.02 + 0.01 * U(rng));
  s.V.w_WB = Vector3d(2 * U(rng), 2 * U(rng), 2 * U(rng));
  if (!about_origin) s.opt.moment_point = Vector3d(0.05, -0.02, 0.01);
  return s;
}

// Largest |entry| of a block; the tolerances below are relative to it.
double scale(const Eigen::MatrixXd& J) { return std::max(J.cwiseAbs().maxCoeff(), 1e-300); }

}  // namespace

TEST_CASE("3D gradient: the value is the evaluator's wrench with the exact laws", "[gradient3d]") {
  // The hot path resamples the table law on a 2049-point grid and Li's speed fractions on 1025
  // points (medium3d.hpp); the gradient evaluates the exact laws. Named tolerances: the
  // resampling errors measured by the evaluator bench (1.3e-6 and 1.4e-7 of |F|) with headroom,
  // and for the 3D-RFT (the same formulas) summation rounding. A generic table: its bilinear
  // grid against its Hermite interpolant, per element within Generic3D::kResampleBound of the
  // table's largest |alpha|; on these bodies the sums came within 4.4e-4 of |F| and |M| (the
  // per-element errors partly cancel), so 1e-3.
  const double tol[kLaws] = {2e-5, 2e-6, 1e-11, 1e-3};
  std::mt19937 rng(5);
  const TriMesh meshes[2] = {P::sphere(0.02, 24, 13), P::cylinder(0.02, 0.06, 24, 3)};
  for (int which = 0; which < kLaws; ++which)
    for (const TriMesh& m : meshes)
      for (int trial = 0; trial < 3; ++trial) {
        INFO(law_name(which) << " trial " << trial);
        Scene s = random_scene(m, rng, trial == 0);
        // The table is for horizontal motion; trials 0 and 2 translate (the evaluator's motion-frame
        // kernel), trial 1 also spins about z (its general kernel).
        if (which == 0) s.V = Twist{Vector3d(0.1, 0.04, 0), Vector3d(0, 0, trial == 1 ? 1.5 : 0.0)};
        const Medium3D med = law(which);
        const WrenchJacobian3D J = wrench_jacobian(m, med, s.X, s.V, s.opt);
        const Evaluator ev(std::make_shared<const Surface>(m), med);
        auto ws = ev.make_workspace();
        const Wrench3D w = ev.evaluate(s.X, s.V, s.opt, ws);
        REQUIRE(w.leading > 0);
        REQUIRE(w.clipped > 0);
        CHECK(J.wrench.leading == w.leading);
        CHECK(J.wrench.clipped == w.clipped);
        CHECK(J.wrench.flags == w.flags);
        CHECK((J.wrench.point - w.point).norm() == 0.0);
        const double f = w.F.norm(), mo = w.M.norm();
        CHECK((J.wrench.F - w.F).norm() <= tol[which] * f);
        CHECK((J.wrench.M - w.M).norm() <= tol[which] * mo);
      }
}

TEST_CASE("3D gradient: pose and twist derivatives against central differences", "[gradient3d]") {
  // Steps: 1e-7 m, 1e-6 rad, 1e-7 m/s, 1e-5 rad/s (element speeds change by ~2e-7 m/s on a
  // 2 cm body). Truncation ~(step / scale)^2 ~ 1e-10, rounding ~1e-16 |F| / step ~ 1e-9 |J|:
  // the named tolerance 1e-6 of the block's largest entry covers both. A leading switch inside
  // the step would show as a jump of order |F| / (N step), far above it: none occurs in these
  // seeded scenes (the test would fail, not pass, if one did).
  const double kFdTol = 1e-6;
  const double step[4] = {1e-7, 1e-6, 1e-7, 1e-5};
  std::mt19937 rng(17);
  const TriMesh meshes[2] = {P::sphere(0.02, 20, 11), P::ellipsoid(0.025, 0.015, 0.01, 20, 11)};
  int checked = 0;
  for (int which = 0; which < kLaws; ++which)
    for (const TriMesh& m : meshes)
      for (int trial = 0; trial < 2; ++trial) {
        Scene s = random_scene(m, rng, trial == 0);
        if (which == 0) {  // the table is for horizontal motion: keep every element horizontal
          s.V.v_WB.z() = 0;
          s.V.w_WB = Vector3d(0, 0, s.V.w_WB.z());
        }
        const Medium3D med = law(which);
        const WrenchJacobian3D J = wrench_jacobian(m, med, s.X, s.V, s.opt, false);
        const WrenchJacobianBlock* blocks[4] = {&J.position, &J.rotation, &J.velocity, &J.omega};
        for (int b = 0; b < 4; ++b) {
          if (which == 0 && b >= 2) continue;  // horizontal-only law: twist below
          const double sc = scale(*blocks[b]);
          for (int k = 0; k < 3; ++k) {
            INFO(law_name(which) << " block " << b << " column " << k << " trial " << trial);
            Scene a = s, c = s;
            const double h = step[b];
            if (b == 0) a.X.p_WB[k] += h, c.X.p_WB[k] -= h;
            if (b == 1) {
              a.X.R_WB = Eigen::AngleAxisd(h, Vector3d::Unit(k)) * s.X.R_WB;
              c.X.R_WB = Eigen::AngleAxisd(-h, Vector3d::Unit(k)) * s.X.R_WB;
            }
            if (b == 2) a.V.v_WB[k] += h, c.V.v_WB[k] -= h;
            if (b == 3) a.V.w_WB[k] += h, c.V.w_WB[k] -= h;
            const Vec6 fd = (exact(m, med, a.X, a.V, a.opt) - exact(m, med, c.X, c.V, c.opt)) / (2 * h);
            const Vec6 an = blocks[b]->col(k);
            CHECK((an - fd).cwiseAbs().maxCoeff() <= kFdTol * sc);
            ++checked;
          }
        }
      }
  // The table law's twist derivatives: horizontal perturbations only (v_z would take elements
  // outside the law's scope), about the same scenes.
  for (int trial = 0; trial < 2; ++trial) {
    Scene s = random_scene(meshes[trial], rng, true);
    s.V.v_WB.z() = 0;
    s.V.w_WB = Vector3d(0, 0, 1.0);
    const Medium3D med = law(0);
    const WrenchJacobian3D J = wrench_jacobian(s.mesh, med, s.X, s.V, s.opt, false);
    for (int k = 0; k < 2; ++k) {
      Scene a = s, c = s;
      a.V.v_WB[k] += 1e-7, c.V.v_WB[k] -= 1e-7;
      const Vec6 fd = (exact(s.mesh, med, a.X, a.V, a.opt) - exact(s.mesh, med, c.X, c.V, c.opt)) / 2e-7;
      CHECK((J.velocity.col(k) - fd).cwiseAbs().maxCoeff() <= kFdTol * scale(J.velocity));
      ++checked;
    }
    Scene a = s, c = s;
    a.V.w_WB.z() += 1e-5, c.V.w_WB.z() -= 1e-5;
    const Vec6 fd = (exact(s.mesh, med, a.X, a.V, a.opt) - exact(s.mesh, med, c.X, c.V, c.opt)) / 2e-5;
    CHECK((J.omega.col(2) - fd).cwiseAbs().maxCoeff() <= kFdTol * scale(J.omega));
    ++checked;
  }
  CHECK(checked == 2 * 2 * 6 + (kLaws - 1) * 2 * 2 * 12 + 2 * 3);
}

TEST_CASE("3D gradient: vertex derivatives against central differences of the hot path", "[gradient3d]") {
  // Every vertex coordinate of a coarse, partly submerged, spinning sphere and a cone. For the
  // 3D-RFT the reference is the evaluator itself (independent code, the same law); for the
  // table and Li the exact-law value (the hot path's resampled grids are piecewise linear, so
  // its slopes carry the grid's O(h) error). Step 1e-7 m on 1 cm elements; tolerance as above.
  // The largest error seen (3.7e-7, table law, sphere) falls as h^2 (2.9e-3, 3.7e-5, 3.7e-7,
  // 3.7e-9 at h = 1e-5..1e-8): truncation of the difference, not a wrong derivative.
  const double kFdTol = 1e-6, h = 1e-7;
  std::mt19937 rng(23);
  const TriMesh meshes[2] = {P::sphere(0.02, 12, 7), P::cone(0.015, 0.03, 12, 3)};
  for (int which = 0; which < kLaws; ++which)
    for (const TriMesh& m : meshes) {
      Scene s = random_scene(m, rng, which != 1);
      if (which == 0) {
        s.V.v_WB.z() = 0;
        s.V.w_WB = Vector3d(0, 0, s.V.w_WB.z());
      }
      const Medium3D med = law(which);
      const WrenchJacobian3D J = wrench_jacobian(m, med, s.X, s.V, s.opt, true);
      REQUIRE(J.vertices.cols() == 3 * static_cast<Eigen::Index>(m.vertices.size()));
      const double sc = scale(J.vertices);
      double worst = 0;
      for (std::size_t i = 0; i < m.vertices.size(); ++i)
        for (int k = 0; k < 3; ++k) {
          TriMesh a = m, c = m;
          a.vertices[i][k] += h;
          c.vertices[i][k] -= h;
          const auto value = [&](const TriMesh& mm) {
            return which == 2 ? hot_path(mm, med, s.X, s.V, s.opt) : exact(mm, med, s.X, s.V, s.opt);
          };
          const Vec6 fd = (value(a) - value(c)) / (2 * h);
          worst = std::max(worst, (J.vertices.col(3 * i + k) - fd).cwiseAbs().maxCoeff() / sc);
        }
      INFO(law_name(which) << ": worst vertex-derivative error " << worst << " of the largest entry");
      CHECK(worst <= kFdTol);
    }
}

TEST_CASE("3D gradient: a submerged box dragged along x, in closed form", "[gradient3d]") {
  // Table law, strict rule: only the front face (n = +x, area ly lz) leads, at alpha = 90 deg
  // with k = (k_f, k_z) = the table's horizontal stress per depth there. Depth of its centroid
  // d = -z, so F = A d k: dF/dp_z = -A k, dF/dv_x = 0 (speed does not matter), and a sideways
  // velocity turns the force: dF_y/dv_y = A d k_f / |v| (the direction u = v / |v|).
  const double lx = 0.03, ly = 0.02, lz = 0.01, z = -0.05, speed = 0.2;
  const TriMesh m = P::box(lx, ly, lz, 0.005);
  Pose X;
  X.p_WB = Vector3d(0, 0, z);
  const Twist V{Vector3d(speed, 0, 0), Vector3d::Zero()};
  const Medium3D med = law(0);
  const WrenchJacobian3D J = wrench_jacobian(m, med, X, V, EvalOptions(), false);
  const auto k = test::wedge_table().horizontal_per_depth(kPi / 2);
  const double A = ly * lz, d = -z;
  const double kTol = 1e-12;  // sums of a few dozen elements
  CHECK(J.wrench.F.x() == Approx(A * d * k[0]).epsilon(kTol));
  CHECK(J.position(0, 2) == Approx(-A * k[0]).epsilon(kTol));
  CHECK(J.position(2, 2) == Approx(-A * k[1]).epsilon(kTol));
  CHECK(std::abs(J.velocity(0, 0)) <= kTol * A * d * std::abs(k[0]) / speed);
  CHECK(J.velocity(1, 1) == Approx(A * d * k[0] / speed).epsilon(kTol));
  CHECK(std::abs(J.position(0, 0)) <= kTol * A * std::abs(k[0]));  // a horizontal shift changes nothing
}

TEST_CASE("3D gradient: the result does not depend on the thread count", "[gradient3d]") {
  const TriMesh m = P::sphere(0.02, 64, 33);
  std::mt19937 rng(3);
  const Scene s = random_scene(m, rng, true);
  const Medium3D med = law(2);
  const WrenchJacobian3D a = wrench_jacobian(m, med, s.X, s.V, s.opt);
  WrenchJacobian3D b;
  tbb::task_arena one(1);
  one.execute([&] { b = wrench_jacobian(m, med, s.X, s.V, s.opt); });
  CHECK(a.wrench.F == b.wrench.F);
  CHECK(a.wrench.M == b.wrench.M);
  CHECK(a.rotation == b.rotation);
  CHECK(a.vertices == b.vertices);
}

TEST_CASE("3D gradient: a bad mesh is refused with the reason, a bad state flagged as evaluate() does",
          "[gradient3d]") {
  const TriMesh m = P::sphere(0.02, 8, 5);
  const Medium3D med = law(2);
  Pose X;
  X.p_WB.z() = -0.01;
  const Twist V{Vector3d(0.1, 0, 0), Vector3d::Zero()};
  const Evaluator ev(std::make_shared<const Surface>(m), med);
  auto ws = ev.make_workspace();
  // One rule for states (issue 17, finding 6): a skewed R (0.1 off, and just past
  // kRotationTolerance), a reflection, a NaN: the Jacobian returns the evaluator's flag with a
  // zero wrench and zero derivatives; just inside the tolerance both compute.
  Pose skew = X, edge = X, inside = X, mirror = X, nan = X;
  skew.R_WB(0, 1) = 0.1;
  edge.R_WB(0, 1) = 1.5 * kRotationTolerance;
  inside.R_WB(0, 1) = 0.5 * kRotationTolerance;
  mirror.R_WB(2, 2) = -1;
  nan.p_WB.x() = std::nan("");
  struct Case {
    Pose X;
    std::uint32_t flag;
  };
  for (const Case& c : {Case{skew, kBadRotation}, Case{edge, kBadRotation}, Case{mirror, kBadRotation},
                        Case{nan, kNonFiniteInput}, Case{inside, kEvalOk}}) {
    INFO("expected flag " << c.flag);
    const Wrench3D w = ev.evaluate(c.X, V, {}, ws);
    WrenchJacobian3D J;
    REQUIRE_NOTHROW(J = wrench_jacobian(m, med, c.X, V));
    CHECK(w.flags == c.flag);
    CHECK(J.wrench.flags == c.flag);
    if (c.flag != kEvalOk) {
      CHECK(w.F.norm() == 0.0);
      CHECK(J.wrench.F.norm() == 0.0);
      CHECK(J.position.norm() + J.rotation.norm() + J.velocity.norm() + J.omega.norm() + J.vertices.norm() == 0.0);
    } else {
      // R used as given moves the wrench by O(e), e = 0.5 kRotationTolerance here (the
      // evaluator's body-frame sums take R^T for R^-1, the Jacobian does not): 10 e bounds it.
      const Wrench3D exact = ev.evaluate(X, V, {}, ws);
      const double e = 0.5 * kRotationTolerance;
      CHECK(w.F.norm() > 0.0);
      CHECK((w.F - exact.F).norm() <= 10 * e * exact.F.norm());
      CHECK((J.wrench.F - exact.F).norm() <= 10 * e * exact.F.norm());
    }
  }
  TriMesh bad = m;
  bad.faces[3][1] = 999;
  CHECK_THROWS_WITH(wrench_jacobian(bad, med, X, V), Catch::Contains("face 3 refers to vertex 999"));
  bad = m;
  bad.vertices[2].y() = INFINITY;
  CHECK_THROWS_WITH(wrench_jacobian(bad, med, X, V), Catch::Contains("vertex 2 has a non-finite"));
  CHECK_THROWS_AS(wrench_jacobian(TriMesh{}, med, X, V), InputError);
}

TEST_CASE("3D gradient: with a leading ramp the velocity derivatives match central differences",
          "[gradient3d][ramp]") {
  // A sphere moving 11 degrees down: the elements near the leading boundary lie inside the
  // ramp (w = 0.2), so their weight, and the wrench, change smoothly with v; the Jacobian
  // differentiates the weight too. Central differences of the exact wrench (step 1e-7 m/s on
  // 0.1 m/s): truncation O(h^2) and rounding 1e-16 / 1e-7, so 1e-5 of the largest entry.
  const TriMesh m = P::sphere(0.02, 24, 13);
  Pose X;
  X.p_WB.z() = -0.005;
  EvalOptions o;
  o.lead_ramp = 0.2;
  for (int which : {1, 2, 3}) {
    INFO(law_name(which));
    const Medium3D med = law(which);
    const Twist V{Vector3d(0.1, 0.01, -0.02), Vector3d::Zero()};
    const WrenchJacobian3D J = wrench_jacobian(m, med, X, V, o, false);
    const double h = 1e-7;
    Eigen::Matrix<double, 6, 3> fd;
    for (int c = 0; c < 3; ++c) {
      Twist a = V, b = V;
      a.v_WB[c] += h;
      b.v_WB[c] -= h;
      fd.col(c) = (exact(m, med, X, a, o) - exact(m, med, X, b, o)) / (2 * h);
    }
    INFO("J\n" << J.velocity << "\nfd\n" << fd);
    CHECK((J.velocity - fd).cwiseAbs().maxCoeff() <= 1e-5 * fd.cwiseAbs().maxCoeff());
    // The hot path's value: Li's resampled speed fractions (1e-6); a generic table's bilinear
    // grid (1e-3, as in the first test).
    CHECK((J.wrench.F - hot_path(m, med, X, V, o).head<3>()).norm() <= (which == 3 ? 1e-3 : 1e-6) * J.wrench.F.norm());
  }
}

TEST_CASE("3D gradient: with an underside weight, the value is the evaluator's and the derivatives match central "
          "differences (issue 20)",
          "[gradient3d][underside]") {
  // The weight is a step in n_z: no face of these seeded scenes has n_z within a step of 0, so
  // the derivatives are those of w times the law; tolerances as in the two cases above.
  const double tol[kLaws] = {2e-5, 2e-6, 1e-11, 1e-3};
  std::mt19937 rng(23);
  const TriMesh m = P::sphere(0.02, 20, 11);
  for (int which = 0; which < kLaws; ++which) {
    INFO(law_name(which));
    Scene s = random_scene(m, rng, true);
    if (which == 0) {
      s.V.v_WB.z() = 0;
      s.V.w_WB = Vector3d(0, 0, s.V.w_WB.z());
    }
    s.opt.underside_weight = 0.9;
    const Medium3D med = law(which);
    const WrenchJacobian3D J = wrench_jacobian(m, med, s.X, s.V, s.opt, false);
    const Evaluator ev(std::make_shared<const Surface>(m), med);
    auto ws = ev.make_workspace();
    const Wrench3D w = ev.evaluate(s.X, s.V, s.opt, ws);
    Scene plain = s;
    plain.opt.underside_weight = 1.0;
    const Wrench3D w1 = ev.evaluate(plain.X, plain.V, plain.opt, ws);
    REQUIRE(w.flags == kEvalOk);
    CHECK((w.F - w1.F).norm() > 0.02 * w1.F.norm());  // the weight matters in these scenes
    CHECK((J.wrench.F - w.F).norm() <= tol[which] * w.F.norm());
    CHECK((J.wrench.M - w.M).norm() <= tol[which] * w.M.norm());
    for (int k = 0; k < 3; ++k) {
      Scene a = s, c = s;
      a.X.p_WB[k] += 1e-7, c.X.p_WB[k] -= 1e-7;
      const Vec6 fd = (exact(m, med, a.X, a.V, a.opt) - exact(m, med, c.X, c.V, c.opt)) / 2e-7;
      CHECK((J.position.col(k) - fd).cwiseAbs().maxCoeff() <= 1e-6 * scale(J.position));
    }
  }
}
