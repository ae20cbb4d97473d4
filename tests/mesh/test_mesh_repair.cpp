// Issue 16's defects, each on a small synthetic mesh that reproduces it: the diagnosis names
// it and where it is, a named repair makes the mesh usable (forces equal to the clean
// equivalent's within the repair's stated change of area), or it is refused with the option
// that would help.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <memory>

#include "grft/angles.hpp"
#include "grft/error.hpp"
#include "grft/body/evaluator.hpp"
#include "grft/media/medium3d.hpp"
#include "grft/mesh/mesh_io.hpp"
#include "grft/plane/section.hpp"
#include "grft/body/surface.hpp"
#include "grft/body/trimesh.hpp"
#include "../mesh_helpers.hpp"

using namespace grft;
using grft::test::joined;
using grft::test::moved;
using grft::test::reversed;
using Catch::Contains;
using Eigen::Vector3d;

namespace {

const std::string kDir = GRFT_TEST_TMP;

const mesh::MeshRepair* repaired(const mesh::MeshReport& rep, const std::string& name) {
  for (const auto& r : rep.repairs)
    if (r.name == name) return &r;
  return nullptr;
}
const mesh::MeshDefect* found(const mesh::MeshReport& rep, const std::string& kind) {
  for (const auto& d : rep.defects)
    if (d.kind == kind) return &d;
  return nullptr;
}
// The report of a refused mesh.
mesh::MeshReport refusal(const TriMesh& m, const mesh::MeshLoadOptions& o = {}) {
  try {
    mesh::check_mesh(m, "test", o);
  } catch (const mesh::MeshError& e) {
    return e.report();
  }
  FAIL("the mesh was accepted");
  return {};
}
Wrench3D drag(const TriMesh& m, const Vector3d& p = {0, 0, -0.03}, const Vector3d& v = {0.1, 0.02, -0.03}) {
  const Evaluator ev(std::make_shared<const Surface>(m), Rft3D());
  auto ws = ev.make_workspace();
  Pose X;
  X.p_WB = p;
  Twist V;
  V.v_WB = v;
  return ev.evaluate(X, V, {}, ws);
}
mesh::MeshLoadOptions with(void (*set)(mesh::MeshLoadOptions&)) {
  mesh::MeshLoadOptions o;
  set(o);
  return o;
}

}  // namespace

TEST_CASE("repair: a cavity and a nested solid are found and never feel the medium (defect 1)", "[mesh][repair]") {
  const TriMesh outer = primitives::sphere(0.02, 32, 17);
  const TriMesh cavity = joined(outer, reversed(moved(primitives::sphere(0.01, 16, 9), {0.002, 0, 0})));
  const TriMesh nested = joined(outer, moved(primitives::box(0.01, 0.01, 0.01, 0.003), {0, 0.003, 0}));
  const Wrench3D plain = drag(outer);
  for (const TriMesh* m : {&cavity, &nested}) {
    mesh::MeshReport rep;
    const TriMesh body = mesh::check_mesh(*m, "shelled", {}, &rep);
    REQUIRE(rep.pieces.size() == 2);
    CHECK(rep.pieces[1].role == (m == &cavity ? "cavity" : "inner_shell"));
    const mesh::MeshDefect* d = found(rep, m == &cavity ? "cavity" : "inner_shell");
    REQUIRE(d);
    CHECK(d->piece == 1);
    CHECK(d->other == 0);
    CHECK_FALSE(d->blocking);
    CHECK(repaired(rep, "drop_inner"));
    CHECK(body.faces.size() == outer.faces.size());
    const Wrench3D w = drag(body);
    CHECK((w.F - plain.F).norm() <= 1e-12 * plain.F.norm());
  }
}

TEST_CASE("repair: edges with four faces are named, and split into two closed solids (defect 3)", "[mesh][repair]") {
  const TriMesh a = moved(primitives::box(0.01, 0.01, 0.01, 1.0), {-0.005, 0, -0.005});
  const TriMesh b = moved(primitives::box(0.01, 0.01, 0.01, 1.0), {0.005, 0, 0.005});
  const TriMesh two = joined(a, b);
  const mesh::MeshReport r = refusal(two);
  const mesh::MeshDefect* d = found(r, "non_manifold_edge");
  REQUIRE(d);
  CHECK(d->blocking);
  CHECK(d->count == 1);
  CHECK_THAT(d->fix, Contains("--split-non-manifold"));
  CHECK_FALSE(found(r, "open"));  // it was called open with 48 border edges
  CHECK(r.pieces.at(0).holes == 0);
  mesh::MeshReport rep;
  const TriMesh body =
      mesh::check_mesh(two, "two", with([](mesh::MeshLoadOptions& o) { o.split_non_manifold = true; }), &rep);
  CHECK(repaired(rep, "split_non_manifold"));
  CHECK(body.volume() == Approx(2e-6).epsilon(1e-9));
  // The force is the two cubes' own, summed.
  const Wrench3D w = drag(body), wa = drag(a), wb = drag(b);
  CHECK((w.F - wa.F - wb.F).norm() <= 1e-12 * w.F.norm());
}

