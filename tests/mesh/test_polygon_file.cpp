#include <catch2/catch.hpp>

#include "grft/error.hpp"
#include "grft/plane/integrate2d.hpp"
#include "grft/mesh/polygon_file.hpp"
#include "test_common.hpp"

using namespace grft;
using Catch::Contains;

TEST_CASE("polygon files: parsing, repair and the report", "[mesh][polygon]") {
  // Clockwise square in millimetres, comma and space separated, with comments and a closing copy.
  const std::string text =
      "# a square rod, mm\n-12.7 -12.7\n-12.7, 12.7  # left\n12.7 12.7\n\n12.7,-12.7\n-12.7 -12.7\n";
  mesh::PolygonReport rep;
  const CrossSection s = mesh::checked_polygon(mesh::parse_polygon_text(text, "sq.txt", 1e-3), "sq.txt", &rep);
  CHECK(rep.vertices_read == 5);
  CHECK(rep.duplicates_removed == 1);
  CHECK(rep.reversed);
  CHECK(rep.area == Approx(0.0254 * 0.0254));
  CHECK(rep.summary().find("reversed") != std::string::npos);
  // The same force as the built-in square rod (an independent construction of the same outline).
  const Medium2D m = Li2013();
  const Wrench2D a = integrate(m, s.discretise(8), {0.04, 0.1});
  const Wrench2D b = integrate(m, CrossSection::square(0.0254).discretise(8), {0.04, 0.1});
  CHECK(a.Fx == Approx(b.Fx).epsilon(test::kSumTol));
  CHECK(a.Fz == Approx(b.Fz).epsilon(test::kSumTol));
  CHECK(a.My == Approx(b.My).margin(1e-15));
}

TEST_CASE("polygon files: broken outlines are refused with the reason", "[mesh][polygon][errors]") {
  const auto check = [](const std::string& text) {
    return mesh::checked_polygon(mesh::parse_polygon_text(text, "p.txt"), "p.txt");
  };
  CHECK_THROWS_WITH(check("0 0\n1 1\n0 1\n1 0\n"), Contains("intersects itself"));  // bow tie
  CHECK_THROWS_WITH(check("0 0\n1 1\n"), Contains("2 distinct vertices"));
  CHECK_THROWS_WITH(check("0 0\n1 1\n2 2\n"), Contains("zero area"));
  CHECK_THROWS_WITH(check("0 0\n1 2 3\n2 2\n"), Contains("p.txt:2") && Contains("two numbers"));
  CHECK_THROWS_WITH(check("0 0\n1 x\n2 2\n"), Contains("p.txt:2") && Contains("not a pair of numbers"));
  CHECK_THROWS_WITH(check("0 0\n1 nan\n2 2\n"), Contains("p.txt:2") && Contains("finite"));
  CHECK_THROWS_WITH(check("# nothing\n\n"), Contains("no vertices"));
  static const char garbage[] = "\x01\x02\xff garbage\n";
  CHECK_THROWS_WITH(check(std::string(garbage, sizeof garbage - 1)), Contains("p.txt:1"));
  CHECK_THROWS_AS(mesh::read_polygon_file("/nonexistent/poly.txt"), InputError);
  CHECK_THROWS_WITH(mesh::parse_polygon_text("0 0\n", "p.txt", -1.0), Contains("scale"));
}

TEST_CASE("polygon files: the shipped example shape reads cleanly", "[mesh][polygon][data]") {
  mesh::PolygonReport rep;
  const CrossSection s = mesh::read_polygon_file(test::source_path("data/shapes/wedge_nose.txt"), 1.0, &rep);
  CHECK(s.area() > 0.0);
  CHECK(rep.vertices_read >= 3);
}
