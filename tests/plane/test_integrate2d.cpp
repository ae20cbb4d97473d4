#include <catch2/catch.hpp>

#include <random>

#include "grft/angles.hpp"
#include "grft/error.hpp"
#include "grft/plane/integrate2d.hpp"
#include "grft/media/wedge_model.hpp"
#include "test_common.hpp"

using namespace grft;
using Eigen::Vector2d;
using test::kSumTol;

namespace {
const PlateTable& wedge_table() {
  static const PlateTable t = PlateTable::read_csv(test::source_path("data/tables/wedge_ding2011.csv"));
  return t;
}
const double kD = 0.0254, kL = 0.10, kDepth = 0.04;
}  // namespace

TEST_CASE("2D engine: a zero-thickness plate at the table's depth reproduces the table", "[integrate2d]") {
  const Medium2D m = wedge_table();
  for (double a_deg : {1.0, 10.0, 45.0, 60.0, 90.0, 97.0, 135.0, 170.0, 179.0}) {
    const double a = deg2rad(a_deg), w = 0.0254;
    const Wrench2D f = integrate(m, CrossSection::plate(w, 0.0, a).discretise(16), {wedge_table().depth(), kL});
    INFO("alpha " << a_deg);
    CHECK(f.Fx == Approx(kL * w * wedge_table().fx(a)).epsilon(kSumTol));
    CHECK(f.Fz == Approx(kL * w * wedge_table().fz(a)).epsilon(kSumTol));
  }
  // The same with Li 2013: the element feels zeta * alpha * depth.
  const Li2013 li;
  const auto k = li.horizontal_per_depth(deg2rad(30));
  const Wrench2D f = integrate(li, CrossSection::plate(0.02, 0.0, deg2rad(30)).discretise(16), {0.05, kL});
  CHECK(f.Fx == Approx(kL * 0.02 * 0.05 * k[0]).epsilon(kSumTol));
  CHECK(f.Fz == Approx(kL * 0.02 * 0.05 * k[1]).epsilon(kSumTol));
}

TEST_CASE("2D engine: lift order of the paper's rods with the shipped wedge table", "[integrate2d][convention]") {
  const Medium2D m = wedge_table();
  const Placement2D at{kDepth, kL};
  const double cyl = integrate(m, CrossSection::cylinder(kD).discretise(256), at).Fz;
  const double sq = integrate(m, CrossSection::square(kD).discretise(256), at).Fz;
  const double half = integrate(m, CrossSection::half_cylinder(kD).discretise(256), at).Fz;
  CHECK(cyl > sq);
  CHECK(sq > 0.0);
  CHECK(0.0 > half);
  // Curved side down sees only 0 <= alpha <= 90 on its leading side: lift is upward.
  CHECK(integrate(m, CrossSection::half_cylinder(kD, false).discretise(256), at).Fz > 0.0);
  // |F_z| grows with depth for all three (the paper's Fig. 1b).
  for (const auto& s : {CrossSection::cylinder(kD), CrossSection::square(kD), CrossSection::half_cylinder(kD)}) {
    double prev = 0;
    for (double d = kD / 2; d <= 0.1; d += 0.005) {
      const double fz = std::abs(integrate(m, s.discretise(128), {d, kL}).Fz);
      CHECK(fz > prev);
      prev = fz;
    }
  }
}

TEST_CASE("2D engine: the square rod's faces parallel to the motion carry nothing", "[integrate2d][convention]") {
  const Medium2D m = wedge_table();
  std::vector<EdgeForce> edges;
  const Wrench2D w = integrate(m, CrossSection::square(kD).discretise(8), {kDepth, kL}, {}, &edges);
  REQUIRE(edges.size() == 4);
  CHECK(edges[0].leading);  // front face, n = +x
  for (int i = 1; i < 4; ++i) CHECK_FALSE(edges[i].leading);
  // Only the front face: F = l k(90) * side * depth of centre.
  const auto k = wedge_table().horizontal_per_depth(kPi / 2);
  CHECK(w.Fx == Approx(kL * k[0] * kD * kDepth).epsilon(kSumTol));
  CHECK(w.Fz == Approx(kL * k[1] * kD * kDepth).epsilon(kSumTol));
  // One ulp of rounding in a top vertex (n_x ~ 7e-17) stays below the grazing tolerance...
  const double up = std::nextafter(kD / 2, 1.0);
  const Polygon2 noisy{{{kD / 2, -kD / 2}, {kD / 2, kD / 2}, {-kD / 2, up}, {-kD / 2, -kD / 2}}};
  CHECK(integrate(m, noisy, {kDepth, kL}).Fz == Approx(w.Fz).epsilon(kSumTol));
  // ...and a zero tolerance would switch the face on at alpha ~ 180 deg. The wedge table has
  // sigma = tau = 0 there (W = c sin alpha), so it feels nothing; Li 2013 as published does not
  // vanish at 180 deg and shows the jump the tolerance exists to avoid (with the default
  // tension rule its push on the top face, which pulls the face outward, is clipped).
  Options2D strict;
  strict.grazing_tolerance = 0.0;
  CHECK(integrate(m, noisy, {kDepth, kL}, strict).Fz == Approx(w.Fz).epsilon(kSumTol));
  const Medium2D li = test::li_published();
  const double li_default = integrate(li, noisy, {kDepth, kL}).Fz;
  CHECK(li_default == Approx(integrate(li, CrossSection::square(kD).discretise(4), {kDepth, kL}).Fz).epsilon(kSumTol));
  CHECK(integrate(li, noisy, {kDepth, kL}, strict).Fz > 1.5 * li_default);
}

