// Body checks without CGAL (mesh_topology.hpp) and what Surface does with them: issue 16's
// defects 1 (inner shells and cavities), 3 (non-manifold edges called open), 9 (points at the
// same place) and 11 (arrays not checked), each on a small synthetic mesh.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>

#include "grft/angles.hpp"
#include "grft/error.hpp"
#include "grft/body/evaluator.hpp"
#include "grft/media/medium3d.hpp"
#include "grft/body/mesh_topology.hpp"
#include "grft/body/surface.hpp"
#include "grft/body/trimesh.hpp"
#include "mesh_helpers.hpp"

using namespace grft;
using grft::test::joined;
using grft::test::moved;
using grft::test::reversed;
using Catch::Contains;
using Eigen::Vector3d;

namespace {

// Every face with its own three vertices, as an STL file or an unindexed array holds them.
TriMesh unindexed(const TriMesh& m) {
  TriMesh s;
  for (const auto& f : m.faces) {
    const int b = static_cast<int>(s.vertices.size());
    for (int k = 0; k < 3; ++k) s.vertices.push_back(m.vertices[f[k]]);
    s.faces.push_back({b, b + 1, b + 2});
  }
  return s;
}

Wrench3D drag(const TriMesh& m, SurfaceOptions so = {}) {
  const Evaluator ev(std::make_shared<const Surface>(m, so), Rft3D());
  auto ws = ev.make_workspace();
  Pose X;
  X.p_WB = Vector3d(0, 0, -0.03);
  Twist V;
  V.v_WB = Vector3d(0.1, 0.02, -0.03);
  return ev.evaluate(X, V, {}, ws);
}

// Tolerance for the winding number of a closed faceted sphere at points well away from its
// faces: the formula is exact for the polyhedron (an integer), so only rounding remains.
constexpr double kWindingRounding = 1e-9;

}  // namespace

TEST_CASE("topology: a closed sphere is one closed outward piece", "[topology]") {
  const TriMesh s = primitives::sphere(0.02, 24, 13);
  const MeshTopology t = analyse_topology(s);
  REQUIRE(t.pieces.size() == 1);
  const MeshPiece& p = t.pieces[0];
  CHECK(p.closed());
  CHECK(p.faces == s.faces.size());
  CHECK(p.holes.empty());
  CHECK(p.faces_flipped == 0);
  CHECK(p.volume == Approx(s.volume()).epsilon(1e-12));
  CHECK(p.area == Approx(s.area()).epsilon(1e-12));
  CHECK(p.depth == 0);
  CHECK(body_problems(s, t, false).empty());
  // The same faces reversed: one piece, wound inward; outer_body turns it outward.
  const TriMesh in = reversed(s);
  const MeshTopology ti = analyse_topology(in);
  CHECK(ti.pieces[0].volume == Approx(-s.volume()).epsilon(1e-12));
  CHECK(outer_body(in, ti).volume() == Approx(s.volume()).epsilon(1e-12));
}

