// The only translation unit that includes CGAL's polygon-mesh processing.
#include "grft/mesh/mesh_io.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "grft/error.hpp"
#include "grft/io.hpp"

namespace grft::mesh {

namespace PMP = CGAL::Polygon_mesh_processing;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;

std::string MeshReport::summary() const {
  std::ostringstream s;
  s << "format " << format << ": " << points_read << " points, " << polygons_read << " polygons read\n";
  if (duplicate_points_merged) s << "repaired: " << duplicate_points_merged << " duplicate points merged\n";
  if (polygons_removed) s << "repaired: " << polygons_removed << " degenerate or duplicate polygons removed\n";
  if (non_manifold_split) s << "repaired: non-manifold vertices duplicated so the surface could be oriented\n";
  if (reoriented) s << "repaired: inconsistently oriented faces turned to agree\n";
  if (flipped_outward) s << "repaired: the surface pointed inward; all faces reversed\n";
  if (degenerate_faces) s << "note: " << degenerate_faces << " zero-area triangles (they carry no force)\n";
  if (remeshed) s << "remeshed isotropically\n";
  s << "result: closed, manifold, outward, not self-intersecting; " << vertices << " vertices, " << faces
    << " triangles, area " << area << " m^2, volume " << volume << " m^3\n";
  s << "bounding box (" << lo.x() << ", " << lo.y() << ", " << lo.z() << ") to (" << hi.x() << ", " << hi.y() << ", "
    << hi.z() << ") m, size " << size() << " m";
  return s.str();
}

std::string size_warning(const MeshReport& rep) {
  const double size = rep.size();
  if (size >= kPlausibleSize[0] && size <= kPlausibleSize[1]) return {};
  std::ostringstream s;
  s << "the body is " << size << " m across, outside " << kPlausibleSize[0] << " to " << kPlausibleSize[1]
    << " m; if the file is not in metres give its unit (--unit mm, cm or in)";
  return s.str();
}

double unit_scale(const std::string& unit) {
  if (unit == "m") return 1.0;
  if (unit == "cm") return 1e-2;
  if (unit == "mm") return 1e-3;
  if (unit == "in") return 0.0254;
  throw InputError("--unit '" + unit + "': expected m, cm, mm or in");
}

namespace {

TriMesh finish(std::vector<Point> points, std::vector<std::vector<std::size_t>> polys, const std::string& name,
               const MeshLoadOptions& opt, MeshReport& rep) {
  require_positive(opt.scale, "mesh scale");
  rep.points_read = points.size();
  rep.polygons_read = polys.size();
  if (points.empty() || polys.empty()) throw InputError(name + ": the mesh is empty (no points or no faces)");
  std::size_t bad = 0;
  for (const auto& p : points)
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) ++bad;
  if (bad) throw InputError(name + ": " + std::to_string(bad) + " points have non-finite (NaN or infinite) coordinates");
  for (const auto& poly : polys)
    for (std::size_t i : poly)
      if (i >= points.size()) throw InputError(name + ": a face refers to point " + std::to_string(i) + " of " + std::to_string(points.size()));
  if (opt.scale != 1.0)
    for (auto& p : points) p = Point(p.x() * opt.scale, p.y() * opt.scale, p.z() * opt.scale);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Point& p = points[i];
    if (std::max({std::abs(p.x()), std::abs(p.y()), std::abs(p.z())}) > kMaxCoordinate) {
      std::ostringstream m;
      m << name << ": point " << i + 1 << " of " << points.size() << " = (" << p.x() << ", " << p.y() << ", " << p.z()
        << ") m (after the scale " << opt.scale << ") lies beyond " << kMaxCoordinate
        << " m: no body is that large; a corrupt vertex, or a unit error (--mesh-scale 1e-3 reads millimetres)";
      throw InputError(m.str());
    }
  }

  PMP::repair_polygon_soup(points, polys);
  rep.duplicate_points_merged = rep.points_read - std::min(rep.points_read, points.size());
  rep.polygons_removed = rep.polygons_read - std::min(rep.polygons_read, polys.size());
  if (polys.empty()) throw InputError(name + ": no valid faces remain after removing degenerate polygons");
  const std::size_t before = points.size();
  const std::vector<std::vector<std::size_t>> polys_before = polys;
  rep.non_manifold_split = !PMP::orient_polygon_soup(points, polys);
  rep.non_manifold_split = rep.non_manifold_split || points.size() != before;
  rep.reoriented = false;
  for (std::size_t i = 0; i < polys.size() && i < polys_before.size() && !rep.reoriented; ++i)
    rep.reoriented = polys[i] != polys_before[i];

