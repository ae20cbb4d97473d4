// The self-intersection test's broad phase (src/mesh/face_pairs.cpp): the pairs it finds are
// exactly those of testing every pair of faces with the same exact predicates
// (intersecting_faces_by_all_pairs, the independent reference), on meshes made to intersect in
// every way the broad phase treats apart; and the fan certificate passes the vertices of clean
// surfaces and refuses the fans it must not vouch for.
#include <catch2/catch.hpp>

#include <cmath>
#include <numeric>
#include <random>

#include "grft/angles.hpp"
#include "grft/body/trimesh.hpp"
#include "grft/plane/section.hpp"
#include "mesh/mesh_internal.hpp"
#include "../mesh_helpers.hpp"

using namespace grft;
using grft::mesh::detail::fan_vertices;
using grft::mesh::detail::intersecting_faces;
using grft::mesh::detail::intersecting_faces_by_all_pairs;
using Eigen::Vector3d;

namespace {

std::vector<int> all_faces(const TriMesh& m) {
  std::vector<int> f(m.faces.size());
  std::iota(f.begin(), f.end(), 0);
  return f;
}

std::size_t passed(const std::vector<char>& ok) {
  return static_cast<std::size_t>(std::count(ok.begin(), ok.end(), 1));
}

// A flat n x n grid of unit squares, two triangles each, in the plane z = 0, wound upward.
TriMesh grid(int n) {
  TriMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.vertices.emplace_back(i, j, 0.0);
  const auto at = [n](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.faces.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return m;
}

// Random triangles of side up to `size` in the unit cube (each with its own corners), moved
// by `offset`.
TriMesh soup(int n, double size, const Vector3d& offset, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0), s(-size, size);
  TriMesh m;
  for (int k = 0; k < n; ++k) {
    const Vector3d c(u(rng), u(rng), u(rng));
    for (int i = 0; i < 3; ++i) m.vertices.push_back(offset + c + Vector3d(s(rng), s(rng), s(rng)));
    m.faces.push_back({3 * k, 3 * k + 1, 3 * k + 2});
  }
  return m;
}

// The broad phase against every pair, with all faces and with a subset; returns the count.
std::size_t check_against_all_pairs(const TriMesh& m) {
  std::size_t count = 0;
  const auto pairs = intersecting_faces(m, {}, 1u << 30, count);
  const auto reference = intersecting_faces_by_all_pairs(m, all_faces(m));
  CHECK(pairs == reference);
  CHECK(count == reference.size());
  std::vector<int> some;
  for (int f = 0; f < static_cast<int>(m.faces.size()); f += 2) some.push_back(f);
  std::size_t some_count = 0;
  CHECK(intersecting_faces(m, some, 1u << 30, some_count) == intersecting_faces_by_all_pairs(m, some));
  return reference.size();
}

}  // namespace

TEST_CASE("fan certificate: every vertex of clean closed and open surfaces passes", "[mesh][intersections]") {
  // The certificate is what keeps the broad phase fast: on these surfaces it must vouch for
  // every vertex, poles, box corners and the border of an open grid included.
  const TriMesh sphere = primitives::sphere(0.02, 48, 25);
  CHECK(passed(fan_vertices(sphere, all_faces(sphere))) == sphere.vertices.size());
  const TriMesh box = primitives::box(0.02, 0.03, 0.01, 0.004);
  CHECK(passed(fan_vertices(box, all_faces(box))) == box.vertices.size());
  const TriMesh rod = primitives::extrude(CrossSection::half_cylinder(0.0254), 0.05, 64, 3);
  CHECK(passed(fan_vertices(rod, all_faces(rod))) == rod.vertices.size());
  const TriMesh flat = grid(6);
  CHECK(passed(fan_vertices(flat, all_faces(flat))) == flat.vertices.size());
  // A surface wound inconsistently still passes: the fan's order comes from its rim, not
  // from the windings.
  TriMesh mixed = sphere;
  for (std::size_t f = 0; f < mixed.faces.size(); f += 3) std::swap(mixed.faces[f][1], mixed.faces[f][2]);
  CHECK(passed(fan_vertices(mixed, all_faces(mixed))) == mixed.vertices.size());
  CHECK(check_against_all_pairs(sphere) == 0);
  CHECK(check_against_all_pairs(mixed) == 0);
}

