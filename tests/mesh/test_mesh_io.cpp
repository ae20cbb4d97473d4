#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <fstream>

#include "grft/error.hpp"
#include "grft/body/evaluator.hpp"
#include "grft/mesh/mesh_io.hpp"
#include "grft/body/trimesh.hpp"

using namespace grft;
using Catch::Contains;

namespace {
const std::string kDir = GRFT_TEST_TMP;

// A 1 cm cube as 12 outward triangles (8 shared points).
TriMesh cube() {
  TriMesh m = primitives::box(0.01, 0.01, 0.01, 1.0);
  return m;
}

// The repair of that name in the report, or nullptr.
const mesh::MeshRepair* repaired(const mesh::MeshReport& rep, const std::string& name) {
  for (const auto& r : rep.repairs)
    if (r.name == name) return &r;
  return nullptr;
}

void write_text(const std::string& path, const std::string& s) {
  std::ofstream(path, std::ios::binary) << s;
}

std::string ascii_stl(const TriMesh& m) {
  std::string s = "solid cube\n";
  for (const auto& f : m.faces) {
    s += " facet normal 0 0 0\n  outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const auto& v = m.vertices[f[k]];
      s += "   vertex " + std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
    }
    s += "  endloop\n endfacet\n";
  }
  return s + "endsolid cube\n";
}

void binary_stl(const std::string& path, const TriMesh& m) {
  std::ofstream o(path, std::ios::binary);
  char header[80] = "grft test binary stl";
  o.write(header, 80);
  const std::uint32_t n = static_cast<std::uint32_t>(m.faces.size());
  o.write(reinterpret_cast<const char*>(&n), 4);
  for (const auto& f : m.faces) {
    float buf[12] = {0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) buf[3 + 3 * k + c] = static_cast<float>(m.vertices[f[k]][c]);
    o.write(reinterpret_cast<const char*>(buf), 48);
    const std::uint16_t attr = 0;
    o.write(reinterpret_cast<const char*>(&attr), 2);
  }
}

std::string off(const TriMesh& m) {
  std::string s = "OFF\n" + std::to_string(m.vertices.size()) + " " + std::to_string(m.faces.size()) + " 0\n";
  for (const auto& v : m.vertices)
    s += std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
  for (const auto& f : m.faces)
    s += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
  return s;
}

std::string obj(const TriMesh& m) {
  std::string s;
  for (const auto& v : m.vertices)
    s += "v " + std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
  for (const auto& f : m.faces)
    s += "f " + std::to_string(f[0] + 1) + " " + std::to_string(f[1] + 1) + " " + std::to_string(f[2] + 1) + "\n";
  return s;
}

std::string ply(const TriMesh& m) {
  std::string s = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(m.vertices.size()) +
                  "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                  std::to_string(m.faces.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& v : m.vertices)
    s += std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
  for (const auto& f : m.faces)
    s += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
  return s;
}
}  // namespace

