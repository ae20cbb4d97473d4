#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <random>
#include <sstream>
#include <vector>

#include "grft/angles.hpp"
#include "grft/error.hpp"
#include "grft/plane/section.hpp"

using namespace grft;
using Eigen::Vector2d;
using Catch::Contains;

namespace {
double polygon_area(const Polygon2& p) {
  double a2 = 0;
  for (std::size_t i = 0; i < p.vertices.size(); ++i) {
    const auto& u = p.vertices[i];
    const auto& v = p.vertices[(i + 1) % p.vertices.size()];
    a2 += u.x() * v.y() - v.x() * u.y();
  }
  return a2 / 2;
}
}  // namespace

TEST_CASE("cross-sections: exact areas and centred bounding boxes", "[section]") {
  const double D = 0.0254, R = D / 2;
  struct Case {
    CrossSection s;
    double area;
    Vector2d size;
  };
  const Case cases[] = {
      {CrossSection::cylinder(D), kPi * R * R, {D, D}},
      {CrossSection::square(D), D * D, {D, D}},
      {CrossSection::half_cylinder(D), kPi * R * R / 2, {D, R}},
      {CrossSection::half_cylinder(D, false), kPi * R * R / 2, {D, R}},
      {CrossSection::ellipse(0.03, 0.01), kPi * 0.015 * 0.005, {0.03, 0.01}},
      {CrossSection::plate(0.02, 0.001, deg2rad(90)), 0.02 * 0.001, {0.001, 0.02}},
      {CrossSection::plate(0.02, 0.0, deg2rad(30)), 0.0, {0.02 * std::cos(deg2rad(30)), 0.01}},
  };
  for (const auto& c : cases) {
    INFO(c.s.name());
    CHECK(c.s.area() == Approx(c.area).margin(1e-18));
    const auto [lo, hi] = c.s.bounds();
    CHECK((hi - lo).x() == Approx(c.size.x()));
    CHECK((hi - lo).y() == Approx(c.size.y()));
    CHECK((hi + lo).norm() < 1e-15);  // reference point at the centre of the bounding box
    // The inscribed polygon's area converges to the exact one; CCW gives a positive area.
    if (c.area > 0) CHECK(polygon_area(c.s.discretise(4096)) == Approx(c.area).epsilon(1e-5));
  }
}

TEST_CASE("cross-sections: discretisation counts and exact vertices", "[section]") {
  CHECK(CrossSection::cylinder(1).discretise(64).vertices.size() == 64);
  CHECK(CrossSection::half_cylinder(1).discretise(64).vertices.size() == 32 + 1);
  CHECK(CrossSection::square(1).discretise(64).vertices.size() == 4);
  CHECK(CrossSection::plate(1, 0, 1.0).discretise(64).vertices.size() == 2);
  for (const auto& v : CrossSection::cylinder(2).discretise(37).vertices) CHECK(v.norm() == Approx(1.0));
  CHECK_THROWS_WITH(CrossSection::cylinder(1).discretise(2), Contains("at least 3"));
}

TEST_CASE("cross-sections: polygons are repaired or refused", "[section][errors]") {
  // Clockwise unit square with a repeated vertex and a closing copy: reversed and cleaned.
  const CrossSection s = CrossSection::polygon({{0, 0}, {0, 1}, {0, 1}, {1, 1}, {1, 0}, {0, 0}});
  CHECK(s.area() == Approx(1.0));
  CHECK(s.pieces().size() == 4);
  CHECK(s.is_polygonal());
  CHECK_THROWS_WITH(CrossSection::polygon({{0, 0}, {1, 1}}), Contains("2 distinct vertices"));
  CHECK_THROWS_WITH(CrossSection::polygon({{0, 0}, {1, 1}, {2, 2}}), Contains("zero area"));
  CHECK_THROWS_WITH(CrossSection::polygon({{0, 0}, {1, std::nan("")}, {2, 0}}), Contains("vertex 2"));
  CHECK_THROWS_WITH(CrossSection::cylinder(-1), Contains("diameter") && Contains("> 0"));
  CHECK_THROWS_WITH(CrossSection::plate(1, -0.1, 0.5), Contains("thickness"));
  CHECK_THROWS_WITH(CrossSection::plate(1, 0.1, 4.0), Contains("[0, 180]"));
}

