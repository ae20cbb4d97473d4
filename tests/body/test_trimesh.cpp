#include <catch2/catch.hpp>

#include "grft/angles.hpp"
#include "grft/error.hpp"
#include "grft/body/surface.hpp"
#include "grft/body/trimesh.hpp"

using namespace grft;
namespace P = grft::primitives;

TEST_CASE("primitives: closed, outward, with the right volume and area", "[trimesh]") {
  // Exact for flat-faced shapes; inscribed curved shapes converge at second order, so the
  // tolerance is a few times (2 pi / segments)^2.
  const double r = 0.02;
  CHECK(P::box(0.1, 0.2, 0.05, 0.01).volume() == Approx(0.1 * 0.2 * 0.05).epsilon(1e-12));
  CHECK(P::box(0.1, 0.2, 0.05, 0.01).area() == Approx(2 * (0.02 + 0.005 + 0.01)).epsilon(1e-12));
  CHECK(P::sphere(r, 200, 100).volume() == Approx(4.0 / 3 * kPi * r * r * r).epsilon(1e-3));
  CHECK(P::sphere(r, 200, 100).area() == Approx(4 * kPi * r * r).epsilon(1e-3));
  CHECK(P::ellipsoid(0.03, 0.02, 0.01, 200, 100).volume() == Approx(4.0 / 3 * kPi * 0.03 * 0.02 * 0.01).epsilon(1e-3));
  CHECK(P::cylinder(0.0254, 0.1, 256).volume() == Approx(kPi * 0.0127 * 0.0127 * 0.1).epsilon(1e-3));
  CHECK(P::half_cylinder(0.0254, 0.1, 256).volume() == Approx(kPi * 0.0127 * 0.0127 * 0.05).epsilon(1e-3));
  CHECK(P::cone(0.02, 0.05, 256).volume() == Approx(kPi * 0.0004 * 0.05 / 3).epsilon(1e-3));
  CHECK(P::plate(0.03, 0.1, 0.002, deg2rad(40), 0.01).volume() == Approx(0.03 * 0.1 * 0.002).epsilon(1e-12));
  const TriMesh poly =
      P::extrude(CrossSection::polygon({{0, 0}, {0.02, -0.01}, {0.03, 0.01}, {0.015, 0.002}, {0.01, 0.02}}), 0.1, 16);
  CHECK(poly.volume() ==
        Approx(CrossSection::polygon({{0, 0}, {0.02, -0.01}, {0.03, 0.01}, {0.015, 0.002}, {0.01, 0.02}}).area() * 0.1)
            .epsilon(1e-12));
}

TEST_CASE("surface: element arrays, dropped faces and refusals", "[surface][errors]") {
  TriMesh m = P::box(1, 1, 1, 1);
  m.faces.push_back({0, 0, 1});  // degenerate
  const Surface s(m);
  CHECK(s.size() == 12);
  CHECK(s.dropped_faces() == 1);
  CHECK(s.total_area() == Approx(6.0));
  for (std::size_t i = 0; i < s.size(); ++i) {
    CHECK(std::hypot(s.nx()[i], s.ny()[i], s.nz()[i]) == Approx(1.0));
    // outward: the normal points away from the centre
    CHECK(s.nx()[i] * s.cx()[i] + s.ny()[i] * s.cy()[i] + s.nz()[i] * s.cz()[i] > 0);
  }
  TriMesh bad = P::box(1, 1, 1, 1);
  bad.faces[3][1] = 99;
  CHECK_THROWS_WITH(Surface(bad), Catch::Contains("face 3") && Catch::Contains("vertex 99"));
  bad = P::box(1, 1, 1, 1);
  bad.vertices[2].y() = std::nan("");
  CHECK_THROWS_WITH(Surface(bad), Catch::Contains("vertex 2") && Catch::Contains("non-finite"));
  CHECK_THROWS_WITH(Surface(TriMesh{}), Catch::Contains("no faces"));
  CHECK_THROWS_AS(P::sphere(-1, 10, 10), InputError);
  CHECK_THROWS_AS(P::sphere(1, 2, 10), InputError);
  // Absurd resolutions are refused before any allocation.
  CHECK_THROWS_WITH(P::sphere(1, 100000, 100000), Catch::Contains("limit is 1e7"));
  CHECK_THROWS_WITH(P::box(1, 1, 1, 1e-5), Catch::Contains("limit is 1e7"));
  CHECK_THROWS_WITH(CrossSection::cylinder(1).discretise(2000000000), Catch::Contains("at most 1e7"));
}