TEST_CASE("meshes: each format reads a cube, merged and outward", "[mesh][io]") {
  const TriMesh c = cube();
  write_text(kDir + "/cube_ascii.stl", ascii_stl(c));
  binary_stl(kDir + "/cube_binary.stl", c);
  write_text(kDir + "/cube.off", off(c));
  write_text(kDir + "/cube.obj", obj(c));
  write_text(kDir + "/cube.ply", ply(c));
  for (const char* f : {"cube_ascii.stl", "cube_binary.stl", "cube.off", "cube.obj", "cube.ply"}) {
    INFO(f);
    mesh::MeshReport rep;
    const TriMesh m = mesh::load_mesh(kDir + "/" + f, {}, &rep);
    CHECK(m.faces.size() == 12);
    CHECK(m.volume() == Approx(1e-6).epsilon(1e-5));  // binary STL stores floats
    CHECK(rep.summary().find("closed, consistently and outward wound") != std::string::npos);
  }
  // STL repeats each corner once per facet; equal points are welded, so the result has the
  // cube's 8 corners.
  mesh::MeshReport rep;
  mesh::load_mesh(kDir + "/cube_ascii.stl", {}, &rep);
  CHECK(rep.vertices == 8);
  // Points repeated in an OFF file are welded, and reported.
  TriMesh dup = c;
  const int extra = static_cast<int>(dup.vertices.size());
  dup.vertices.push_back(dup.vertices[dup.faces[0][0]]);
  dup.faces[0][0] = extra;
  write_text(kDir + "/cube_dup.off", off(dup));
  mesh::load_mesh(kDir + "/cube_dup.off", {}, &rep);
  REQUIRE(repaired(rep, "weld"));
  CHECK(repaired(rep, "weld")->detail.rfind("1 points", 0) == 0);
  CHECK(rep.vertices == 8);
  // Millimetre files: the scale option.
  TriMesh mm = c;
  for (auto& v : mm.vertices) v *= 1000.0;
  write_text(kDir + "/cube_mm.off", off(mm));
  mesh::MeshLoadOptions o;
  o.scale = 1e-3;
  CHECK(mesh::load_mesh(kDir + "/cube_mm.off", o).volume() == Approx(1e-6).epsilon(1e-9));
}

TEST_CASE("meshes: inward and inconsistent orientation are repaired and reported", "[mesh][io]") {
  TriMesh in = cube();
  for (auto& f : in.faces) std::swap(f[1], f[2]);
  mesh::MeshReport rep;
  TriMesh m = mesh::check_mesh(in, "inward");
  m = mesh::check_mesh(in, "inward", {}, &rep);
  CHECK(repaired(rep, "outward"));
  CHECK(m.volume() == Approx(1e-6));
  TriMesh mixed = cube();
  std::swap(mixed.faces[3][1], mixed.faces[3][2]);
  m = mesh::check_mesh(mixed, "mixed", {}, &rep);
  REQUIRE(repaired(rep, "orient"));
  CHECK(repaired(rep, "orient")->detail.rfind("1 faces", 0) == 0);
  CHECK(m.volume() == Approx(1e-6));
}

TEST_CASE("meshes: each broken class gets its own clear error", "[mesh][io][errors]") {
  TriMesh open = cube();
  open.faces.pop_back();
  CHECK_THROWS_WITH(mesh::check_mesh(open, "open"), Contains("open") && Contains("border edges"));
  TriMesh two = cube();  // two overlapping cubes in one surface
  TriMesh shifted = cube();
  const int base = static_cast<int>(two.vertices.size());
  for (auto& v : shifted.vertices) two.vertices.push_back(v + Eigen::Vector3d(0.004, 0.003, 0.002));
  for (auto f : shifted.faces) two.faces.push_back({f[0] + base, f[1] + base, f[2] + base});
  // Two clean pieces crossing each other overlap; that is not a self-intersection (defect 5).
  CHECK_THROWS_WITH(mesh::check_mesh(two, "two"), Contains("overlap") && Contains("pairs of faces") &&
                                                      Contains("--union") && !Contains("intersects itself"));
  TriMesh nan = cube();
  nan.vertices[0].x() = std::nan("");
  CHECK_THROWS_WITH(mesh::check_mesh(nan, "nan"), Contains("1 points have non-finite"));
  CHECK_THROWS_WITH(mesh::check_mesh(TriMesh{}, "empty"), Contains("empty"));
  TriMesh degenerate = cube();
  degenerate.faces.push_back({0, 0, 1});  // a repeated index: dropped, and reported
  mesh::MeshReport rep;
  CHECK(mesh::check_mesh(degenerate, "degenerate", {}, &rep).faces.size() == 12);
  REQUIRE(repaired(rep, "drop_degenerate"));
  CHECK(repaired(rep, "drop_degenerate")->faces_after == 12);
  write_text(kDir + "/empty.stl", "");
  CHECK_THROWS_WITH(mesh::load_mesh(kDir + "/empty.stl"), Contains("empty"));
  static const char garbage[] = "\x7f\x45\x4c\x46\x02\x01 not a mesh at all \xff\xfe";
  write_text(kDir + "/garbage.off", std::string(garbage, sizeof garbage - 1));
  CHECK_THROWS_WITH(mesh::load_mesh(kDir + "/garbage.off"), Contains("not a valid off file"));
  write_text(kDir + "/garbage.stl", "solid x\n facet normal 0 0 0\n outer loop\n vertex 1 2\n");
  CHECK_THROWS_AS(mesh::load_mesh(kDir + "/garbage.stl"), InputError);
  CHECK_THROWS_WITH(mesh::load_mesh(kDir + "/cube.xyz"), Contains("unknown mesh format"));
  CHECK_THROWS_WITH(mesh::load_mesh(kDir + "/does_not_exist.stl"), Contains("cannot open"));
}