TEST_CASE("repair: overlapping clean pieces are an overlap, and --union unites them (defect 5)", "[mesh][repair]") {
  const TriMesh a = primitives::box(0.01, 0.01, 0.01, 1.0);
  const TriMesh two = joined(a, moved(a, {0.004, 0.003, 0.002}));
  const mesh::MeshReport r = refusal(two);
  const mesh::MeshDefect* d = found(r, "overlap");
  REQUIRE(d);
  CHECK(d->piece == 0);
  CHECK(d->other == 1);
  CHECK_FALSE(found(r, "self_intersection"));
  CHECK_THAT(d->fix, Contains("--union"));
  CHECK(d->faces.size() >= 2);
  mesh::MeshReport rep;
  const TriMesh body =
      mesh::check_mesh(two, "two", with([](mesh::MeshLoadOptions& o) { o.union_overlaps = true; }), &rep);
  CHECK(repaired(rep, "union"));
  // Two 1 cm cubes overlapping in a 6 x 7 x 8 mm box: the union's volume in closed form.
  CHECK(body.volume() == Approx(2e-6 - 0.006 * 0.007 * 0.008).epsilon(1e-9));
  CHECK(body.area() == Approx(2 * 6e-4 - 2 * (0.006 * 0.007 + 0.007 * 0.008 + 0.008 * 0.006)).epsilon(1e-9));
  // A piece that crosses itself is a self-intersection of that piece.
  TriMesh folded = primitives::box(0.01, 0.01, 0.01, 1.0);
  for (auto& v : folded.vertices)
    if (v.x() > 0 && v.z() > 0) v.x() = -0.015;  // two top corners pulled through the body
  CHECK(found(refusal(folded), "self_intersection"));
}

TEST_CASE("repair: points a rounding apart are welded, near duplicates found and merged (defect 9)", "[mesh][repair]") {
  // A UV sphere whose north pole is written once per face, 1e-18 m apart: welded at once.
  TriMesh pole = primitives::sphere(0.02, 16, 9);
  const int north = static_cast<int>(pole.vertices.size()) - 1;
  for (auto& f : pole.faces)
    for (int& v : f)
      if (v == north) {
        pole.vertices.push_back(pole.vertices[north] +
                                Vector3d(1e-18 * static_cast<double>(pole.vertices.size() % 3), 0, 0));
        v = static_cast<int>(pole.vertices.size()) - 1;
      }
  mesh::MeshReport rep;
  CHECK(mesh::check_mesh(pole, "pole", {}, &rep).volume() ==
        Approx(primitives::sphere(0.02, 16, 9).volume()).epsilon(1e-12));
  CHECK(repaired(rep, "weld"));
  // A seam whose two sides are 1e-8 m apart (5e-7 of the box): not the same point, so the
  // sphere is open; the report names the near duplicates and the option.
  TriMesh seam = primitives::sphere(0.02, 16, 9);
  const std::size_t nv = seam.vertices.size();
  std::vector<int> copy(nv, -1);
  for (auto& f : seam.faces) {
    bool east = true;  // faces on the side x > 0 of the seam plane y = 0 get their own copies
    for (int v : f) east = east && seam.vertices[v].y() >= -1e-12;
    if (!east) continue;
    for (int& v : f)
      if (std::abs(seam.vertices[v].y()) < 1e-12 && seam.vertices[v].x() > 1e-9) {
        if (copy[v] < 0) {
          copy[v] = static_cast<int>(seam.vertices.size());
          seam.vertices.push_back(seam.vertices[v] + Vector3d(0, 1e-8, 0));
        }
        v = copy[v];
      }
  }
  const mesh::MeshReport r = refusal(seam);
  REQUIRE(found(r, "near_duplicates"));
  REQUIRE(found(r, "open"));
  CHECK_THAT(found(r, "open")->fix, Contains("--merge-vertices"));
  mesh::MeshReport fixed;
  const TriMesh body = mesh::check_mesh(seam, "seam", with([](mesh::MeshLoadOptions& o) { o.repair = true; }), &fixed);
  CHECK(repaired(fixed, "merge_vertices"));
  CHECK(body.volume() == Approx(primitives::sphere(0.02, 16, 9).volume()).epsilon(1e-6));
}