TEST_CASE("topology: the winding number of a closed polyhedron is 1 inside, 0 outside", "[topology]") {
  const TriMesh s = primitives::sphere(0.02, 16, 9);
  std::vector<int> all(s.faces.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  CHECK(winding_number(s, all, Vector3d(0.003, -0.004, 0.002)) == Approx(1.0).margin(kWindingRounding));
  CHECK(winding_number(s, all, Vector3d(0.05, 0.01, 0.0)) == Approx(0.0).margin(kWindingRounding));
  CHECK(winding_number(reversed(s), all, Vector3d(0, 0, 0.001)) == Approx(-1.0).margin(kWindingRounding));
}

TEST_CASE("topology: points at the same place are one vertex (an unindexed soup is closed)", "[topology]") {
  // Defect 9's exact case: an STL-like array repeats each point per face.
  const TriMesh s = unindexed(primitives::sphere(0.02, 12, 7));
  const MeshTopology t = analyse_topology(s);
  REQUIRE(t.pieces.size() == 1);
  CHECK(t.pieces[0].closed());
  CHECK(t.unused_vertices == 0);
  CHECK_NOTHROW(Surface(s));
}

TEST_CASE("topology: a cavity and a nested solid never touch the medium (issue 16, defect 1)", "[topology]") {
  const TriMesh outer = primitives::sphere(0.02, 32, 17);
  // A cavity: a smaller sphere wound inward (its faces point into the void).
  const TriMesh cavity = joined(outer, reversed(moved(primitives::sphere(0.01, 16, 9), {0.002, 0, 0})));
  // A solid nested inside: wound outward.
  const TriMesh nested = joined(outer, moved(primitives::box(0.01, 0.01, 0.01, 0.003), {0, 0.003, 0}));
  const Wrench3D plain = drag(outer);
  REQUIRE(plain.F.norm() > 0.0);
  for (const TriMesh* m : {&cavity, &nested}) {
    const MeshTopology t = analyse_topology(*m);
    REQUIRE(t.pieces.size() == 2);
    CHECK(t.pieces[0].depth == 0);
    CHECK(t.pieces[1].depth == 1);
    CHECK(t.pieces[1].enclosed_by == 0);
    CHECK(t.pieces[1].cavity() == (m == &cavity));
    CHECK(t.outer_pieces() == 1);
    CHECK(outer_body(*m, t).faces.size() == outer.faces.size());
    // Only the outer surface feels the medium: the same wrench as the plain sphere's, exactly
    // (the same elements; the inner ones are left out).
    const Surface surf(*m);
    CHECK(surf.excluded_faces() == m->faces.size() - outer.faces.size());
    CHECK(surf.size() == outer.faces.size());
    const Wrench3D w = drag(*m);
    CHECK((w.F - plain.F).norm() <= 1e-12 * plain.F.norm());
    CHECK((w.M - plain.M).norm() <= 1e-12 * plain.M.norm());
  }
  // Two bodies side by side are both outer pieces: each gets force.
  const TriMesh pair = joined(outer, moved(outer, {0.06, 0, 0}));
  CHECK(analyse_topology(pair).outer_pieces() == 2);
  CHECK(Surface(pair).size() == pair.faces.size());
}

TEST_CASE("topology: an edge with four faces is non-manifold, not open (issue 16, defect 3)", "[topology]") {
  // Two cubes sharing one edge (the line x = 0, z = 0 along y): no hole anywhere.
  const TriMesh a = moved(primitives::box(0.01, 0.01, 0.01, 1.0), {-0.005, 0, -0.005});
  const TriMesh b = moved(primitives::box(0.01, 0.01, 0.01, 1.0), {0.005, 0, 0.005});
  TriMesh two = joined(a, b);
  const MeshTopology t = analyse_topology(two);
  REQUIRE(t.pieces.size() == 1);
  CHECK(t.non_manifold_edges.size() == 1);
  CHECK(t.non_manifold_edges[0].faces == 4);
  CHECK(t.pieces[0].border_edges == 0);
  CHECK(t.pieces[0].holes.empty());
  // Paired by angle, each cube is closed on its own: Surface pairs, and the force is the two
  // cubes' own.
  TopologyOptions pair;
  pair.pair_non_manifold = true;
  const MeshTopology tp = analyse_topology(two, pair);
  CHECK(tp.paired_non_manifold_edges == 1);
  REQUIRE(tp.pieces.size() == 2);
  for (const auto& p : tp.pieces) {
    CHECK(p.closed());
    CHECK(p.volume == Approx(1e-6).epsilon(1e-9));
  }
  CHECK((drag(two).F - drag(a).F - drag(b).F).norm() <= 1e-12 * drag(two).F.norm());
  // A fin (a third face on an edge of a cube) cannot be paired away: named, and refused.
  TriMesh fin = a;
  fin.vertices.emplace_back(0.005, 0.0, 0.0);  // beyond the edge x = 0, z = 0 of cube a
  int e0 = -1, e1 = -1;
  for (int v = 0; v < static_cast<int>(a.vertices.size()); ++v)
    if (a.vertices[v].x() == 0.0 && a.vertices[v].z() == 0.0) (e0 < 0 ? e0 : e1) = v;
  REQUIRE(e1 >= 0);
  fin.faces.push_back({e0, e1, static_cast<int>(fin.vertices.size()) - 1});
  const MeshTopology tf = analyse_topology(fin, pair);
  CHECK(tf.non_manifold_edges.size() == 1);
  // (its own two other edges are open as well: a fin is a loose face)
  CHECK_THROWS_WITH(Surface(fin), Contains("1 edges shared by more than two faces"));
}

TEST_CASE("topology: holes are found with their size and place", "[topology]") {
  // A box without its +z side: one hole of 4 edges, 1 cm by 1 cm.
  TriMesh box = primitives::box(0.01, 0.01, 0.01, 1.0);
  TriMesh open = box;
  open.faces.clear();
  for (const auto& f : box.faces) {
    bool top = true;
    for (int k = 0; k < 3; ++k) top = top && box.vertices[f[k]].z() > 0.004;
    if (!top) open.faces.push_back(f);
  }
  REQUIRE(open.faces.size() == 10);
  const MeshTopology t = analyse_topology(open);
  REQUIRE(t.pieces.size() == 1);
  const MeshPiece& p = t.pieces[0];
  CHECK_FALSE(p.closed());
  CHECK(p.border_edges == 4);
  REQUIRE(p.holes.size() == 1);
  CHECK(p.holes[0].edges == 4);
  CHECK(p.holes[0].length == Approx(0.04).epsilon(1e-12));
  CHECK(p.holes[0].size() == Approx(0.01 * std::sqrt(2.0)).epsilon(1e-12));
  CHECK(p.holes[0].lo.z() == Approx(0.005));
  CHECK_THROWS_WITH(Surface(open), Contains("open: 1 hole, 4 border edges") && Contains("0.0141421 m across"));
  // Accepted on request, and every wrench says so.
  SurfaceOptions so;
  so.allow_open = true;
  const Surface s(open, so);
  CHECK(s.open());
  CHECK((drag(open, so).flags & kOpenSurface) != 0);
  CHECK((drag(box).flags & kOpenSurface) == 0);
}

TEST_CASE("topology: arrays wound inward or inconsistently are refused (issue 16, defect 11)", "[topology]") {
  // A flat foot pressed down: wound inward its sole faces up, leads nothing, and got a third of
  // the force. Refused now, with what is wrong.
  const TriMesh foot = primitives::box(0.04, 0.06, 0.01, 0.01);
  CHECK_THROWS_WITH(Surface(reversed(foot)), Contains("wound inward") && Contains("piece 0"));
  TriMesh one = foot;
  std::swap(one.faces[5][1], one.faces[5][2]);
  CHECK_THROWS_WITH(Surface(one), Contains("1 faces wound against their neighbours") && Contains("face 5 at"));
  // A Moebius strip cannot be wound at all.
  TriMesh strip;
  const int n = 24;
  for (int i = 0; i < n; ++i) {
    const double u = 2 * kPi * i / n;
    for (double s : {-0.005, 0.005})
      strip.vertices.emplace_back((0.02 + s * std::cos(u / 2)) * std::cos(u),
                                  (0.02 + s * std::cos(u / 2)) * std::sin(u), s * std::sin(u / 2));
  }
  for (int i = 0; i < n; ++i) {
    const int a = 2 * i, b = 2 * i + 1;
    const bool last = i == n - 1;
    const int c = last ? 1 : 2 * i + 2, d = last ? 0 : 2 * i + 3;  // the half twist joins the ends crossed
    strip.faces.push_back({a, c, b});
    strip.faces.push_back({b, c, d});
  }
  const MeshTopology ts = analyse_topology(strip);
  REQUIRE(ts.pieces.size() == 1);
  CHECK(ts.pieces[0].inconsistent_edges == 1);
  CHECK_THROWS_WITH(Surface(strip), Contains("cannot be wound consistently"));
}

TEST_CASE("topology: an open piece's winding is judged by the winding number (open-surface mode)", "[topology]") {
  // A tube without its caps (a wheel rim exported without hub and sides), wound inward: the
  // winding number is about 0 outside and negative inside it, so the piece is reversed; wound
  // outward it is kept.
  TriMesh tube = primitives::cylinder(0.05, 0.02, 48, 2);
  TriMesh rim;
  rim.vertices = tube.vertices;
  for (const auto& f : tube.faces) {
    bool cap = true;
    for (int k = 0; k < 3; ++k) cap = cap && std::abs(std::abs(tube.vertices[f[k]].y()) - 0.01) < 1e-12;
    if (!cap) rim.faces.push_back(f);
  }
  REQUIRE(rim.faces.size() == 48 * 2 * 2);
  MeshTopology out = analyse_topology(rim);
  CHECK(orient_open_pieces(rim, out).empty());
  const TriMesh inward = reversed(rim);
  MeshTopology in = analyse_topology(inward);
  CHECK(orient_open_pieces(inward, in) == std::vector<int>{0});
  const TriMesh fixed = outer_body(inward, in);
  for (std::size_t f = 0; f < rim.faces.size(); ++f) CHECK(fixed.faces[f] == rim.faces[f]);
}