TEST_CASE("meshes: isotropic remeshing keeps the shape and the force", "[mesh][remesh]") {
  const TriMesh sphere = primitives::sphere(0.02, 24, 13);
  mesh::MeshLoadOptions o;
  o.remesh_size = 0.002;
  mesh::MeshReport rep;
  const TriMesh r = mesh::check_mesh(sphere, "sphere", o, &rep);
  CHECK(repaired(rep, "remesh"));
  CHECK(r.faces.size() > sphere.faces.size());
  CHECK(r.volume() == Approx(sphere.volume()).epsilon(0.02));
  // Remeshing a coarse inscribed sphere keeps its facets' geometry: forces agree to a few %.
  const Evaluator a(std::make_shared<const Surface>(sphere), Rft3D()), b(std::make_shared<const Surface>(r), Rft3D());
  auto wa = a.make_workspace(), wb = b.make_workspace();
  Pose X;
  X.p_WB.z() = -0.05;
  Twist V;
  V.v_WB.x() = 0.1;
  const Wrench3D fa = a.evaluate(X, V, {}, wa), fb = b.evaluate(X, V, {}, wb);
  CHECK(fb.F.x() == Approx(fa.F.x()).epsilon(0.05));
}

TEST_CASE("meshes: a vertex beyond 1000 km is refused, never a force (issue 16, defect 6)", "[mesh][io][errors]") {
  // A tetrahedron with one vertex at 1e308: its face areas overflow. It was accepted ("area
  // inf"), then the evaluator dropped the infinite faces and returned a plausible force.
  write_text(kDir + "/big.off",
             "OFF\n4 4 0\n0 0 0\n0.01 0 0\n0 0.01 0\n0 0 1e308\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  CHECK_THROWS_WITH(mesh::load_mesh(kDir + "/big.off"), Contains("point 4 of 4") && Contains("beyond"));
  // A millimetre mesh read as metres stays accepted here (a 2 m body is possible); at a scale
  // that puts it beyond 1e6 m it is refused, naming the scale.
  mesh::MeshLoadOptions huge;
  huge.scale = 1e9;
  CHECK_THROWS_WITH(mesh::check_mesh(cube(), "cube", huge), Contains("after the scale") && Contains("beyond"));
  // The evaluator's own entry refuses it too (arrays from C++, C or Python).
  TriMesh t = cube();
  std::size_t top = 0;  // a corner on the top face: raised, the cube stays an outward body
  while (t.vertices[top].z() < 0) ++top;
  t.vertices[top].z() = 1e308;
  CHECK_THROWS_WITH(Surface(t), Contains("mesh vertex " + std::to_string(top)) && Contains("beyond 1e6 m"));
  t.vertices[top].z() = 0.5 * kMaxCoordinate;  // inside the bound: a (very large) body
  CHECK_NOTHROW(Surface(t));
}

TEST_CASE("meshes: OBJ errors name the line and the problem (issue 16, defect 4)", "[mesh][io][errors]") {
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  struct Case {
    const char* file;
    std::string text;
    const char* says;
  };
  const Case cases[] = {
      {"polyline.obj", tri + "l 1 2\n", "polyline.obj:4: not a valid obj file (a polyline ('l')"},
      {"nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "nan.obj:2:"},
      {"range.obj", tri + "f 1 2 4\n", "range.obj:4: not a valid obj file (face index 4, but the file has 3 vertices"},
      {"back.obj", tri + "f -1 -2 -4\n", "back.obj:4:"},
      {"zero.obj", tri + "f 0 1 2\n", "index 0: OBJ indices start at 1"},
      {"vertices_only.obj", tri, "3 vertices but no faces"},
      {"word.obj", tri + "f 1 x 3\n", "face index 'x' is not an integer"},
      {"freeform.obj", tri + "cstype bspline\n", "free-form geometry"},
  };
  for (const Case& c : cases) {
    INFO(c.file);
    write_text(kDir + "/" + c.file, c.text);
    CHECK_THROWS_WITH(mesh::load_mesh(kDir + "/" + c.file), Contains(c.says));
  }
  // What exporters write besides geometry is read past: comments, groups, smoothing, materials,
  // texture and normal indices, a vertex colour, quads, and a face naming a vertex defined later.
  write_text(kDir + "/exported.obj",
             "# exported\nmtllib a.mtl\no box\nv -1 -1 -1 0.5 0.5 0.5\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\n"
             "v 1 -1 1\nvt 0 0\nvn 0 0 1\ng side\ns off\nusemtl m\nf 1/1/1 4/1/1 3/1/1 2/1/1\nf 5//1 6//1 7//1 8//1\n"
             "v 1 1 1\nv -1 1 1\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  mesh::MeshReport rep;
  const TriMesh m = mesh::load_mesh(kDir + "/exported.obj", {}, &rep);
  CHECK(m.faces.size() == 12);
  CHECK(m.volume() == Approx(8.0).epsilon(1e-12));
}

namespace {
// Two disjoint cubes as one mesh (the second moved 2 cm along x).
TriMesh two_cubes() {
  TriMesh m = cube(), b = cube();
  const int off = static_cast<int>(m.vertices.size());
  for (auto v : b.vertices) m.vertices.push_back(v + Eigen::Vector3d(0.02, 0, 0));
  for (auto f : b.faces) m.faces.push_back({f[0] + off, f[1] + off, f[2] + off});
  return m;
}
// A binary little-endian PLY of m whose header announces `faces_announced` faces.
void binary_ply(const std::string& path, const TriMesh& m, std::size_t faces_announced) {
  std::ofstream o(path, std::ios::binary);
  o << "ply\nformat binary_little_endian 1.0\nelement vertex " << m.vertices.size()
    << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << faces_announced
    << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& v : m.vertices)
    for (int c = 0; c < 3; ++c) {
      const float x = static_cast<float>(v[c]);
      o.write(reinterpret_cast<const char*>(&x), 4);
    }
  for (const auto& f : m.faces) {
    const unsigned char k = 3;
    o.write(reinterpret_cast<const char*>(&k), 1);
    for (int c = 0; c < 3; ++c) {
      const std::int32_t i = f[c];
      o.write(reinterpret_cast<const char*>(&i), 4);
    }
  }
}
}  // namespace

TEST_CASE("meshes: a header announcing fewer faces than the file holds is refused", "[mesh][io][errors]") {
  // Two cubes whose header counts only the first cube's 12 faces: read by the count, the second
  // cube (half the body) would be lost without a word. OFF, ASCII and binary PLY are refused,
  // naming the counts; with the right counts the same files read both cubes.
  const TriMesh m = two_cubes();
  const std::string all = std::to_string(m.faces.size()), short_count = "12";
  std::string o = off(m);
  write_text(kDir + "/two_ok.off", o);
  o.replace(o.find(" " + all + " 0\n"), all.size() + 4, " " + short_count + " 0\n");
  write_text(kDir + "/two_short.off", o);
  std::string p = ply(m);
  write_text(kDir + "/two_ok.ply", p);
  p.replace(p.find("element face " + all), 13 + all.size(), "element face " + short_count);
  write_text(kDir + "/two_short.ply", p);
  binary_ply(kDir + "/two_ok_bin.ply", m, m.faces.size());
  binary_ply(kDir + "/two_short_bin.ply", m, 12);
  for (const char* f : {"two_ok.off", "two_ok.ply", "two_ok_bin.ply"}) {
    INFO(f);
    const TriMesh r = mesh::load_mesh(kDir + "/" + f);
    CHECK(r.faces.size() == 24);
    CHECK(r.volume() == Approx(2e-6).epsilon(1e-5));  // float coordinates in the binary PLY
  }
  CHECK_THROWS_WITH(mesh::load_mesh(kDir + "/two_short.off"),
                    Contains("announces 16 vertices and 12 faces, but 12 more non-comment lines follow"));
  CHECK_THROWS_WITH(mesh::load_mesh(kDir + "/two_short.ply"),
                    Contains("announces 28 records") && Contains("40 data lines"));
  CHECK_THROWS_WITH(mesh::load_mesh(kDir + "/two_short_bin.ply"),
                    Contains("bytes of records it does not announce"));
}

TEST_CASE("meshes: the report's wording", "[mesh][io]") {
  // A weld measures nothing (no point moves): its line gives no "area 0 -> 0 m^2" (issue 38).
  binary_stl(kDir + "/cube_words.stl", cube());
  mesh::MeshReport rep;
  mesh::load_mesh(kDir + "/cube_words.stl", {}, &rep);
  REQUIRE(repaired(rep, "weld"));
  const std::string s = rep.summary();
  CHECK_THAT(s, Contains("repaired: weld"));
  CHECK(s.find("area 0 -> 0") == std::string::npos);
}

TEST_CASE("meshes: an STL that would read back refused is not written", "[mesh][io][errors]") {
  // Two boxes united, the second's top 1e-9 m above the first's (0.12 m up): the union's step
  // is clean in double, but STL's float32 (spacing 7.5e-9 there) folds it into 8 crossing
  // pairs. Before session 20 `--write body.stl` wrote it and reading it back refused it; now
  // the STL is refused before anything is written, naming .obj and .off, which read back clean.
  const auto box = [](Eigen::Vector3d lo, Eigen::Vector3d hi) {
    TriMesh m = primitives::box(hi.x() - lo.x(), hi.y() - lo.y(), hi.z() - lo.z(), 1.0);
    for (auto& v : m.vertices) v += 0.5 * (lo + hi);
    return m;
  };
  TriMesh two = box({0.1, 0.1, 0.1}, {0.12, 0.12, 0.12});
  const TriMesh b = box({0.11, 0.105, 0.105}, {0.13, 0.115, 0.12 + 1e-9});
  const int off = static_cast<int>(two.vertices.size());
  two.vertices.insert(two.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (auto f : b.faces) two.faces.push_back({f[0] + off, f[1] + off, f[2] + off});
  mesh::MeshLoadOptions o;
  o.union_overlaps = true;
  const TriMesh body = mesh::check_mesh(two, "step", o);
  const std::string stl = kDir + "/step_union.stl", obj = kDir + "/step_union.obj";
  std::remove(stl.c_str());
  CHECK_THROWS_WITH(mesh::write_mesh(body, stl), Contains("not written") && Contains(".obj or .off"));
  CHECK_FALSE(std::ifstream(stl).good());
  mesh::write_mesh(body, obj);
  const TriMesh back = mesh::load_mesh(obj);
  CHECK(back.volume() == Approx(body.volume()).epsilon(1e-12));
  // A body STL holds cleanly is written, and reads back.
  const std::string cube_stl = kDir + "/cube_written.stl";
  mesh::write_mesh(cube(), cube_stl);
  CHECK(mesh::load_mesh(cube_stl).faces.size() == 12);
}