TEST_CASE("repair: a small loose piece blocks nothing once dropped (defect 10)", "[mesh][repair]") {
  const TriMesh part = primitives::sphere(0.02, 40, 21);
  TriMesh sliver;  // two triangles, 0.7 mm, off the part
  sliver.vertices = {{0.03, 0, 0}, {0.0307, 0, 0}, {0.0307, 0.0001, 0}, {0.03, 0.0001, 0}};
  sliver.faces = {{0, 1, 2}, {0, 2, 3}};
  const TriMesh both = joined(part, sliver);
  const mesh::MeshReport r = refusal(both);
  const mesh::MeshDefect* d = found(r, "open");
  REQUIRE(d);
  CHECK(d->piece == 1);
  CHECK_THAT(d->fix, Contains("--drop-small"));
  mesh::MeshReport rep;
  const TriMesh body = mesh::check_mesh(both, "both", with([](mesh::MeshLoadOptions& o) { o.repair = true; }), &rep);
  REQUIRE(repaired(rep, "drop_small"));
  CHECK(rep.pieces[1].role == "dropped");
  CHECK(repaired(rep, "drop_small")->area_before - repaired(rep, "drop_small")->area_after ==
        Approx(0.0007 * 0.0001).epsilon(1e-9));
  CHECK(body.faces.size() == part.faces.size());
}

TEST_CASE("repair: holes are filled on request, and open surfaces used only in open-surface mode", "[mesh][repair]") {
  // A sphere missing its north cap (the fan of faces around the pole): one hole.
  const TriMesh sphere = primitives::sphere(0.02, 24, 13);
  TriMesh holed = sphere;
  const int north = static_cast<int>(sphere.vertices.size()) - 1;
  holed.faces.clear();
  for (const auto& f : sphere.faces)
    if (f[0] != north && f[1] != north && f[2] != north) holed.faces.push_back(f);
  const mesh::MeshReport r = refusal(holed);
  REQUIRE(found(r, "open"));
  CHECK(found(r, "open")->count == 1);
  CHECK_THAT(found(r, "open")->fix, Contains("--fill-holes") && Contains("--open-surface"));
  mesh::MeshReport rep;
  const TriMesh filled =
      mesh::check_mesh(holed, "holed", with([](mesh::MeshLoadOptions& o) { o.fill_holes = 0.5; }), &rep);
  REQUIRE(repaired(rep, "fill_holes"));
  // The faired fill restores the missing cap (24 of 288 faces, 1.7% of the area) to within 1%
  // of the sphere's volume and area.
  CHECK(filled.volume() == Approx(sphere.volume()).epsilon(0.01));
  CHECK(filled.area() == Approx(sphere.area()).epsilon(0.01));
  CHECK(rep.warnings.empty());  // the cap's patch bulges as the sphere does: no warning
  // A holed surface used as it is: flagged, oriented by the winding number even when given
  // inward.
  mesh::MeshReport open;
  const TriMesh used =
      mesh::check_mesh(reversed(holed), "holed", with([](mesh::MeshLoadOptions& o) { o.open_surface = true; }), &open);
  CHECK(open.open_surface);
  CHECK(repaired(open, "orient_open"));
  CHECK_FALSE(open.warnings.empty());
  CHECK(used.volume() == Approx(holed.volume()).epsilon(1e-12));  // the outward winding, > 0
  CHECK(holed.volume() > 0);
}