namespace {

// The independent reference of the simplicity test: integer coordinates, exact __int128
// orientation, every pair of edges (no sweep, no filter).
using P = std::array<long long, 2>;
__extension__ typedef __int128 Int128;  // GCC's; exact for products of two 57-bit differences
int orient_i(const P& a, const P& b, const P& c) {
  const Int128 d = static_cast<Int128>(b[0] - a[0]) * (c[1] - a[1]) - static_cast<Int128>(b[1] - a[1]) * (c[0] - a[0]);
  return d > 0 ? 1 : d < 0 ? -1 : 0;
}
bool on_i(const P& a, const P& b, const P& p) {
  return std::min(a[0], b[0]) <= p[0] && p[0] <= std::max(a[0], b[0]) && std::min(a[1], b[1]) <= p[1] &&
         p[1] <= std::max(a[1], b[1]);
}
bool simple_i(const std::vector<P>& v) {
  const std::size_t n = v.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const P &a = v[i], &b = v[(i + 1) % n], &c = v[j], &d = v[(j + 1) % n];
      if ((i + 1) % n == j || (j + 1) % n == i) {  // neighbours: only a fold back onto each other
        const P& shared = (i + 1) % n == j ? b : a;
        const P& p = (i + 1) % n == j ? a : c;
        const P& q = (i + 1) % n == j ? d : b;
        const auto same_side = [&](int k) { return (p[k] > shared[k]) == (q[k] > shared[k]) || p[k] == shared[k]; };
        const bool fold = orient_i(p, shared, q) == 0 && same_side(0) && same_side(1);
        if (fold) return false;
        continue;
      }
      const int o1 = orient_i(a, b, c), o2 = orient_i(a, b, d), o3 = orient_i(c, d, a), o4 = orient_i(c, d, b);
      if (o1 * o2 < 0 && o3 * o4 < 0) return false;
      if ((o1 == 0 && on_i(a, b, c)) || (o2 == 0 && on_i(a, b, d)) || (o3 == 0 && on_i(c, d, a)) ||
          (o4 == 0 && on_i(c, d, b)))
        return false;
    }
  return true;
}

}  // namespace

TEST_CASE("polygon: an outline that crosses, touches or folds onto itself is refused, exactly (issue 37)",
          "[section][polygon]") {
  using grft::CrossSection;
  using V = std::vector<Eigen::Vector2d>;
  // The bow-tie (its signed area is 0, so it was once taken for "all on one line"), a figure
  // eight touching at a vertex, a spike folding back along its own edge, a vertex on another edge.
  const V bowtie{{0, 0}, {0.02, 0.02}, {0, 0.02}, {0.02, 0}};
  CHECK_THROWS_WITH(CrossSection::polygon(bowtie), Catch::Contains("intersects itself") && Catch::Contains("edge 1"));
  const V eight{{0, 0}, {1, 0}, {1, 1}, {2, 1}, {2, 2}, {1, 2}, {1, 1}, {0, 1}};
  CHECK_THROWS_WITH(CrossSection::polygon(eight), Catch::Contains("intersects itself"));
  const V spike{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 3}, {1, 1.5}, {0, 1}};
  CHECK_THROWS_WITH(CrossSection::polygon(spike), Catch::Contains("intersects itself"));
  const V touch{{0, 0}, {2, 0}, {2, 2}, {1, 0}, {0, 2}};  // vertex 4 lies on edge 1
  CHECK_THROWS_WITH(CrossSection::polygon(touch), Catch::Contains("intersects itself"));
  CHECK_THROWS_WITH(CrossSection::polygon(V{{0, 0}, {1, 1}, {3, 3}}), Catch::Contains("on one line"));
  // Exactness where a tolerance would guess: edge 1 runs along y = x; vertex 4 comes down onto
  // it (refused), or stops one ulp above it (simple). Every point of edge 1 has x == y, so the
  // touch is exact, and the ulp is far below any tolerance a filter could carry.
  const auto notch = [](double mz) {
    return V{{0.1, 0.1}, {0.7, 0.7}, {0.7, 0.9}, {0.5, mz}, {0.3, 0.9}};
  };
  CHECK_THROWS_WITH(CrossSection::polygon(notch(0.5)), Catch::Contains("edge 1") && Catch::Contains("edge 3"));
  CHECK(CrossSection::polygon(notch(std::nextafter(0.5, 1.0))).area() > 0);
  // Random outlines on a coarse grid, full of exact collinearities and touches: the sweep with
  // floating-point filter and expansions against integer arithmetic over every pair. Both
  // verdicts occur often (counted), so neither side of the comparison is idle.
  std::mt19937 rng(37);
  int simple = 0, refused = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const int n = 3 + static_cast<int>(rng() % 7);
    std::vector<P> ip;
    for (int i = 0; i < n; ++i) {
      const P p{static_cast<long long>(rng() % 6), static_cast<long long>(rng() % 6)};
      if (!ip.empty() && p == ip.back()) continue;
      ip.push_back(p);
    }
    while (ip.size() > 1 && ip.front() == ip.back()) ip.pop_back();
    if (ip.size() < 3) continue;
    // Scaled by 1/64 + an offset of 0.1 (inexact in binary): the doubles the library sees are not
    // the grid's, so the reference is computed on the same doubles, re-scaled exactly (2^56: their
    // last bit, for values in [1/16, 1/8) and [1/8, 1/4)).
    V dv;
    std::vector<P> ref;
    for (const auto& p : ip) {
      const Eigen::Vector2d d(0.1 + static_cast<double>(p[0]) / 64, 0.1 + static_cast<double>(p[1]) / 64);
      dv.push_back(d);
      ref.push_back({std::llround(std::ldexp(d.x(), 56)), std::llround(std::ldexp(d.y(), 56))});
      REQUIRE(std::ldexp(static_cast<double>(ref.back()[0]), -56) == d.x());
      REQUIRE(std::ldexp(static_cast<double>(ref.back()[1]), -56) == d.y());  // the re-scaling is exact
    }
    const bool lib = !grft::polygon_self_intersection(dv).has_value();
    const bool want = simple_i(ref);
    std::ostringstream grid;
    for (const auto& p : ip) grid << "(" << p[0] << "," << p[1] << ") ";
    INFO("trial " << trial << ": " << grid.str());
    REQUIRE(lib == want);
    (want ? simple : refused)++;
  }
  CHECK(simple > 300);
  CHECK(refused > 300);
}