  Mesh m;
  PMP::polygon_soup_to_polygon_mesh(points, polys, m);
  if (!CGAL::is_triangle_mesh(m)) PMP::triangulate_faces(m);
  std::size_t border = 0;
  for (auto h : m.halfedges())
    if (m.is_border(h)) ++border;
  if (border)
    throw InputError(name + ": the surface is open (" + std::to_string(border) +
                     " border edges); RFT needs a closed surface around the body");
  std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
  PMP::self_intersections(m, std::back_inserter(pairs));
  if (!pairs.empty())
    throw InputError(name + ": the surface intersects itself (" + std::to_string(pairs.size()) +
                     " pairs of faces); repair it in a mesh editor");
  if (!PMP::is_outward_oriented(m)) {
    PMP::reverse_face_orientations(m);
    rep.flipped_outward = true;
  }
  if (opt.remesh_size > 0.0) {
    require_finite(opt.remesh_size, "remesh size");
    PMP::isotropic_remeshing(faces(m), opt.remesh_size, m, CGAL::parameters::number_of_iterations(opt.remesh_iterations));
    m.collect_garbage();
    rep.remeshed = true;
  }
  for (auto f : m.faces())
    if (PMP::is_degenerate_triangle_face(f, m)) ++rep.degenerate_faces;
  TriMesh out;
  std::vector<int> index(m.number_of_vertices() + m.number_of_removed_vertices(), -1);
  for (auto v : m.vertices()) {
    index[v.idx()] = static_cast<int>(out.vertices.size());
    const Point& p = m.point(v);
    out.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  for (auto f : m.faces()) {
    std::array<int, 3> t{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(m.halfedge(f), m)) t[k++] = index[v.idx()];
    out.faces.push_back(t);
  }
  rep.vertices = out.vertices.size();
  rep.faces = out.faces.size();
  rep.area = out.area();
  rep.volume = out.volume();
  rep.lo = rep.hi = out.vertices.front();
  for (const auto& v : out.vertices) {
    rep.lo = rep.lo.cwiseMin(v);
    rep.hi = rep.hi.cwiseMax(v);
  }
  return out;
}

// CGAL 5.5's OFF scanner has undefined behaviour on malformed input, found by fuzzing (a
// negative polygon size, a garbled keyword, texture coordinates, a '#' inside the header:
// fuzz/corpus/mesh_off/regression-*). grft therefore reads OFF itself: plain ASCII only, the
// keyword OFF alone on its line or followed by the counts, '#' comments on their own lines,
// vertex lines of exactly 3 numbers, face lines of exactly k + 1 integers (k >= 3,
// 0 <= index < nv). Colours, normals, textures and binary OFF are refused.
void read_off(const std::string& path, std::vector<Point>& points, std::vector<std::vector<std::size_t>>& polys) {
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto bad = [&](const std::string& what) { throw InputError(path + ": not a valid off file (" + what + ")"); };
  if (text.find('\0') != std::string::npos) bad("it contains NUL bytes; grft reads plain ASCII OFF");
  std::istringstream s(text);
  std::vector<std::vector<std::string>> lines;
  for (std::string line; std::getline(s, line);) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    if (line.find('#') != std::string::npos) bad("a '#' comment must stand on its own line");
    std::istringstream ts(line);
    std::vector<std::string> t;
    for (std::string w; ts >> w;) t.push_back(w);
    if (!t.empty()) lines.push_back(std::move(t));  // \f or \v only: blank as well (fuzz find)
  }
  if (lines.empty() || lines[0][0] != "OFF")
    bad("grft reads plain ASCII OFF; the first word must be OFF (convert COFF/NOFF/binary files to plain OFF, STL or PLY)");
  const auto as_int = [](const std::string& w, long long& out) {
    char* end = nullptr;
    errno = 0;
    out = std::strtoll(w.c_str(), &end, 10);
    return errno == 0 && end != w.c_str() && *end == '\0';
  };
  std::vector<std::string> counts(lines[0].begin() + 1, lines[0].end());
  std::size_t next = 1;
  if (counts.empty()) {
    if (lines.size() < 2) bad("no counts line");
    counts = lines[1];
    next = 2;
  }
  long long nv = -1, nf = -1, ne = 0;
  if (counts.size() != 3 || !as_int(counts[0], nv) || !as_int(counts[1], nf) || !as_int(counts[2], ne))
    bad("the counts line must be 'vertices faces edges'");
  if (nv <= 0 || nf <= 0 || nv > 100000000 || nf > 100000000) bad("vertex and face counts must be in 1..1e8");
  if (lines.size() < next + static_cast<std::size_t>(nv) + static_cast<std::size_t>(nf))
    bad("fewer lines than the counts announce");
  points.reserve(static_cast<std::size_t>(nv));
  for (long long v = 0; v < nv; ++v) {
    const auto& t = lines[next + static_cast<std::size_t>(v)];
    double c[3] = {0, 0, 0};
    if (t.size() != 3 || !parse_double(t[0], c[0]) || !parse_double(t[1], c[1]) || !parse_double(t[2], c[2]))
      bad("vertex " + std::to_string(v) + " must be a line of 3 numbers");
    points.emplace_back(c[0], c[1], c[2]);
  }
  for (long long f = 0; f < nf; ++f) {
    const auto& t = lines[next + static_cast<std::size_t>(nv + f)];
    long long k = -1;
    if (t.empty() || !as_int(t[0], k) || k < 3 || k > 1000 || static_cast<long long>(t.size()) != k + 1)
      bad("face " + std::to_string(f) + " must be a line 'k i1 ... ik' with k >= 3 and nothing after");
    std::vector<std::size_t> poly;
    for (long long j = 1; j <= k; ++j) {
      long long idx = -1;
      if (!as_int(t[static_cast<std::size_t>(j)], idx) || idx < 0 || idx >= nv)
        bad("face " + std::to_string(f) + " has an index outside 0.." + std::to_string(nv - 1));
      poly.push_back(static_cast<std::size_t>(idx));
    }
    polys.push_back(std::move(poly));
  }
}