TEST_CASE("fan certificate refuses fans that overlap themselves, and the exact test finds them",
          "[mesh][intersections]") {
  SECTION("a fan winding twice around its vertex (six sectors of 120 degrees)") {
    TriMesh m;
    m.vertices.emplace_back(0, 0, 0);
    for (int k = 0; k < 6; ++k) {
      const double a = deg2rad(120.0 * k + (k >= 3 ? 60.0 : 0.0));
      m.vertices.emplace_back(std::cos(a), std::sin(a), 0.01 * k);
    }
    for (int k = 0; k < 6; ++k) m.faces.push_back({0, 1 + k, 1 + (k + 1) % 6});
    CHECK_FALSE(fan_vertices(m, all_faces(m))[0]);
    CHECK(check_against_all_pairs(m) > 0);
  }
  SECTION("a triangle flipped over its neighbours in a flat grid (an interior vertex dragged out)") {
    TriMesh m = grid(4);
    m.vertices[static_cast<std::size_t>(2 * 5 + 2)] = Vector3d(3.6, 2.3, 0.0);  // vertex (2, 2) past (3, 2)
    CHECK_FALSE(fan_vertices(m, all_faces(m))[2 * 5 + 2]);
    CHECK(check_against_all_pairs(m) > 0);
  }
  SECTION("two cones tip to tip: one vertex, two fans, no intersection") {
    TriMesh m;
    m.vertices.emplace_back(0, 0, 0);
    for (int side : {1, -1})
      for (int k = 0; k < 8; ++k) {
        const double a = deg2rad(45.0 * k);
        m.vertices.emplace_back(std::cos(a), std::sin(a), side * 1.0);
      }
    for (int c = 0; c < 2; ++c)
      for (int k = 0; k < 8; ++k) m.faces.push_back({0, 1 + 8 * c + k, 1 + 8 * c + (k + 1) % 8});
    CHECK_FALSE(fan_vertices(m, all_faces(m))[0]);
    CHECK(check_against_all_pairs(m) == 0);
  }
  SECTION("a face given twice") {
    TriMesh m = grid(3);
    m.faces.push_back(m.faces[7]);
    CHECK(check_against_all_pairs(m) == 1);
  }
}

TEST_CASE("intersecting faces: the broad phase finds what testing every pair finds", "[mesh][intersections]") {
  SECTION("random triangles in a cube (pairs with no corner in common)") {
    CHECK(check_against_all_pairs(soup(400, 0.15, Vector3d::Zero(), 1)) > 50);
  }
  SECTION("the same far from the origin, where float boxes are coarse") {
    // At 1e6 m a float's spacing is 0.06 m, far above these 1e-3 m triangles: the boxes must
    // still enclose them (rounded outward).
    TriMesh m = soup(300, 0.15, Vector3d::Zero(), 2);
    for (auto& v : m.vertices) v = Vector3d(1e6, -1e6, 3e5) + 1e-2 * v;
    CHECK(check_against_all_pairs(m) > 30);
  }
  SECTION("a sphere with its vertices shaken (folds between neighbours and across)") {
    TriMesh m = primitives::sphere(1.0, 32, 17);
    std::mt19937 rng(3);
    std::normal_distribution<double> g(0.0, 0.06);  // the edge is about 0.2
    for (auto& v : m.vertices) v += Vector3d(g(rng), g(rng), g(rng));
    CHECK(check_against_all_pairs(m) > 0);
  }
  SECTION("two overlapping spheres and one large triangle through both (mixed sizes)") {
    TriMesh m = test::joined(primitives::sphere(1.0, 40, 21),
                             test::moved(primitives::sphere(1.0, 24, 13), Vector3d(1.2, 0.3, 0.1)));
    const int n = static_cast<int>(m.vertices.size());
    m.vertices.insert(m.vertices.end(), {Vector3d(-3, -3, 0.05), Vector3d(5, -3, 0.05), Vector3d(0.5, 5, 0.05)});
    m.faces.push_back({n, n + 1, n + 2});
    CHECK(check_against_all_pairs(m) > 100);
  }
  SECTION("the limit keeps the first pairs and counts them all") {
    const TriMesh m = soup(200, 0.2, Vector3d::Zero(), 4);
    std::size_t all = 0, few = 0;
    const auto every = intersecting_faces(m, {}, 1u << 30, all);
    const auto first = intersecting_faces(m, {}, 5, few);
    REQUIRE(every.size() > 5);
    CHECK(few == all);
    CHECK(first == std::vector<std::pair<int, int>>(every.begin(), every.begin() + 5));
  }
}