TEST_CASE("repair: remeshing keeps sharp features (defect 8)", "[mesh][repair][remesh]") {
  // A wheel section with 12 grousers (5 mm by 6 mm on a 50 mm radius), 30 mm wide. Remeshed
  // to 5 mm edges, it lost 9% of its area and 14% of its lift when its sharp edges could move.
  std::vector<Eigen::Vector2d> outline;
  const double R = 0.05, h = 0.005, w = 0.006;
  for (int k = 0; k < 12; ++k) {
    const double t0 = 2 * kPi * k / 12, tw = w / R, t1 = 2 * kPi * (k + 1) / 12;
    outline.emplace_back(R * std::cos(t0), R * std::sin(t0));
    outline.emplace_back((R + h) * std::cos(t0), (R + h) * std::sin(t0));
    outline.emplace_back((R + h) * std::cos(t0 + tw), (R + h) * std::sin(t0 + tw));
    outline.emplace_back(R * std::cos(t0 + tw), R * std::sin(t0 + tw));
    for (int j = 1; j < 6; ++j) {
      const double t = t0 + tw + (t1 - t0 - tw) * j / 6;
      outline.emplace_back(R * std::cos(t), R * std::sin(t));
    }
  }
  const TriMesh wheel = primitives::extrude(CrossSection::polygon(outline, "wheel"), 0.03, 64, 2);
  mesh::MeshLoadOptions o;
  o.remesh_size = 0.005;
  mesh::MeshReport rep;
  const TriMesh r = mesh::check_mesh(wheel, "wheel", o, &rep);
  REQUIRE(repaired(rep, "remesh"));
  CHECK_THAT(repaired(rep, "remesh")->detail, Contains("edges sharper than 30 deg kept"));
  const double area_change = std::abs(r.area() - wheel.area()) / wheel.area();
  CHECK(area_change < 0.005);
  CHECK(rep.warnings.empty());
  // The lift of the wheel dragged with its axle 20 mm deep: within 1% of the original mesh's.
  const Vector3d p(0, 0, -0.02), v(0.1, 0, 0);
  const double lift = drag(wheel, p, v).F.z(), lift_r = drag(r, p, v).F.z();
  CHECK(lift_r == Approx(lift).epsilon(0.01));
  // With (almost) no edge kept, the same remeshing rounds the grousers off: the report warns.
  o.feature_angle_deg = 179;
  mesh::MeshReport loose;
  const TriMesh e = mesh::check_mesh(wheel, "wheel", o, &loose);
  CHECK(std::abs(e.area() - wheel.area()) / wheel.area() > 2 * area_change);
}

TEST_CASE("repair: each repair option refuses a bad value", "[mesh][repair][errors]") {
  const TriMesh c = primitives::box(0.01, 0.01, 0.01, 1.0);
  for (auto set :
       {+[](mesh::MeshLoadOptions& o) { o.merge_vertices = -1; },
        +[](mesh::MeshLoadOptions& o) { o.merge_vertices = 1e-20; },  // below the weld: the grid would overflow
        +[](mesh::MeshLoadOptions& o) { o.drop_small = 1.5; },
        +[](mesh::MeshLoadOptions& o) { o.fill_holes = std::nan(""); },
        +[](mesh::MeshLoadOptions& o) { o.feature_angle_deg = 0; },
        +[](mesh::MeshLoadOptions& o) { o.remesh_size = -0.1; }}) {
    mesh::MeshLoadOptions o;
    set(o);
    CHECK_THROWS_AS(mesh::check_mesh(c, "c", o), InputError);
  }
}

TEST_CASE("repair: the report is JSON with every finding, and a written mesh reads back", "[mesh][repair][io]") {
  const TriMesh outer = primitives::sphere(0.02, 16, 9);
  const TriMesh cavity = joined(outer, reversed(moved(primitives::sphere(0.01, 8, 5), {0.001, 0, 0})));
  mesh::MeshReport rep;
  const TriMesh body = mesh::check_mesh(cavity, "cavity", {}, &rep);
  const std::string j = rep.json();
  CHECK_THAT(j, Contains("\"kind\": \"cavity\"") && Contains("\"accepted\": true") && Contains("\"role\": \"cavity\""));
  for (const char* ext : {".obj", ".off", ".stl"}) {
    const std::string path = kDir + "/written" + ext;
    mesh::write_mesh(body, path);
    const TriMesh back = mesh::load_mesh(path);
    CHECK(back.faces.size() == body.faces.size());
    CHECK(back.volume() == Approx(body.volume()).epsilon(std::string(ext) == ".stl" ? 1e-6 : 1e-12));
  }
  CHECK_THROWS_AS(mesh::write_mesh(body, kDir + "/written.xyz"), InputError);
}

TEST_CASE("repair: a refused millimetre mesh still gets the unit hint (defect 2)", "[mesh][repair][units]") {
  TriMesh open = primitives::box(40, 60, 10, 10);  // a foot in millimetres, its top side missing
  std::vector<std::array<int, 3>> kept;
  for (const auto& f : open.faces)
    if (!(open.vertices[f[0]].z() > 4 && open.vertices[f[1]].z() > 4 && open.vertices[f[2]].z() > 4)) kept.push_back(f);
  open.faces = kept;
  const mesh::MeshReport r = refusal(open);
  REQUIRE(r.warnings.size() == 1);
  CHECK_THAT(r.warnings[0], Contains("60 m across") && Contains("--unit mm"));
  CHECK_THAT(r.summary(), Contains("warning: the body is 60 m across"));
  mesh::MeshLoadOptions stated;
  stated.unit_stated = true;
  CHECK(refusal(open, stated).warnings.empty());
}