// OBJ, read by grft for the same reason and to say where a file goes wrong: '#' comments, the
// vertex lines 'v x y z' (a fourth weight or three colour numbers after them are ignored), the
// face lines 'f' with indices i, i/t, i/t/n or i//n (1-based; negative counts back from the last
// vertex), and the statements that carry no geometry grft uses (vt, vn, vp, g, o, s, usemtl,
// mtllib) skipped. Polylines ('l'), points ('p') and free-form geometry are refused with their
// line: grft reads surfaces only.
void read_obj(const std::string& path, std::vector<Point>& points, std::vector<std::vector<std::size_t>>& polys) {
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t lineno = 0;  // 0: the file as a whole
  const auto bad = [&](const std::string& what) {
    throw InputError(path + (lineno ? ":" + std::to_string(lineno) : std::string()) + ": not a valid obj file (" + what + ")");
  };
  // Positive indices may name vertices defined further down: checked at the end, with the line.
  struct Pending {
    std::size_t poly, slot, line;
    long long index;
  };
  std::vector<Pending> forward;
  if (text.find('\0') != std::string::npos) {
    lineno = 1;
    bad("it contains NUL bytes; grft reads ASCII OBJ");
  }
  std::istringstream s(text);
  for (std::string line; std::getline(s, line);) {
    ++lineno;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream ts(line);
    std::string key;
    if (!(ts >> key)) continue;
    std::vector<std::string> t;
    for (std::string w; ts >> w;) t.push_back(w);
    if (key == "v") {
      double c[3];
      if (t.size() != 3 && t.size() != 4 && t.size() != 6) bad("a vertex line must be 'v x y z' (3 numbers, then a weight or a colour)");
      for (int k = 0; k < 3; ++k)
        if (!parse_double(t[static_cast<std::size_t>(k)], c[k]) || !std::isfinite(c[k]))
          bad("vertex " + std::to_string(points.size() + 1) + ": coordinate '" + t[static_cast<std::size_t>(k)] +
              "' is not a finite number");
      points.emplace_back(c[0], c[1], c[2]);
    } else if (key == "f") {
      if (t.size() < 3) bad("a face needs at least 3 vertices");
      std::vector<std::size_t> poly;
      for (const std::string& w : t) {
        const std::string first = w.substr(0, w.find('/'));
        char* end = nullptr;
        errno = 0;
        const long long idx = std::strtoll(first.c_str(), &end, 10);
        if (errno != 0 || end == first.c_str() || *end != '\0') bad("face index '" + w + "' is not an integer");
        if (idx == 0) bad("face index 0: OBJ indices start at 1 (or count back from -1)");
        const long long n = static_cast<long long>(points.size());
        if (idx < 0 && n + idx < 0)
          bad("face index " + std::to_string(idx) + " counts back past the first of the " + std::to_string(n) +
              " vertices defined before this line");
        if (idx > n) forward.push_back({polys.size(), poly.size(), lineno, idx});
        poly.push_back(static_cast<std::size_t>(idx > 0 ? idx - 1 : n + idx));
      }
      polys.push_back(std::move(poly));
    } else if (key == "l" || key == "p") {
      bad(std::string(key == "l" ? "a polyline ('l')" : "points ('p')") +
          ": grft reads surfaces (f lines) only; remove the line and point elements or export the surface");
    } else if (key == "curv" || key == "curv2" || key == "surf" || key == "cstype") {
      bad("free-form geometry ('" + key + "'): export the surface as triangles or polygons");
    } else if (key != "vt" && key != "vn" && key != "vp" && key != "g" && key != "o" && key != "s" && key != "usemtl" &&
               key != "mtllib") {
      bad("unknown statement '" + key + "'");
    }
  }
  if (points.empty()) {
    lineno = 0;
    bad("no vertices (v lines)");
  }
  for (const Pending& f : forward)
    if (f.index > static_cast<long long>(points.size())) {
      lineno = f.line;
      bad("face index " + std::to_string(f.index) + ", but the file has " + std::to_string(points.size()) + " vertices");
    }
  if (polys.empty()) {
    lineno = 0;
    bad(std::to_string(points.size()) + " vertices but no faces (f lines)");
  }
}

