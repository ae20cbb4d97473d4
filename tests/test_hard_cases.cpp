// The catalogue of hard numerical cases (docs/hard_cases.md): each has a reference value or an
// invariant. Names start with "hard:" so `ctest -R hard` runs them alone.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "grft/angles.hpp"
#include "grft/body/evaluator.hpp"
#include "grft/plane/integrate2d.hpp"
#include "grft/media/wedge_model.hpp"
#include "test_common.hpp"

using namespace grft;
using Eigen::Vector3d;

namespace {
const PlateTable& wedge() { return test::wedge_table(); }
// A table whose stress does not vanish at 0 and 180 degrees (as a DEM table need not).
const PlateTable& open_ends() {
  static const PlateTable t = PlateTable::parse_csv(
      "# depth_m: 0.04\n# source: "
      "file\nalpha_deg,sigma_Pa,tau_Pa\n0,500,-135\n45,4000,-300\n90,3800,500\n135,1400,380\n180,300,81\n");
  return t;
}
Wrench3D run3d(const TriMesh& m, const Medium3D& med, const Vector3d& p, const Vector3d& v) {
  const Evaluator ev(std::make_shared<const Surface>(m), med);
  auto ws = ev.make_workspace();
  Pose X;
  X.p_WB = p;
  Twist V;
  V.v_WB = v;
  return ev.evaluate(X, V, {}, ws);
}
constexpr double kUlp = std::numeric_limits<double>::epsilon();
}  // namespace

TEST_CASE("hard: alpha at 0, 90 and 180 degrees and one ulp either side", "[hard]") {
  for (const PlateTable* t : {&wedge(), &open_ends()}) {
    for (double a : {0.0, kPi / 2, kPi}) {
      const double lo = std::nextafter(a, -1.0), hi = std::nextafter(a, 4.0);
      // Inside [0, pi] the interpolant is continuous: one ulp moves sigma by ~ulp * |sigma'|.
      const double s = t->sigma(a), bound = 1e-9 * (std::abs(s) + 1.0);
      if (a > 0) CHECK(std::abs(t->sigma(lo) - s) <= bound);
      if (a < kPi) CHECK(std::abs(t->sigma(hi) - s) <= bound);
      // One ulp outside is rounding noise from a normal: clamped to the end, not refused.
      if (a == 0.0) CHECK(t->sigma(lo) == t->sigma(0.0));
      if (a == kPi) CHECK(t->sigma(hi) == t->sigma(kPi));
    }
  }
}

TEST_CASE("hard: an edge turning from trailing to leading", "[hard][grazing]") {
  // A zero-thickness plate at angle alpha -> 0: its leading face's force tends to
  // l w d (f_x, f_z)(0); at exactly 0 both faces are parallel to the motion and feel nothing.
  // The jump is the model's (stress at alpha = 0 times the area), and it vanishes for the
  // wedge table, where sigma(0) = tau(0) = 0.
  const double w = 0.02, L = 0.1, d = 0.04;
  for (const PlateTable* t : {&wedge(), &open_ends()}) {
    const Medium2D m = *t;
    const Wrench2D tiny = integrate(m, CrossSection::plate(w, 0.0, 1e-9).discretise(8), {d, L});
    const Wrench2D zero = integrate(m, CrossSection::plate(w, 0.0, 0.0).discretise(8), {d, L});
    // (the edge's angle comes back from its vertices to ~1e-16 rad; sigma is steep there)
    CHECK(tiny.Fz == Approx(L * w * t->fz(1e-9)).epsilon(1e-5).margin(1e-15));
    // and the table itself is continuous into alpha = 0 (to 1e-6 of its 90-degree stress).
    CHECK(std::abs(t->fz(1e-9) - t->fz(0.0)) <= 1e-6 * t->sigma(kPi / 2));
    CHECK(zero.Fx == 0.0);
    CHECK(zero.Fz == 0.0);
  }
}

TEST_CASE("hard: faces and vertices exactly in the free surface", "[hard][surface]") {
  // Box with its top face exactly at z = h: the top feels nothing (grazing and at depth 0);
  // the front face integrates depth from 0 to lz exactly, clipped or not.
  const double lx = 0.03, ly = 0.1, lz = 0.02;
  const auto k = wedge().horizontal_per_depth(kPi / 2);
  for (double cell : {1.0, 0.005}) {
    const Wrench3D w = run3d(primitives::box(lx, ly, lz, cell), PlateTable3D(wedge()), {0, 0, -lz / 2}, {0.1, 0, 0});
    CHECK(w.F.x() == Approx(k[0] * ly * lz * lz / 2).epsilon(1e-5));
    // Elements touching the surface take the exact clip path; the result is the same.
  }
  // 2D: a square rod whose top edge lies in the surface.
  const Wrench2D s = integrate(wedge(), CrossSection::square(0.02).discretise(4), {0.01, 0.1});
  CHECK(s.Fx == Approx(0.1 * k[0] * 0.02 * 0.02 / 2).epsilon(1e-12));
}