TEST_CASE("2D engine: partial submersion against a hand-computed case", "[integrate2d]") {
  // Square rod of side s with its centre on the surface: only the lower half of the front
  // face is submerged; int depth ds = (s/2)^2 / 2, and about the centre (0, 0)
  // int (r - p) depth ds = (s/2 * s^2/8, -(s/2)^3/3).
  const Medium2D m = wedge_table();
  const double s = kD;
  const auto k = wedge_table().horizontal_per_depth(kPi / 2);
  const Wrench2D w = integrate(m, CrossSection::square(s).discretise(8), {0.0, kL});
  CHECK(w.Fx == Approx(kL * k[0] * s * s / 8).epsilon(kSumTol));
  CHECK(w.Fz == Approx(kL * k[1] * s * s / 8).epsilon(kSumTol));
  const double Rx = s / 2 * s * s / 8, Rz = -s * s * s / 24;
  CHECK(w.My == Approx(kL * (Rz * k[0] - Rx * k[1])).epsilon(kSumTol));
  // Touching the surface from above, or wholly above it: nothing.
  for (double d : {-s / 2, -s, -1.0}) {
    const Wrench2D u = integrate(m, CrossSection::cylinder(s).discretise(64), {d, kL});
    CHECK(u.Fx == 0.0);
    CHECK(u.Fz == 0.0);
    CHECK(u.My == 0.0);
  }
}

TEST_CASE("2D engine: a horizontal shift changes no force, torque moves by r x F", "[integrate2d][invariance]") {
  const Medium2D m = wedge_table();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const auto& s :
       {CrossSection::cylinder(kD), CrossSection::half_cylinder(kD), CrossSection::ellipse(0.03, 0.012)}) {
    const Polygon2 poly = s.discretise(200);
    for (double depth : {0.004, 0.04}) {
      const Wrench2D w0 = integrate(m, poly, {depth, kL});
      for (int k = 0; k < 5; ++k) {
        Placement2D shifted{depth, kL, 0.0, 10.0 * u(rng)};
        const Wrench2D w1 = integrate(m, poly, shifted);
        const double scale = std::abs(w0.Fx) + std::abs(w0.Fz);
        CHECK(std::abs(w1.Fx - w0.Fx) <= kSumTol * scale);
        CHECK(std::abs(w1.Fz - w0.Fz) <= kSumTol * scale);
        // About the (moving) reference point the torque is the same; the lever arm of the
        // shift (|x| <= 10 m) amplifies rounding, hence the factor 10 / size.
        CHECK(std::abs(w1.My - w0.My) <= kSumTol * scale * (10.0 + kD));
        // Torque about another point: the engine summing about q equals the shift rule.
        const Vector2d q(u(rng), u(rng));
        Options2D o;
        o.moment_point = q;
        const Wrench2D wq = integrate(m, poly, shifted, o);
        CHECK(std::abs(wq.My - w1.about(q).My) <= kSumTol * scale * 12.0);
        CHECK(wq.point == q);
      }
    }
  }
}

TEST_CASE("2D engine: per-edge contributions add up to the total", "[integrate2d]") {
  const Medium2D m = Li2013();
  std::vector<EdgeForce> edges;
  const Wrench2D w = integrate(m, CrossSection::cylinder(kD).discretise(64), {0.005, kL}, {}, &edges);
  double fx = 0, fz = 0, my = 0;
  int leading = 0;
  for (const auto& e : edges) {
    fx += e.Fx, fz += e.Fz, my += e.My;
    leading += e.leading;
    if (!e.leading) CHECK(std::isnan(e.alpha));
  }
  // Vertices start at the bottom (t = -pi/2); edge k's normal points at t = -pi/2 + (2k + 1) pi/64,
  // so edges 0..31 face forward: half of them lead.
  CHECK(leading == 32);
  CHECK(fx == Approx(w.Fx).epsilon(kSumTol));
  CHECK(fz == Approx(w.Fz).epsilon(kSumTol));
  CHECK(my == Approx(w.My).epsilon(kSumTol));
}

TEST_CASE("2D engine: bad placement and polygons are refused", "[integrate2d][errors]") {
  const Medium2D m = wedge_table();
  const Polygon2 p = CrossSection::cylinder(kD).discretise(16);
  CHECK_THROWS_WITH(integrate(m, p, {kDepth, 0.0}), Catch::Contains("length"));
  CHECK_THROWS_WITH(integrate(m, p, {std::nan(""), kL}), Catch::Contains("depth"));
  CHECK_THROWS_WITH(integrate(m, Polygon2{{{0, 0}}}, {kDepth, kL}), Catch::Contains("at least 2"));
  CHECK_THROWS_WITH(integrate(m, Polygon2{{{0, 0}, {1, INFINITY}}}, {kDepth, kL}), Catch::Contains("vertex 2"));
}