std::string extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string e = dot == std::string::npos ? "" : path.substr(dot + 1);
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

}  // namespace

TriMesh load_mesh(const std::string& path, const MeshLoadOptions& opt, MeshReport* report) {
  MeshReport rep;
  rep.format = extension(path);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path + ": a directory, not a mesh file (expected an .stl, .obj, .off or .ply file)");
  if (rep.format != "stl" && rep.format != "obj" && rep.format != "off" && rep.format != "ply")
    throw InputError(path + ": unknown mesh format '" + rep.format + "'; expected .stl, .obj, .off or .ply");
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw InputError("cannot open '" + path + "' for reading");
    probe.seekg(0, std::ios::end);
    if (probe.tellg() <= 0) throw InputError(path + ": the file is empty");
  }
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> polys;
  if (rep.format == "off") {
    read_off(path, points, polys);
  } else if (rep.format == "obj") {
    read_obj(path, points, polys);
  } else {
    bool ok = false;
    try {
      ok = CGAL::IO::read_polygon_soup(path, points, polys, CGAL::parameters::verbose(false));
    } catch (const std::exception& e) {
      throw InputError(path + ": not a valid " + rep.format + " file (" + e.what() + ")");
    }
    if (!ok) throw InputError(path + ": not a valid " + rep.format + " file (the reader stopped)");
  }
  TriMesh out = finish(std::move(points), std::move(polys), path, opt, rep);
  if (report) *report = rep;
  return out;
}

TriMesh check_mesh(const TriMesh& in, const std::string& name, const MeshLoadOptions& opt, MeshReport* report) {
  MeshReport rep;
  rep.format = "memory";
  std::vector<Point> points;
  for (const auto& v : in.vertices) points.emplace_back(v.x(), v.y(), v.z());
  std::vector<std::vector<std::size_t>> polys;
  for (const auto& f : in.faces) {
    for (int i : f)
      if (i < 0) throw InputError(name + ": a face refers to a negative vertex index");
    polys.push_back({static_cast<std::size_t>(f[0]), static_cast<std::size_t>(f[1]), static_cast<std::size_t>(f[2])});
  }
  TriMesh out = finish(std::move(points), std::move(polys), name, opt, rep);
  if (report) *report = rep;
  return out;
}

}  // namespace grft::mesh