TEST_CASE("repair: an edge the pairing cannot resolve is named without advising the pairing again", "[mesh][repair]") {
  // Found on a legged robot's calf (unitree_ros as2 FL_calf.STL): with --repair given, the
  // refusal still advised --split-non-manifold. A fin (one triangle on a cube's edge) is such
  // an edge: three faces, no pairing closes it.
  TriMesh m = primitives::box(0.01, 0.01, 0.01, 1.0);
  int e0 = -1, e1 = -1;
  for (const auto& f : m.faces) {  // an edge of the first face
    e0 = f[0];
    e1 = f[1];
    break;
  }
  m.vertices.push_back(0.5 * (m.vertices[static_cast<std::size_t>(e0)] + m.vertices[static_cast<std::size_t>(e1)]) +
                       Vector3d(0.02, 0.02, 0.02));
  m.faces.push_back({e0, e1, static_cast<int>(m.vertices.size()) - 1});
  const mesh::MeshReport plain = refusal(m);
  const mesh::MeshDefect* d = found(plain, "non_manifold_edge");
  REQUIRE(d);
  CHECK_THAT(d->fix, Contains("--split-non-manifold"));
  try {
    (void)mesh::check_mesh(m, "fin", with([](mesh::MeshLoadOptions& o) { o.split_non_manifold = true; }));
    FAIL("a fin was accepted");
  } catch (const mesh::MeshError& e) {
    for (const auto& x : e.report().defects)
      if (x.kind == "non_manifold_edge") CHECK_THAT(x.fix, !Contains("--split-non-manifold"));
  }
}

TEST_CASE("repair: dropping repeated faces counts triangles before and after, not polygons", "[mesh][repair][io]") {
  // Found on a Blender OBJ of quads (unitree_ros b2 FR_thigh.obj): "faces 8640 -> 22045" for
  // a repair that drops faces (8640 polygons before, 22045 triangles after).
  const std::string path = kDir + "/quads_repeated.obj";
  {
    std::ofstream f(path);
    f << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
         "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\nf 5 6 7 8\n";
  }
  mesh::MeshLoadOptions o;
  o.unit_stated = true;
  mesh::MeshReport rep;
  const TriMesh body = mesh::load_mesh(path, o, &rep);
  const mesh::MeshRepair* r = repaired(rep, "drop_degenerate");
  REQUIRE(r);
  CHECK(r->faces_before == 14);  // 7 quads, 2 triangles each
  CHECK(r->faces_after == 12);
  CHECK(body.faces.size() == 12);
}