TEST_CASE("hard: very deep bodies: the force is linear in depth", "[hard][scale]") {
  const TriMesh m = primitives::sphere(0.02, 32, 17);
  const Vector3d f1 = run3d(m, Rft3D(), {0, 0, -1.0}, {0.1, 0, 0}).F;
  const Vector3d f2 = run3d(m, Rft3D(), {0, 0, -10.0}, {0.1, 0, 0}).F;
  const Vector3d f3 = run3d(m, Rft3D(), {0, 0, -1000.0}, {0.1, 0, 0}).F;
  // F(d) = a + b d for a submerged body; a is O(r) against b d: collinear to rounding.
  const Vector3d b = (f3 - f2) / 990.0;
  CHECK((f2 - f1 - 9.0 * b).norm() <= 1e-9 * f3.norm());
  CHECK(std::isfinite(f3.norm()));
}

TEST_CASE("hard: tiny and huge bodies scale as the model says (F ~ L^3)", "[hard][scale]") {
  // Stress per unit depth times depth (~ L) times area (~ L^2): geometrically similar
  // placements scale as L^3, from 1e-6 m to 1e3 m.
  const double base = 0.02;
  const Wrench2D w0 = integrate(wedge(), CrossSection::cylinder(base).discretise(64), {0.7 * base, 5 * base});
  const Wrench3D v0 = run3d(primitives::sphere(base, 32, 17), Li3D(), {0, 0, -0.3 * base}, {0.1, 0, 0});
  for (double L : {1e-6, 1e3}) {
    const double s = L / base, s3 = s * s * s;
    const Wrench2D w = integrate(wedge(), CrossSection::cylinder(L).discretise(64), {0.7 * L, 5 * L});
    CHECK(w.Fx == Approx(w0.Fx * s3).epsilon(1e-11));
    CHECK(w.Fz == Approx(w0.Fz * s3).epsilon(1e-11));
    CHECK(w.My == Approx(w0.My * s3 * s).epsilon(1e-10));
    const Wrench3D v = run3d(primitives::sphere(L, 32, 17), Li3D(), {0, 0, -0.3 * L}, {0.1, 0, 0});
    CHECK((v.F - v0.F * s3).norm() <= 1e-10 * v0.F.norm() * s3);
  }
}

TEST_CASE("hard: slivers and nearly degenerate triangles", "[hard][mesh]") {
  // Each side of a cube is two triangles (a, b, c), (a, c, d) sharing the diagonal ac; both are
  // split at q = a + 1e-8 (c - a), giving slivers a-b-q and a-q-d of aspect ratio ~1e8 and a
  // mesh that stays closed (q is a shared vertex). The force must equal the plain cube's.
  const double h = 0.01;
  TriMesh plain = primitives::box(2 * h, 2 * h, 2 * h, 1.0);
  TriMesh slivers;
  slivers.vertices = plain.vertices;
  REQUIRE(plain.faces.size() == 12);
  for (std::size_t f = 0; f < plain.faces.size(); f += 2) {
    const auto& t = plain.faces[f];
    const int a = t[0], b = t[1], c = t[2], d = plain.faces[f + 1][2];
    REQUIRE(plain.faces[f + 1][0] == a);
    REQUIRE(plain.faces[f + 1][1] == c);
    const int q = static_cast<int>(slivers.vertices.size());
    slivers.vertices.push_back(plain.vertices[a] + 1e-8 * (plain.vertices[c] - plain.vertices[a]));
    slivers.faces.push_back({a, b, q});  // sliver
    slivers.faces.push_back({q, b, c});
    slivers.faces.push_back({a, q, d});  // sliver
    slivers.faces.push_back({q, c, d});
  }
  for (const Medium3D& med : {Medium3D(PlateTable3D(wedge())), Medium3D(Li3D()), Medium3D(Rft3D()),
                              Medium3D(Generic3D(test::dem_generic()))}) {
    const Vector3d p(0, 0, -0.004), v(0.1, 0.03, 0.0);
    const Wrench3D a = run3d(plain, med, p, v), b = run3d(slivers, med, p, v);
    CHECK((a.F - b.F).norm() <= 1e-9 * a.F.norm());
    CHECK((a.M - b.M).norm() <= 1e-9 * a.F.norm() * h);
  }
}

TEST_CASE("hard: near-zero and huge speeds", "[hard][speed]") {
  // Quasi-static: the force depends on the direction only; from 1e-8 m/s to 1e3 m/s it is the
  // same, and at or below the 1e-9 m/s floor it is zero and flagged.
  const TriMesh m = primitives::sphere(0.01, 24, 13);
  const Vector3d ref = run3d(m, Li3D(), {0, 0, -0.02}, {1.0, 0, 0}).F;
  for (double s : {1e-8, 1e-3, 1e3})
    CHECK((run3d(m, Li3D(), {0, 0, -0.02}, {s, 0, 0}).F - ref).norm() <= 1e-12 * ref.norm());
  const Wrench3D w = run3d(m, Li3D(), {0, 0, -0.02}, {1e-10, 0, 0});
  CHECK(w.F.norm() == 0.0);
  CHECK((w.flags & kSpeedBelowFloor));
}