TEST_CASE("section: from_pieces gives the section back exactly, and refuses pieces that do not close", "[section]") {
  for (const CrossSection& cs : {CrossSection::cylinder(0.0254), CrossSection::half_cylinder(0.0254, false),
                                 CrossSection::plate(0.02, 0.002, 0.5)}) {
    const CrossSection again = CrossSection::from_pieces(cs.name(), cs.pieces());
    CHECK(again.area() == cs.area());
    const Polygon2 a = cs.discretise(64), b = again.discretise(64);
    REQUIRE(a.vertices.size() == b.vertices.size());
    for (std::size_t i = 0; i < a.vertices.size(); ++i) CHECK(a.vertices[i] == b.vertices[i]);
  }
  auto pieces = CrossSection::square(0.02).pieces();
  pieces.pop_back();
  CHECK_THROWS_WITH(CrossSection::from_pieces("open", pieces), Contains("must join into one closed outline"));
  CHECK_THROWS_WITH(CrossSection::from_pieces("none", {}), Contains("at least one piece"));
  CHECK_THROWS_WITH(CrossSection::from_pieces("flat", {EllipticArc{{0, 0}, 0.01, 0.0, 0.0, 2 * kPi}}),
                    Contains("radii must be positive"));
  CHECK_THROWS_WITH(CrossSection::from_pieces("back", {EllipticArc{{0, 0}, 0.01, 0.01, 1.0, 0.5}}),
                    Contains("t0 < t1"));
  CHECK_THROWS_WITH(
      CrossSection::from_pieces("nan", {Segment{{0, 0}, {std::nan(""), 0}}, Segment{{std::nan(""), 0}, {0, 0}}}),
      Contains("finite"));
  // Pieces that close but would give a wrong force: a clockwise outline (its normals point
  // inward), and a bow-tie (it crosses itself), as CrossSection::polygon refuses them.
  std::vector<Piece> clockwise;
  const auto sq = CrossSection::square(0.02).pieces();
  for (auto it = sq.rbegin(); it != sq.rend(); ++it) {
    const auto& g = std::get<Segment>(*it);
    clockwise.emplace_back(Segment{g.b, g.a});
  }
  CHECK_THROWS_WITH(CrossSection::from_pieces("cw", clockwise), Contains("counter-clockwise"));
  const Eigen::Vector2d p0(0, 0), p1(0.02, 0.02), p2(0.02, 0), p3(0, 0.02);
  CHECK_THROWS_WITH(
      CrossSection::from_pieces("bowtie", {Segment{p0, p1}, Segment{p1, p2}, Segment{p2, p3}, Segment{p3, p0}}),
      Contains("intersects itself"));
}