TEST_CASE("repair: the wrap gives a body for overlapping pieces, a fin and a self-crossing surface (issue 38)",
          "[mesh][repair]") {
  // Two 2 cm cubes overlapping by half their side are, as a body, the 3 x 2 x 2 cm box: the wrap
  // (alpha 2% of the diagonal: a quarter of the default's faces, for the suite's time) gives that
  // box's area, volume and RFT force. The
  // wrap lies `offset` outside the input and is projected back onto it, so what remains is the
  // rounding of its edges: kWrapTol bounds area and volume, kWrapForceTol the force (the default's
  // measured change on clean bodies: median 0.09%, scripts/wrap-defaults).
  constexpr double kWrapTol = 0.005, kWrapForceTol = 0.01;
  const TriMesh a = primitives::box(0.02, 0.02, 0.02, 0.02);
  const TriMesh two = joined(a, moved(a, {0.01, 0, 0}));
  const mesh::MeshDefect* d0 = nullptr;
  const mesh::MeshReport refused = refusal(two);
  d0 = found(refused, "overlap");
  REQUIRE(d0);
  CHECK_THAT(d0->fix, Contains("--wrap"));
  mesh::MeshLoadOptions o;
  o.wrap = 2 * mesh::kWrapRelative;
  mesh::MeshReport rep;
  const TriMesh body = mesh::check_mesh(two, "two cubes", o, &rep);
  REQUIRE(repaired(rep, "wrap"));
  CHECK(rep.intersections_checked);
  const TriMesh box = moved(primitives::box(0.03, 0.02, 0.02, 0.002), {0.005, 0, 0});
  CHECK(body.volume() == Approx(box.volume()).epsilon(kWrapTol));
  CHECK(body.area() == Approx(box.area()).epsilon(kWrapTol));
  for (const Vector3d& v : {Vector3d(0.1, 0, 0), Vector3d(0.1, 0.02, -0.03), Vector3d(0, 0, -0.1)}) {
    const Wrench3D wb = drag(body, {0, 0, -0.04}, v), wx = drag(box, {0, 0, -0.04}, v);
    INFO("v = " << v.transpose() << ": wrapped F = " << wb.F.transpose() << ", box " << wx.F.transpose());
    CHECK((wb.F - wx.F).norm() < kWrapForceTol * wx.F.norm());
  }
  // A fin: a triangle hanging off an edge of a cube (an edge in three faces) is refused, naming
  // the wrap; wrapped, the body is the cube and a thin sheet around the fin.
  TriMesh fin = a;
  fin.vertices.push_back({0.03, 0.0, 0.01});
  fin.faces.push_back({[&] {
                         int i = -1;
                         for (std::size_t k = 0; k < a.vertices.size(); ++k)
                           if ((a.vertices[k] - Vector3d(0.01, -0.01, 0.01)).norm() < 1e-12) i = static_cast<int>(k);
                         return i;
                       }(),
                       [&] {
                         int i = -1;
                         for (std::size_t k = 0; k < a.vertices.size(); ++k)
                           if ((a.vertices[k] - Vector3d(0.01, 0.01, 0.01)).norm() < 1e-12) i = static_cast<int>(k);
                         return i;
                       }(),
                       static_cast<int>(fin.vertices.size() - 1)});
  REQUIRE(fin.faces.back()[0] >= 0);
  REQUIRE(fin.faces.back()[1] >= 0);
  const mesh::MeshReport rf = refusal(fin, with([](mesh::MeshLoadOptions& x) { x.split_non_manifold = true; }));
  const mesh::MeshDefect* nm = found(rf, "non_manifold_edge");
  REQUIRE(nm);
  CHECK_THAT(nm->fix, Contains("--wrap"));
  mesh::MeshReport rw;
  const TriMesh wrapped_fin = mesh::check_mesh(fin, "fin", o, &rw);
  CHECK(wrapped_fin.volume() == Approx(a.volume()).epsilon(0.02));
  CHECK_THROWS_AS(mesh::check_mesh(two, "two", with([](mesh::MeshLoadOptions& x) { x.wrap = 1.0; })), InputError);
}

TEST_CASE("repair: a fill that bulges a flat hole is flagged (issue 38)", "[mesh][repair]") {
  // A 2 cm box gridded at 2 mm, missing a flat square of its top. A 1.2 cm hole inside the face
  // is filled flat (the box's volume to rounding) with no warning; the whole top (its rim on
  // the box's edges) is faired into a dome, +11.6% of volume measured: the patch's area exceeds
  // its flat span by more than kFillBulgeWarning and the report must say so.
  constexpr double kFlatFillTol = 1e-9;
  const TriMesh box = primitives::box(0.02, 0.02, 0.02, 0.002);
  for (const double half : {0.006, 0.011}) {
    TriMesh holed = box;
    holed.faces.clear();
    for (const auto& f : box.faces) {
      const Vector3d c = (box.vertices[f[0]] + box.vertices[f[1]] + box.vertices[f[2]]) / 3.0;
      if (!(c.z() > 0.0099 && std::abs(c.x()) < half && std::abs(c.y()) < half)) holed.faces.push_back(f);
    }
    REQUIRE(holed.faces.size() < box.faces.size());
    mesh::MeshReport rep;
    const TriMesh filled =
        mesh::check_mesh(holed, "holed box", with([](mesh::MeshLoadOptions& o) { o.fill_holes = 2.0; }), &rep);
    REQUIRE(repaired(rep, "fill_holes"));
    const double dv = filled.volume() / box.volume() - 1.0;
    bool warned = false;
    for (const auto& w : rep.warnings) warned = warned || w.find("bulged") != std::string::npos;
    INFO("hole half-width " << half << ": volume change " << 100 * dv << "%, warned " << warned);
    if (half < 0.01) {
      CHECK(std::abs(dv) < kFlatFillTol);
      CHECK_FALSE(warned);
    } else {
      CHECK(dv > 0.05);
      CHECK(warned);
    }
  }
}
