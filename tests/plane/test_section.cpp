#include <catch2/catch.hpp>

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
