// Polygons to triangles (grft's OBJ, OFF and PLY readers): the triangulation of a planar
// polygon is its Delaunay triangulation (checked by the empty-circle property, an independent
// criterion), and a corner lying in an edge (CAD exports leave such points where a neighbour
// face has a vertex) never becomes a triangle of no area, in any orientation. Found on Blender
// OBJ files of a legged robot (unitree_ros b2): the first ears found folded non-planar n-gons
// over their neighbours, and grft refused a calf and a foot for 116 and 265 self-intersections
// that CGAL's own triangulation does not have.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "grft/angles.hpp"
#include "mesh/mesh_internal.hpp"
#include "../test_common.hpp"

using grft::mesh::detail::triangulate;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

double area(const std::vector<Vector3d>& p, const std::array<int, 3>& t) {
  return 0.5 * (p[static_cast<std::size_t>(t[1])] - p[static_cast<std::size_t>(t[0])])
                   .cross(p[static_cast<std::size_t>(t[2])] - p[static_cast<std::size_t>(t[0])])
                   .norm();
}

}  // namespace

TEST_CASE("triangulate: a planar polygon gets its Delaunay triangulation, in any orientation", "[mesh][triangulate]") {
  // An elongated convex hexagon: clipping the first ear each time makes a fan from one end,
  // whose long thin triangles fail the empty-circle test.
  std::vector<Vector2d> flat;
  for (int k = 0; k < 6; ++k) {
    const double a = grft::deg2rad(60.0 * k + 10.0);
    flat.emplace_back(std::cos(a), 0.2 * std::sin(a));
  }
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d R = grft::test::random_rotation(rng);
    std::vector<Vector3d> pts;
    for (const auto& q : flat) pts.push_back(R * Vector3d(q.x(), q.y(), 0.0) + Vector3d(3.0, -2.0, 1.0));
    std::vector<std::array<int, 3>> tris;
    triangulate(pts, {0, 1, 2, 3, 4, 5}, tris);
    REQUIRE(tris.size() == 4);
    double total = 0;
    for (const auto& t : tris) total += area(pts, t);
    // (the polygon's own area, to rounding: the triangles cover it once)
    double polygon = 0;
    for (std::size_t i = 0; i < 6; ++i)
      polygon += 0.5 * (flat[i].x() * flat[(i + 1) % 6].y() - flat[(i + 1) % 6].x() * flat[i].y());
    CHECK(total == Approx(polygon).epsilon(1e-12));
    // Empty circles: no corner of the polygon lies inside any triangle's circumcircle
    // (margin 1e-9 of the squared radius: a cocircular corner is on the circle, not inside).
    for (const auto& t : tris) {
      const Vector2d &a = flat[static_cast<std::size_t>(t[0])], &b = flat[static_cast<std::size_t>(t[1])],
                     &c = flat[static_cast<std::size_t>(t[2])];
      const double d = 2 * (a.x() * (b.y() - c.y()) + b.x() * (c.y() - a.y()) + c.x() * (a.y() - b.y()));
      const Vector2d centre(
          (a.squaredNorm() * (b.y() - c.y()) + b.squaredNorm() * (c.y() - a.y()) + c.squaredNorm() * (a.y() - b.y())) /
              d,
          (a.squaredNorm() * (c.x() - b.x()) + b.squaredNorm() * (a.x() - c.x()) + c.squaredNorm() * (b.x() - a.x())) /
              d);
      const double r2 = (a - centre).squaredNorm();
      for (std::size_t k = 0; k < 6; ++k) {
        if (static_cast<int>(k) == t[0] || static_cast<int>(k) == t[1] || static_cast<int>(k) == t[2]) continue;
        CHECK((flat[k] - centre).squaredNorm() >= r2 * (1 - 1e-9));
      }
    }
  }
}

TEST_CASE("triangulate: a corner lying in an edge never makes a triangle of no area", "[mesh][triangulate]") {
  // A pentagon whose corner M is the midpoint of the edge B-C, written with few decimals as
  // CAD files are: M is on the line to rounding, and the sign of its computed turn depends on
  // the orientation. M comes first in the polygon (ear clipping tries it first). 500 random
  // orientations.
  const std::vector<Vector3d> base = {
      {0.0, 0.0, 0.0}, {0.012, 0.0, 0.0}, {0.012, 0.005106, 0.0}, {0.012, 0.010212, 0.0}, {0.0, 0.01, 0.0}};
  std::mt19937 rng(6);
  int degenerate = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const Eigen::Matrix3d R = grft::test::random_rotation(rng);
    std::vector<Vector3d> pts;
    for (const auto& p : base) pts.push_back(R * p + Vector3d(0.0238, -0.0114, -0.3682));
    std::vector<std::array<int, 3>> tris;
    triangulate(pts, {2, 3, 4, 0, 1}, tris);
    REQUIRE(tris.size() == 3);
    for (const auto& t : tris) degenerate += area(pts, t) < 1e-9 * 1.2e-4;
  }
  CHECK(degenerate == 0);
}
