// The diagnosis and the order of the repairs (the pipeline behind load_mesh and check_mesh).
// The readers are in mesh_readers.cpp, the report's text and JSON in mesh_report.cpp, the
// geometry CGAL does (intersections, hole filling, union, remeshing, PLY) behind
// mesh_internal.hpp in mesh_cgal.cpp; the topology is grft's own (mesh_topology.hpp).
#include "grft/mesh/mesh_io.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <functional>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <numeric>
#include <sstream>
#include <unordered_map>

#include "grft/io.hpp"
#include "grft/body/mesh_topology.hpp"
#include "mesh_internal.hpp"

namespace grft::mesh {

using detail::point_text;
using detail::Soup;
using Eigen::Vector3d;

namespace {

// How many instances a defect lists by face.
constexpr std::size_t kListed = 5;

// Points closer than tol (m) become one: union-find over a grid of cells of side tol (each
// point against the 27 cells around it). tol = 0: equal coordinates only. Returns for each
// point its representative (the lowest index of its cluster).
std::vector<std::size_t> cluster(const std::vector<Vector3d>& pts, double tol) {
  const std::size_t n = pts.size();
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  const auto unite = [&](std::size_t a, std::size_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  };
  if (tol <= 0) {
    // Equal coordinates: an open-addressing hash of their bits (-0 made +0), O(n); each point
    // maps to the first point at its place.
    std::size_t cap = 16;
    while (cap < 2 * n) cap *= 2;
    std::vector<std::int64_t> slot(cap, -1);
    const auto bits = [](double v) {
      v += 0.0;  // -0.0 -> +0.0
      std::uint64_t b;
      std::memcpy(&b, &v, sizeof b);
      return b;
    };
    for (std::size_t i = 0; i < n; ++i) {
      const Vector3d& p = pts[i];
      std::uint64_t h = bits(p.x()) * 0x9E3779B97F4A7C15ULL;
      h ^= bits(p.y()) + 0x7F4A7C159E3779B9ULL + (h << 6) + (h >> 2);
      h ^= bits(p.z()) * 0xC2B2AE3D27D4EB4FULL + (h << 6) + (h >> 2);
      for (std::size_t k = (h ^ (h >> 29)) & (cap - 1);; k = (k + 1) & (cap - 1)) {
        if (slot[k] < 0) {
          slot[k] = static_cast<std::int64_t>(i);
          break;
        }
        if (pts[static_cast<std::size_t>(slot[k])] == p) {
          parent[i] = static_cast<std::size_t>(slot[k]);
          break;
        }
      }
    }
    return parent;
  } else {
    struct Key {
      std::int64_t x, y, z;
      bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
    };
    struct Hash {  // unsigned arithmetic: wraps, never overflows
      std::size_t operator()(const Key& k) const {
        return static_cast<std::size_t>(static_cast<std::uint64_t>(k.x) * 73856093ULL ^
                                        static_cast<std::uint64_t>(k.y) * 19349663ULL ^
                                        static_cast<std::uint64_t>(k.z) * 83492791ULL);
      }
    };
    std::unordered_map<Key, std::vector<std::size_t>, Hash> grid;
    grid.reserve(n);
    // Cells counted from the box's low corner: at most (diagonal / tol) of them per axis,
    // which the callers keep below 1e13 (tol >= 1e-12 of the diagonal), well inside int64.
    Vector3d lo = pts.empty() ? Vector3d::Zero() : pts.front();
    for (const auto& p : pts) lo = lo.cwiseMin(p);
    const auto key = [&, lo](const Vector3d& p) {
      const Vector3d c = ((p - lo) / tol).array().floor();
      return Key{static_cast<std::int64_t>(c.x()), static_cast<std::int64_t>(c.y()), static_cast<std::int64_t>(c.z())};
    };
    for (std::size_t i = 0; i < n; ++i) grid[key(pts[i])].push_back(i);
    const double tol2 = tol * tol;
    for (std::size_t i = 0; i < n; ++i) {
      const Key k = key(pts[i]);
      for (std::int64_t dx = -1; dx <= 1; ++dx)
        for (std::int64_t dy = -1; dy <= 1; ++dy)
          for (std::int64_t dz = -1; dz <= 1; ++dz) {
            const auto it = grid.find(Key{k.x + dx, k.y + dy, k.z + dz});
            if (it == grid.end()) continue;
            for (std::size_t j : it->second)
              if (j > i && (pts[j] - pts[i]).squaredNorm() <= tol2) unite(i, j);
          }
    }
  }
  std::vector<std::size_t> rep(n);
  for (std::size_t i = 0; i < n; ++i) rep[i] = find(i);
  return rep;
}

double diagonal(const std::vector<Vector3d>& pts) {
  Vector3d lo = pts.front(), hi = pts.front();
  for (const auto& p : pts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

}  // namespace

namespace detail {

// A polygon's triangles (mesh_internal.hpp): ear clipping in its best-fit plane (Newell's
// normal), then flips to the constrained Delaunay triangulation of that projection. Falls back
// to a fan if the outline has no area or is not simple there.

// A polygon's corner is flat when the sine of its turn is below this (the rounding of the
// projected coordinates is about 1e-16 of them); polygons of up to kMaxFlipPolygon corners are
// flipped to Delaunay after ear clipping (the flips cost O(n^3) per pass here).
constexpr double kFlatCorner = 1e-10;
constexpr std::size_t kMaxFlipPolygon = 64;

void triangulate(const std::vector<Vector3d>& pts, const std::vector<std::size_t>& poly,
                 std::vector<std::array<int, 3>>& out) {
  const std::size_t n = poly.size();
  if (n == 3) {
    out.push_back({static_cast<int>(poly[0]), static_cast<int>(poly[1]), static_cast<int>(poly[2])});
    return;
  }
  Vector3d normal = Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Vector3d &a = pts[poly[i]], &b = pts[poly[(i + 1) % n]];
    normal += Vector3d((a.y() - b.y()) * (a.z() + b.z()), (a.z() - b.z()) * (a.x() + b.x()),
                       (a.x() - b.x()) * (a.y() + b.y()));
  }
  const auto fan = [&] {
    for (std::size_t i = 1; i + 1 < n; ++i)
      out.push_back({static_cast<int>(poly[0]), static_cast<int>(poly[i]), static_cast<int>(poly[i + 1])});
  };
  if (!(normal.norm() > 0)) return fan();
  normal.normalize();
  const Vector3d e1 = normal.unitOrthogonal(), e2 = normal.cross(e1);
  std::vector<Eigen::Vector2d> p2(n);
  for (std::size_t i = 0; i < n; ++i) p2[i] = {pts[poly[i]].dot(e1), pts[poly[i]].dot(e2)};
  const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  // Whether corner b turns counterclockwise from a to c, clearly: a corner on the line of its
  // neighbours (a point in an edge, as CAD exports leave where a neighbour face has a vertex)
  // is flat to rounding, and clipping it would leave a triangle of no area and an edge over the
  // point. The tolerance is relative to the corner's edges.
  const auto turns = [&](std::size_t a, std::size_t b, std::size_t c) {
    return cross(p2[a], p2[b], p2[c]) > kFlatCorner * (p2[b] - p2[a]).norm() * (p2[c] - p2[b]).norm();
  };
  std::vector<std::size_t> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  std::vector<std::array<int, 3>> tris;
  while (idx.size() > 3) {
    bool clipped = false;
    for (std::size_t i = 0; i < idx.size() && !clipped; ++i) {
      const std::size_t a = idx[(i + idx.size() - 1) % idx.size()], b = idx[i], c = idx[(i + 1) % idx.size()];
      if (!turns(a, b, c)) continue;  // reflex or flat
      bool empty = true;
      for (std::size_t j : idx)
        if (j != a && j != b && j != c && cross(p2[a], p2[b], p2[j]) >= 0 && cross(p2[b], p2[c], p2[j]) >= 0 &&
            cross(p2[c], p2[a], p2[j]) >= 0)
          empty = false;
      if (!empty) continue;
      tris.push_back({static_cast<int>(a), static_cast<int>(b), static_cast<int>(c)});
      idx.erase(idx.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
    }
    if (!clipped) return fan();
  }
  tris.push_back({static_cast<int>(idx[0]), static_cast<int>(idx[1]), static_cast<int>(idx[2])});
  // Then Lawson's flips to the constrained Delaunay triangulation of the projected polygon (what
  // CGAL's triangulate_faces makes): a diagonal whose opposite corner lies in the other
  // triangle's circumcircle is flipped, if the two triangles make a convex quad. On a polygon
  // that is not planar (as Blender writes n-gons) the first ears found can fold it over its
  // neighbours: self-intersections that the Delaunay choice does not have.
  if (tris.size() > 1 && n <= kMaxFlipPolygon) {
    const auto incircle = [&](int a, int b, int c, int d) {  // > 0: d inside the circle of CCW (a, b, c)
      const Eigen::Vector2d A = p2[a] - p2[d], B = p2[b] - p2[d], C = p2[c] - p2[d];
      return (A.squaredNorm() * (B.x() * C.y() - B.y() * C.x()) - B.squaredNorm() * (A.x() * C.y() - A.y() * C.x()) +
              C.squaredNorm() * (A.x() * B.y() - A.y() * B.x()));
    };
    const auto ccw = [&](int a, int b, int c) {
      return turns(static_cast<std::size_t>(a), static_cast<std::size_t>(b), static_cast<std::size_t>(c));
    };
    for (std::size_t pass = 0, changed = 1; changed && pass < 4 * n; ++pass) {
      changed = 0;
      for (std::size_t t = 0; t < tris.size(); ++t)
        for (std::size_t e = 0; e < 3 && !changed; ++e) {
          const int u = tris[t][e], v = tris[t][(e + 1) % 3], w = tris[t][(e + 2) % 3];
          for (std::size_t r = 0; r < tris.size() && !changed; ++r) {
            if (r == t) continue;
            for (std::size_t f = 0; f < 3; ++f) {
              if (tris[r][f] != v || tris[r][(f + 1) % 3] != u) continue;
              const int x = tris[r][(f + 2) % 3];
              // Flip when x is clearly inside (u, v, w)'s circle (a relative margin keeps
              // cocircular corners from flipping forever) and the quad u, x, v, w is convex.
              const double scale = (p2[u] - p2[v]).squaredNorm() * (p2[w] - p2[x]).squaredNorm();
              if (incircle(u, v, w, x) > 1e-12 * scale && ccw(u, x, w) && ccw(x, v, w)) {
                tris[t] = {u, x, w};
                tris[r] = {x, v, w};
                changed = 1;
              }
              break;
            }
          }
        }
    }
  }
  for (const auto& t : tris)
    out.push_back({static_cast<int>(poly[t[0]]), static_cast<int>(poly[t[1]]), static_cast<int>(poly[t[2]])});
}

}  // namespace detail

namespace {

// The mesh without the points no face uses.
TriMesh compact(const TriMesh& m) {
  std::vector<int> index(m.vertices.size(), -1);
  TriMesh out;
  out.faces.reserve(m.faces.size());
  for (auto t : m.faces) {
    for (int& v : t) {
      int& i = index[static_cast<std::size_t>(v)];
      if (i < 0) {
        i = static_cast<int>(out.vertices.size());
        out.vertices.push_back(m.vertices[static_cast<std::size_t>(v)]);
      }
      v = i;
    }
    out.faces.push_back(t);
  }
  return out;
}

// The mesh being repaired: triangles over welded points, each with the polygon of the file it
// came from (-1 for faces a repair made).
struct Work {
  TriMesh mesh;
  std::vector<long> source;
};

struct Measures {
  std::size_t faces;
  double area, volume;
};
Measures measure(const TriMesh& m) { return {m.faces.size(), m.area(), m.volume()}; }
Measures measure(const Work& w) { return measure(w.mesh); }

MeshRepair make_repair(const std::string& name, const std::string& detail, const Measures& before,
                       const Measures& after) {
  MeshRepair r;
  r.name = name;
  r.detail = detail;
  r.faces_before = before.faces;
  r.faces_after = after.faces;
  r.area_before = before.area;
  r.area_after = after.area;
  r.volume_before = before.volume;
  r.volume_after = after.volume;
  return r;
}

class Pipeline {
 public:
  Pipeline(Soup soup, std::string name, const MeshLoadOptions& opt, MeshReport& rep)
      : soup_(std::move(soup)), name_(std::move(name)), opt_(opt), rep_(rep), t0_(std::chrono::steady_clock::now()) {}

  TriMesh run() {
    validate_soup();
    weld_and_build();
    analyse();
    if (weld_borders()) analyse();
    record_pieces();
    if (wrap()) analyse();
    if (drop_small_pieces()) analyse();
    if (fill()) analyse();
    if (opt_.check_intersections && intersections()) analyse();
    if (!opt_.check_intersections)
      rep_.warnings.push_back(
          "self-intersections and overlaps were not checked (the light check): pieces that overlap, or a surface "
          "that cuts through itself, are summed as they are and count twice where they overlap; check the mesh without "
          "the light check once (grft mesh check FILE) before trusting this body's force");
    findings();
    progress("findings: " + std::to_string(rep_.defects.size()));
    rep_.seconds = seconds();
    if (std::any_of(rep_.defects.begin(), rep_.defects.end(), [](const MeshDefect& d) { return d.blocking; })) {
      // The box of the mesh as read, and the unit hint: a refused millimetre file says so too.
      rep_.lo = rep_.hi = w_.mesh.vertices.front();
      for (const auto& v : w_.mesh.vertices) {
        rep_.lo = rep_.lo.cwiseMin(v);
        rep_.hi = rep_.hi.cwiseMax(v);
      }
      if (!opt_.unit_stated) {
        const std::string w = size_warning(rep_);
        if (!w.empty()) rep_.warnings.push_back(w);
      }
      std::string msg = name_ + ": refused:";
      for (const auto& d : rep_.defects)
        if (d.blocking) msg += "\n  " + d.kind + ": " + d.message + (d.fix.empty() ? "" : "; " + d.fix);
      throw MeshError(msg, rep_);
    }
    TriMesh body = finish();
    rep_.seconds = seconds();
    progress("done: " + std::to_string(body.faces.size()) + " faces");
    return body;
  }

 private:
  Soup soup_;
  std::string name_;
  MeshLoadOptions opt_;
  MeshReport& rep_;
  std::chrono::steady_clock::time_point t0_;
  Work w_;
  MeshTopology topo_;
  std::vector<int> read_piece_;  // per face of w_ (as built), its piece as read
  MeshTopology read_topo_;
  std::vector<long> read_source_;  // the faces' sources when the pieces as read were found

  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }
  void progress(const std::string& what) const {
    if (opt_.progress) std::cerr << "[" << seconds() << " s] " << name_ << ": " << what << std::endl;
  }
  bool merging() const { return opt_.merge_vertices > 0 || opt_.repair; }
  bool splitting() const { return opt_.split_non_manifold || opt_.repair; }

  long face_of(int f) const { return w_.source[static_cast<std::size_t>(f)]; }
  void locate(MeshDefect& d, const std::vector<int>& faces) const {
    for (int f : faces) {
      if (d.faces.size() >= kListed) break;
      const long src = face_of(f);
      if (src < 0 || std::find(d.faces.begin(), d.faces.end(), src) != d.faces.end()) continue;
      d.faces.push_back(src);
      d.lines.push_back(soup_.origin.empty() ? 0 : soup_.origin[static_cast<std::size_t>(src)]);
    }
    if (!faces.empty()) {
      const auto& t = w_.mesh.faces[static_cast<std::size_t>(faces.front())];
      d.at = (w_.mesh.vertices[t[0]] + w_.mesh.vertices[t[1]] + w_.mesh.vertices[t[2]]) / 3.0;
    }
  }
  // The piece as read of a face of the current mesh (faces a repair made: their neighbour's).
  int read_piece(int f) const {
    const long src = face_of(f);
    if (src < 0) return -1;
    const auto it = std::lower_bound(read_source_.begin(), read_source_.end(), src);
    if (it == read_source_.end() || *it != src) return -1;
    return read_topo_.piece_of_face[static_cast<std::size_t>(it - read_source_.begin())];
  }
  MeshRepair repair(const std::string& n, const std::string& detail, const Measures& before) const {
    return make_repair(n, detail, before, measure(w_));
  }

  void validate_soup() {
    require_positive(opt_.scale, "mesh scale");
    rep_.points_read = soup_.points.size();
    rep_.polygons_read = soup_.polygons();
    rep_.scale = opt_.scale;
    rep_.unit_stated = opt_.unit_stated;
    if (soup_.points.empty() || soup_.polygons() == 0)
      throw InputError(name_ + ": the mesh is empty (no points or no faces)");
    std::size_t bad = 0, first = 0;
    for (std::size_t i = 0; i < soup_.points.size(); ++i)
      if (!soup_.points[i].allFinite() && bad++ == 0) first = i;
    if (bad)
      throw InputError(name_ + ": " + std::to_string(bad) +
                       " points have non-finite (NaN or infinite) coordinates (the first: point " +
                       std::to_string(first + 1) + " of " + std::to_string(soup_.points.size()) + ")");
    for (std::size_t p = 0; p < soup_.polygons(); ++p)
      for (std::size_t k = soup_.start[p]; k < soup_.start[p + 1]; ++k)
        if (soup_.index[k] >= soup_.points.size())
          throw InputError(name_ + ": face " + std::to_string(p) + " refers to point " +
                           std::to_string(soup_.index[k]) + " of " + std::to_string(soup_.points.size()));
    for (std::size_t i = 0; i < soup_.points.size(); ++i) {
      Vector3d& p = soup_.points[i];
      p *= opt_.scale;
      if (p.cwiseAbs().maxCoeff() > kMaxCoordinate) {
        std::ostringstream m;
        m << name_ << ": point " << i + 1 << " of " << soup_.points.size() << " = " << point_text(p)
          << " m (after the scale " << opt_.scale << ") lies beyond " << kMaxCoordinate
          << " m: no body is that large; a corrupt vertex, or a unit error (--unit mm or --mesh-scale 1e-3 reads "
             "millimetres)";
        throw InputError(m.str());
      }
    }
    if (opt_.merge_vertices < 0 || !std::isfinite(opt_.merge_vertices) ||
        (opt_.merge_vertices > 0 && opt_.merge_vertices < kWeldRelative))
      throw InputError("--merge-vertices must be a fraction of the bounding box's diagonal of at least " +
                       format_double(kWeldRelative) + " (points nearer than that are welded anyway)");
    if (opt_.drop_small < 0 || opt_.drop_small >= 1 || !std::isfinite(opt_.drop_small))
      throw InputError("--drop-small must be a fraction of the total area in (0, 1)");
    if (!(opt_.wrap >= 0.0 && opt_.wrap < 1.0))
      throw InputError("--wrap must be a fraction of the box's diagonal in (0, 1) (the largest gap the wrap bridges)");
    if (opt_.fill_holes < 0 || !std::isfinite(opt_.fill_holes))
      throw InputError("--fill-holes must be a positive fraction of the piece's size");
    if (opt_.remesh_size < 0 || !std::isfinite(opt_.remesh_size))
      throw InputError("--remesh must be a positive edge length (m)");
    if (!(opt_.feature_angle_deg > 0 && opt_.feature_angle_deg < 180))
      throw InputError("--feature-angle must be in (0, 180) degrees");
    progress("read " + std::to_string(soup_.polygons()) + " polygons");
  }

  // Points at exactly the same place are one (STL repeats them per facet); polygons lose
  // repeated corners and are triangulated; triangles that repeat a corner or another triangle
  // are dropped.
  void weld_and_build() {
    const std::vector<std::size_t> same = cluster(soup_.points, 0.0);
    std::size_t welded = 0;
    for (std::size_t i = 0; i < same.size(); ++i) welded += same[i] != i;
    const std::size_t weld_entry = rep_.repairs.size();
    if (welded) {
      MeshRepair r;
      r.name = "weld";
      r.detail = std::to_string(welded) + " points at the place of another (repeated per face) made one";
      r.faces_before = r.faces_after = soup_.polygons();
      rep_.repairs.push_back(r);
    }
    // One point per place (an STL file's 3 per facet become about a sixth as many).
    std::vector<int> to(same.size(), -1);
    w_.mesh.vertices.reserve(same.size() - welded);
    for (std::size_t i = 0; i < same.size(); ++i)
      if (same[i] == i) {
        to[i] = static_cast<int>(w_.mesh.vertices.size());
        w_.mesh.vertices.push_back(soup_.points[i]);
      }
    std::vector<Vector3d>().swap(soup_.points);
    w_.mesh.faces.reserve(soup_.polygons());
    w_.source.reserve(soup_.polygons());
    std::vector<std::size_t> q;
    std::size_t degenerate = 0;
    for (std::size_t p = 0; p < soup_.polygons(); ++p) {
      q.clear();
      for (std::size_t k = soup_.start[p]; k < soup_.start[p + 1]; ++k) {
        const auto v = static_cast<std::size_t>(to[same[soup_.index[k]]]);
        if (q.empty() || q.back() != v) q.push_back(v);
      }
      while (q.size() > 1 && q.front() == q.back()) q.pop_back();
      if (q.size() < 3) {
        ++degenerate;
        continue;
      }
      const std::size_t before = w_.mesh.faces.size();
      detail::triangulate(w_.mesh.vertices, q, w_.mesh.faces);
      w_.source.insert(w_.source.end(), w_.mesh.faces.size() - before, static_cast<long>(p));
    }
    const std::size_t faces0 = w_.mesh.faces.size() + degenerate;  // triangles (a polygon with no area: one)
    const auto [repeated, duplicates] = clean_triangles();
    if (degenerate + repeated || duplicates) {
      MeshRepair r;
      r.name = "drop_degenerate";
      r.detail = std::to_string(degenerate + repeated) + " faces with a repeated corner and " +
                 std::to_string(duplicates) + " repeats of another face dropped (no area, or counted twice)";
      r.faces_before = faces0;
      r.faces_after = w_.mesh.faces.size();
      rep_.repairs.push_back(r);
    }
    if (w_.mesh.faces.empty()) throw InputError(name_ + ": no valid faces remain after removing degenerate polygons");
    if (welded) {  // welding moves nothing: the measures are the mesh's, before and after
      const Measures m = measure(w_);
      MeshRepair& r = rep_.repairs[weld_entry];
      r.area_before = r.area_after = m.area;
      r.volume_before = r.volume_after = m.volume;
    }
    progress("welded " + std::to_string(welded) + " points, " + std::to_string(w_.mesh.faces.size()) + " triangles");
  }

  // Drops triangles with a repeated corner, and repeats of another triangle (the same three
  // corners in any order). Returns how many of each.
  std::pair<std::size_t, std::size_t> clean_triangles() {
    struct Key {
      std::array<int, 3> v;
      std::size_t face;
    };
    std::vector<Key> keys;
    keys.reserve(w_.mesh.faces.size());
    std::vector<char> keep(w_.mesh.faces.size(), 1);
    std::size_t repeated = 0, duplicates = 0;
    for (std::size_t f = 0; f < w_.mesh.faces.size(); ++f) {
      auto t = w_.mesh.faces[f];
      if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) {
        keep[f] = 0;
        ++repeated;
        continue;
      }
      std::sort(t.begin(), t.end());
      keys.push_back({t, f});
    }
    std::sort(keys.begin(), keys.end(),
              [](const Key& a, const Key& b) { return a.v != b.v ? a.v < b.v : a.face < b.face; });
    for (std::size_t i = 1; i < keys.size(); ++i)
      if (keys[i].v == keys[i - 1].v) {
        keep[keys[i].face] = 0;
        ++duplicates;
      }
    if (repeated || duplicates) keep_faces(keep);
    return {repeated, duplicates};
  }

  // Points near each other on the borders of holes (elsewhere two points a hair apart change
  // nothing): a rounding apart (kWeldRelative of the box's diagonal) they are welded; nearer than
  // kNearDuplicateRelative they are reported, and merged on request. True if faces changed.
  bool weld_borders() {
    if (topo_.border_vertices.empty()) return false;
    const double diag = diagonal(w_.mesh.vertices);
    std::vector<Vector3d> pts;
    for (int v : topo_.border_vertices) pts.push_back(w_.mesh.vertices[static_cast<std::size_t>(v)]);
    const double near_tol = (opt_.merge_vertices > 0 ? opt_.merge_vertices : kNearDuplicateRelative) * diag;
    const std::vector<std::size_t> round = cluster(pts, kWeldRelative * diag), near = cluster(pts, near_tol);
    std::size_t n_round = 0, n_near = 0, first = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      n_round += round[i] != i;
      if (near[i] != i && n_near++ == 0) first = i;
    }
    const std::vector<std::size_t>& use = merging() ? near : round;
    std::vector<int> to(w_.mesh.vertices.size());
    std::iota(to.begin(), to.end(), 0);
    std::size_t merged = 0;
    for (std::size_t i = 0; i < pts.size(); ++i)
      if (use[i] != i) {
        to[static_cast<std::size_t>(topo_.border_vertices[i])] = topo_.border_vertices[use[i]];
        ++merged;
      }
    if (n_near > n_round && !merging()) {
      MeshDefect d;
      d.kind = "near_duplicates";
      d.count = n_near - n_round;
      d.at = pts[first];
      d.message = std::to_string(d.count) + " points on the borders of holes lie within " + format_double(near_tol) +
                  " m (" + format_double(kNearDuplicateRelative) +
                  " of the diagonal) of another without being one, first at " + point_text(pts[first]);
      d.fix = "--merge-vertices (or --repair) merges them";
      near_dups_ = true;
      rep_.defects.push_back(d);
    }
    if (!merged) return false;
    const Measures before = measure(w_);
    for (auto& t : w_.mesh.faces)
      for (int& v : t) v = to[static_cast<std::size_t>(v)];
    const auto [repeated, duplicates] = clean_triangles();
    const std::string what = merging() ? "merge_vertices" : "weld";
    rep_.repairs.push_back(repair(what,
                                  std::to_string(merged) + " points on the borders of holes within " +
                                      format_double(merging() ? near_tol : kWeldRelative * diag) +
                                      " m of another merged; " + std::to_string(repeated + duplicates) +
                                      " faces that collapsed dropped",
                                  before));
    return true;
  }
  bool near_dups_ = false;

  void analyse() {
    TopologyOptions to;
    to.pair_non_manifold = splitting();
    to.welded = true;
    topo_ = analyse_topology(w_.mesh, to);
    progress("topology: " + std::to_string(topo_.pieces.size()) + " pieces");
  }

  void record_pieces() {
    // The pieces as read are the mesh's connected components before any pairing.
    read_source_ = w_.source;
    TopologyOptions plain;
    plain.welded = true;
    read_topo_ = splitting() ? analyse_topology(w_.mesh, plain) : topo_;
    for (const auto& p : read_topo_.pieces) {
      PieceReport r;
      r.faces = p.faces;
      r.lo = p.lo;
      r.hi = p.hi;
      r.area = p.area;
      r.volume = p.volume;
      r.closed = p.closed();
      r.holes = p.holes.size();
      r.border_edges = p.border_edges;
      r.non_manifold_edges = p.non_manifold_edges;
      for (const auto& h : p.holes) r.largest_hole = std::max(r.largest_hole, h.size());
      r.role = p.depth > 0 ? (p.cavity() ? "cavity" : "inner_shell") : (p.closed() ? "body" : "open");
      rep_.pieces.push_back(r);
    }
    if (splitting() && topo_.paired_non_manifold_edges) {
      const Measures m = measure(w_);  // pairing moves nothing
      rep_.repairs.push_back(make_repair("split_non_manifold",
                                         std::to_string(topo_.paired_non_manifold_edges) +
                                             " edges with more than two faces: the faces around each paired by angle, "
                                             "each pair closing a solid",
                                         m, m));
    }
  }

  std::vector<std::vector<int>> faces_by_piece() const {
    std::vector<std::vector<int>> out(topo_.pieces.size());
    for (std::size_t f = 0; f < w_.mesh.faces.size(); ++f)
      if (topo_.piece_of_face[f] >= 0)
        out[static_cast<std::size_t>(topo_.piece_of_face[f])].push_back(static_cast<int>(f));
    return out;
  }
  void keep_faces(const std::vector<char>& keep) {
    Work n;
    n.mesh.vertices = w_.mesh.vertices;
    for (std::size_t f = 0; f < w_.mesh.faces.size(); ++f)
      if (keep[f]) {
        n.mesh.faces.push_back(w_.mesh.faces[f]);
        n.source.push_back(w_.source[f]);
      }
    w_ = std::move(n);
  }

  bool drop_small_pieces() {
    const double frac = opt_.drop_small > 0 ? opt_.drop_small : (opt_.repair ? kSmallPieceFraction : 0.0);
    if (frac <= 0 || topo_.pieces.size() < 2) return false;
    std::vector<char> keep(w_.mesh.faces.size(), 1);
    std::size_t dropped = 0;
    for (std::size_t f = 0; f < w_.mesh.faces.size(); ++f) {
      const int p = topo_.piece_of_face[f];
      if (p < 0) continue;
      const MeshPiece& piece = topo_.pieces[static_cast<std::size_t>(p)];
      // --repair alone drops only small pieces that cannot be a body (open ones).
      if (piece.area < frac * topo_.total_area && (opt_.drop_small > 0 || !piece.closed())) keep[f] = 0;
    }
    for (std::size_t p = 0; p < topo_.pieces.size(); ++p) {
      const MeshPiece& piece = topo_.pieces[p];
      if (piece.area < frac * topo_.total_area && (opt_.drop_small > 0 || !piece.closed())) ++dropped;
    }
    if (!dropped) return false;
    const Measures before = measure(w_);
    keep_faces(keep);
    rep_.repairs.push_back(
        repair("drop_small",
               std::to_string(dropped) + " pieces with less than " + format_double(frac) + " of the total area dropped",
               before));
    for (std::size_t p = 0; p < read_topo_.pieces.size(); ++p)
      if (read_topo_.pieces[p].area < frac * read_topo_.total_area &&
          (opt_.drop_small > 0 || !read_topo_.pieces[p].closed()))
        rep_.pieces[p].role = "dropped";
    return true;
  }

  // The last resort (--wrap): whatever the pieces as read, the surface becomes CGAL's 3D alpha
  // wrap around them, closed, two-manifold and intersection-free, strictly outside the input by
  // the offset. Its faces are all new (source -1).
  bool wrap() {
    if (opt_.wrap <= 0) return false;
    Eigen::Vector3d lo = w_.mesh.vertices.front(), hi = lo;
    for (const auto& v : w_.mesh.vertices) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    const double diag = (hi - lo).norm(), alpha = opt_.wrap * diag, offset = alpha / kWrapOffsetRatio;
    progress("alpha wrap: alpha " + format_double(alpha) + " m, offset " + format_double(offset) + " m");
    const Measures before = measure(w_);
    Work n;
    n.mesh = detail::alpha_wrap(w_.mesh, alpha, offset, true);
    n.source.assign(n.mesh.faces.size(), -1);
    w_ = std::move(n);
    std::ostringstream d;
    d << "the surface replaced by CGAL's 3D alpha wrap (alpha " << alpha << " m = " << opt_.wrap
      << " of the box's diagonal, the largest gap it bridges; offset " << offset
      << " m outside the input): closed, two-manifold, without self-intersections";
    rep_.repairs.push_back(repair("wrap", d.str(), before));
    return true;
  }

  // How far the patches a fill added (the faces from `first` on, each hole's patch a connected
  // set) bulge: the largest over the patches of their area over the area of their flat span
  // (the length of the patch's vector area, which depends on the hole's loop alone), less one.
  static double patch_bulge(const TriMesh& m, std::size_t first) {
    std::vector<int> root(m.vertices.size());
    std::iota(root.begin(), root.end(), 0);
    const std::function<int(int)> find = [&](int v) { return root[v] == v ? v : root[v] = find(root[v]); };
    for (std::size_t f = first; f < m.faces.size(); ++f)
      for (int k = 1; k < 3; ++k) root[find(m.faces[f][k])] = find(m.faces[f][0]);
    std::map<int, std::pair<double, Eigen::Vector3d>> patch;  // root -> (area, vector area)
    for (std::size_t f = first; f < m.faces.size(); ++f) {
      const auto& t = m.faces[f];
      const Eigen::Vector3d a = 0.5 * (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
      auto& e = patch.emplace(find(t[0]), std::make_pair(0.0, Eigen::Vector3d::Zero().eval())).first->second;
      e.first += a.norm();
      e.second += a;
    }
    double worst = 0.0;
    for (const auto& [r, e] : patch)
      if (e.second.norm() > 0.0) worst = std::max(worst, e.first / e.second.norm() - 1.0);
    return worst;
  }

  bool fill() {
    if (opt_.fill_holes <= 0) return false;
    const auto by_piece = faces_by_piece();
    std::size_t filled = 0, left = 0;
    double bulging = 0.0;
    const Measures before = measure(w_);
    Work n;
    n.mesh.vertices = w_.mesh.vertices;
    for (std::size_t p = 0; p < topo_.pieces.size(); ++p) {
      const MeshPiece& piece = topo_.pieces[p];
      const bool fillable = !piece.holes.empty() && !piece.non_manifold_edges && !piece.inconsistent_edges;
      if (!fillable) {
        for (int f : by_piece[p]) {
          n.mesh.faces.push_back(w_.mesh.faces[static_cast<std::size_t>(f)]);
          n.source.push_back(w_.source[static_cast<std::size_t>(f)]);
        }
        continue;
      }
      TriMesh part;
      part.vertices = w_.mesh.vertices;
      for (int f : by_piece[p]) {
        auto t = w_.mesh.faces[static_cast<std::size_t>(f)];
        if (topo_.flip[static_cast<std::size_t>(f)]) std::swap(t[1], t[2]);
        part.faces.push_back(t);
      }
      std::size_t fi = 0, le = 0;
      const std::size_t kept = by_piece[p].size();
      const TriMesh done = detail::fill_holes(compact(part), opt_.fill_holes * piece.size(), fi, le);
      filled += fi;
      left += le;
      bulging = std::max(bulging, patch_bulge(done, kept));
      // The filled piece's points are appended; its original faces keep their source where
      // they are unchanged (CGAL keeps them first, in order).
      const int off = static_cast<int>(n.mesh.vertices.size());
      n.mesh.vertices.insert(n.mesh.vertices.end(), done.vertices.begin(), done.vertices.end());
      for (std::size_t k = 0; k < done.faces.size(); ++k) {
        const auto& t = done.faces[k];
        n.mesh.faces.push_back({t[0] + off, t[1] + off, t[2] + off});
        n.source.push_back(k < by_piece[p].size() ? w_.source[static_cast<std::size_t>(by_piece[p][k])] : -1);
      }
    }
    if (!filled) return false;
    w_ = std::move(n);
    resort();
    rep_.repairs.push_back(repair("fill_holes",
                                  std::to_string(filled) + " holes up to " + format_double(opt_.fill_holes) +
                                      " of their piece's size filled (CGAL: triangulated, refined, faired); " +
                                      std::to_string(left) + " larger ones left",
                                  before));
    // A fill should span its hole as the surface around it does: on a flat hole flat, on a
    // curved body's missing cap about as much more than flat as the cap (a 1.7% cap of a sphere:
    // 1%). More than kFillBulgeWarning means the fairing bulged the patch.
    if (bulging > kFillBulgeWarning) {
      std::ostringstream w;
      w << "--fill-holes: a patch's area is " << 100 * bulging << "% above its hole's flat span (more than "
        << 100 * kFillBulgeWarning << "%: the fairing bulged it); the volume changed by "
        << 100 * (rep_.repairs.back().volume_after / rep_.repairs.back().volume_before - 1.0)
        << "%. If the hole is flat, the body is now wrong there: close it in a mesh editor, or --wrap";
      rep_.warnings.push_back(w.str());
    }
    return true;
  }
  // Keep faces sorted by source (new faces, -1, first) for read_piece's lookup.
  void resort() {
    std::vector<std::size_t> order(w_.mesh.faces.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return w_.source[a] < w_.source[b]; });
    Work n;
    n.mesh.vertices = w_.mesh.vertices;
    for (std::size_t i : order) {
      n.mesh.faces.push_back(w_.mesh.faces[i]);
      n.source.push_back(w_.source[i]);
    }
    // Points the repairs duplicated at the same place become one again.
    const std::vector<std::size_t> rep = cluster(n.mesh.vertices, 0.0);
    for (auto& t : n.mesh.faces)
      for (int& v : t) v = static_cast<int>(rep[static_cast<std::size_t>(v)]);
    w_ = std::move(n);
  }

  // Self-intersections within a piece, and pieces that overlap; --union merges closed ones.
  bool intersections() {
    rep_.intersections_checked = true;
    std::vector<int> faces;
    for (std::size_t f = 0; f < w_.mesh.faces.size(); ++f) {
      const int p = topo_.piece_of_face[f];
      if (p >= 0 && topo_.pieces[static_cast<std::size_t>(p)].depth == 0) faces.push_back(static_cast<int>(f));
    }
    std::size_t count = 0;
    const auto pairs = detail::intersecting_faces(w_.mesh, faces, 100000, count);
    progress("intersection test: " + std::to_string(count) + " pairs of faces");
    if (pairs.empty()) return false;
    std::map<int, std::vector<int>> self;                     // piece -> faces
    std::map<std::pair<int, int>, std::vector<int>> overlap;  // pieces -> faces
    for (const auto& [f, g] : pairs) {
      const int p = topo_.piece_of_face[static_cast<std::size_t>(f)],
                q = topo_.piece_of_face[static_cast<std::size_t>(g)];
      if (p == q) {
        auto& v = self[p];
        if (v.size() < 2 * kListed) v.insert(v.end(), {f, g});
      } else {
        auto& v = overlap[{std::min(p, q), std::max(p, q)}];
        if (v.size() < 2 * kListed) v.insert(v.end(), {f, g});
      }
    }
    for (const auto& [p, fs] : self) {
      MeshDefect d;
      d.kind = "self_intersection";
      d.piece = read_piece(fs.front());
      d.blocking = true;
      std::size_t n = 0;
      for (const auto& pr : pairs) n += topo_.piece_of_face[static_cast<std::size_t>(pr.first)] == p &&
                                         topo_.piece_of_face[static_cast<std::size_t>(pr.second)] == p;
      d.count = n;
      locate(d, fs);
      d.message = "piece " + std::to_string(d.piece) + " intersects itself (" + std::to_string(n) +
                  " pairs of faces), at " + point_text(d.at);
      d.fix = topo_.pieces[static_cast<std::size_t>(p)].area < kSmallPieceFraction * topo_.total_area
                  ? "the piece is small: --drop-small removes it"
                  : "--wrap (the last resort: a closed body wrapped around it, docs/meshes.md), or repair it in a mesh "
                    "editor";
      rep_.defects.push_back(d);
    }
    if (overlap.empty()) return false;
    bool all_closed = true;
    for (const auto& [pq, fs] : overlap)
      all_closed = all_closed && topo_.pieces[static_cast<std::size_t>(pq.first)].closed() &&
                   topo_.pieces[static_cast<std::size_t>(pq.second)].closed();
    if (!opt_.union_overlaps || !all_closed || !self.empty()) {
      for (const auto& [pq, fs] : overlap) {
        MeshDefect d;
        d.kind = "overlap";
        d.piece = read_piece(fs.front());
        d.other = read_piece(fs[1]);
        d.blocking = true;
        std::size_t n = 0;
        for (const auto& pr : pairs) {
          const int a = topo_.piece_of_face[static_cast<std::size_t>(pr.first)],
                    b = topo_.piece_of_face[static_cast<std::size_t>(pr.second)];
          n += std::minmax(a, b) == std::minmax(pq.first, pq.second);
        }
        d.count = n;
        locate(d, fs);
        const auto name = [](int piece) {
          return piece < 0 ? std::string("a piece the repairs made") : "piece " + std::to_string(piece);
        };
        d.message = (d.piece == d.other && d.piece >= 0 ? "two parts of piece " + std::to_string(d.piece) +
                                                              " (split at its "
                                                              "non-manifold edges)"
                                                        : name(d.piece) + " and " + name(d.other)) +
                    " overlap (" + std::to_string(n) + " pairs of faces cross; each piece is clean on its own), at " +
                    point_text(d.at) + ": the faces inside the other would feel the medium";
        const bool closed = topo_.pieces[static_cast<std::size_t>(pq.first)].closed() &&
                            topo_.pieces[static_cast<std::size_t>(pq.second)].closed();
        d.fix = closed ? "--union merges them into one body (or --wrap wraps one body around them)"
                       : "--wrap wraps one body around them (--union needs both pieces closed)";
        rep_.defects.push_back(d);
      }
      return false;
    }
    // Union, piece group by piece group.
    const Measures before = measure(w_);
    std::vector<int> group(topo_.pieces.size());
    std::iota(group.begin(), group.end(), 0);
    const auto find = [&](int x) {
      while (group[static_cast<std::size_t>(x)] != x) x = group[static_cast<std::size_t>(x)];
      return x;
    };
    for (const auto& [pq, fs] : overlap) {
      const int a = find(pq.first), b = find(pq.second);
      if (a != b) group[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
    }
    const auto by_piece = faces_by_piece();
    const auto part = [&](std::size_t p) {
      TriMesh m;
      m.vertices = w_.mesh.vertices;
      for (int f : by_piece[p]) {
        auto t = w_.mesh.faces[static_cast<std::size_t>(f)];
        if (topo_.flip[static_cast<std::size_t>(f)]) std::swap(t[1], t[2]);
        m.faces.push_back(t);
      }
      return compact(m);
    };
    Work n;
    n.mesh.vertices = w_.mesh.vertices;
    std::map<int, TriMesh> united;
    std::size_t merged = 0;
    for (std::size_t p = 0; p < topo_.pieces.size(); ++p) {
      const int g = find(static_cast<int>(p));
      const bool grouped = std::any_of(overlap.begin(), overlap.end(), [&](const auto& kv) {
        return find(kv.first.first) == g;
      });
      if (!grouped) {
        for (int f : by_piece[p]) {
          n.mesh.faces.push_back(w_.mesh.faces[static_cast<std::size_t>(f)]);
          n.source.push_back(w_.source[static_cast<std::size_t>(f)]);
        }
        continue;
      }
      auto it = united.find(g);
      if (it == united.end()) united.emplace(g, part(p));
      else {
        it->second = detail::unite(it->second, part(p));
        ++merged;
      }
    }
    for (const auto& [g, m] : united) {
      const int off = static_cast<int>(n.mesh.vertices.size());
      n.mesh.vertices.insert(n.mesh.vertices.end(), m.vertices.begin(), m.vertices.end());
      for (const auto& t : m.faces) {
        n.mesh.faces.push_back({t[0] + off, t[1] + off, t[2] + off});
        n.source.push_back(-1);
      }
    }
    w_ = std::move(n);
    resort();
    rep_.repairs.push_back(repair("union",
                                  std::to_string(merged + united.size()) + " overlapping closed pieces united into " +
                                      std::to_string(united.size()) + " (CGAL corefinement)",
                                  before));
    return true;
  }

  // What remains: each outer piece must be closed and orientable (or open, in open-surface
  // mode); inner shells and cavities are left out; windings are made to agree and point out.
  void findings() {
    const auto by_piece = faces_by_piece();
    for (std::size_t p = 0; p < topo_.pieces.size(); ++p) {
      const MeshPiece& piece = topo_.pieces[p];
      const int rp = by_piece[p].empty() ? -1 : read_piece(by_piece[p].front());
      const auto defect = [&](const std::string& kind, bool blocking, const std::vector<int>& at) {
        MeshDefect d;
        d.kind = kind;
        d.piece = rp;
        d.blocking = blocking;
        locate(d, at.empty() ? by_piece[p] : at);
        return d;
      };
      if (piece.depth > 0) {
        MeshDefect d = defect(piece.cavity() ? "cavity" : "inner_shell", false, {});
        d.other = by_piece[static_cast<std::size_t>(piece.enclosed_by)].empty()
                      ? -1
                      : read_piece(by_piece[static_cast<std::size_t>(piece.enclosed_by)].front());
        d.count = piece.faces;
        d.message =
            std::string(piece.cavity() ? "a cavity" : "a piece") + " (" + std::to_string(piece.faces) +
            " faces) inside " +
            (d.other < 0 ? std::string("another piece (one the repairs made)") : "piece " + std::to_string(d.other)) +
            ": it never touches the medium and is left out of the body";
        rep_.defects.push_back(d);
        if (rp >= 0) rep_.pieces[static_cast<std::size_t>(rp)].role = piece.cavity() ? "cavity" : "inner_shell";
        continue;
      }
      if (piece.non_manifold_edges) {
        std::vector<int> at;
        for (const auto& e : topo_.non_manifold_edges)
          if (topo_.piece_of_face[static_cast<std::size_t>(e.face)] == static_cast<int>(p)) at.push_back(e.face);
        MeshDefect d = defect("non_manifold_edge", true, at);
        d.count = piece.non_manifold_edges;
        d.message = "piece " + std::to_string(rp) + ": " + std::to_string(piece.non_manifold_edges) +
                    " edges are shared by more than two faces (solids touching along an edge, or a fin), first at " +
                    point_text(d.at);
        d.fix =
            splitting()
                ? "the faces around these edges do not pair into closed solids (a fin, or a sheet through a solid): "
                  "--wrap wraps one body around them, or remove the extra faces in a mesh editor"
                : "--split-non-manifold (or --repair) pairs the faces around each such edge, or --wrap wraps one body "
                  "around them";
        rep_.defects.push_back(d);
      }
      if (piece.inconsistent_edges) {
        MeshDefect d = defect("non_orientable", true, {});
        d.count = piece.inconsistent_edges;
        d.message = "piece " + std::to_string(rp) + " cannot be wound consistently (a Moebius-like surface)";
        rep_.defects.push_back(d);
      }
      if (!piece.holes.empty()) {
        const BorderLoop* big = &piece.holes.front();
        for (const auto& h : piece.holes)
          if (h.size() > big->size()) big = &h;
        MeshDefect d = defect("open", !opt_.open_surface, {big->face});
        d.count = piece.holes.size();
        std::ostringstream m;
        m << "piece " << rp << " is open: " << piece.holes.size() << (piece.holes.size() == 1 ? " hole" : " holes")
          << " (" << piece.border_edges << (piece.border_edges == 1 ? " border edge" : " border edges")
          << "); the largest has " << big->edges << (big->edges == 1 ? " edge" : " edges") << " and is " << big->size()
          << " m across (" << big->size() / std::max(piece.size(), 1e-300) << " of the piece), at "
          << point_text(big->lo) << " to " << point_text(big->hi);
        d.message = m.str();
        std::vector<std::string> helps;
        if (near_dups_) helps.emplace_back("--merge-vertices (near-duplicate points may be the seams)");
        if (piece.area < kSmallPieceFraction * topo_.total_area)
          helps.emplace_back("--drop-small (the piece is small)");
        const double fraction = std::ceil(100 * big->size() / std::max(piece.size(), 1e-300)) / 100;
        if (fraction <= 0.5)
          helps.emplace_back("--fill-holes " + format_double(fraction) +
                             " (fills holes up to that fraction of the piece)");
        helps.emplace_back("--open-surface (use it open, flagged)");
        helps.emplace_back("--wrap (a closed body wrapped around it)");
        d.fix = "";
        for (std::size_t i = 0; i < helps.size(); ++i) d.fix += (i ? ", or " : "") + helps[i];
        d.fix += " would help";
        rep_.defects.push_back(d);
      }
    }
    if (!topo_.zero_area_faces.empty()) {
      MeshDefect d;
      d.kind = "degenerate";
      d.count = topo_.zero_area_faces.size();
      locate(d, topo_.zero_area_faces);
      d.message = std::to_string(d.count) + " faces of zero area (they carry no force)";
      rep_.defects.push_back(d);
    }
  }

  TriMesh finish() {
    // Windings: agree within each piece and point out of each closed outer piece.
    std::size_t agreed = 0, outward = 0;
    for (const auto& piece : topo_.pieces) {
      if (piece.depth > 0) continue;
      agreed += std::min(piece.faces_flipped, piece.faces - piece.faces_flipped);
      if (piece.closed() && piece.volume < 0) ++outward;
    }
    std::vector<int> open_flipped;
    if (opt_.open_surface) open_flipped = orient_open_pieces(w_.mesh, topo_);
    const Measures before = measure(w_);
    const bool inner =
        std::any_of(topo_.pieces.begin(), topo_.pieces.end(), [](const MeshPiece& p) { return p.depth > 0; });
    TriMesh body = outer_body(w_.mesh, topo_);
    const Measures after_orient = measure(body);
    const auto record = [&](const std::string& n, const std::string& detail) {
      rep_.repairs.push_back(make_repair(n, detail, before, after_orient));
    };
    if (agreed) record("orient", std::to_string(agreed) + " faces wound against their neighbours turned to agree");
    if (outward) record("outward", std::to_string(outward) + " closed pieces wound inward reversed");
    if (!open_flipped.empty())
      record("orient_open", std::to_string(open_flipped.size()) + " open pieces reversed to face out (winding number)");
    if (inner) record("drop_inner", "inner shells and cavities left out of the body");
    for (const auto& p : topo_.pieces) rep_.open_surface = rep_.open_surface || (p.depth == 0 && !p.closed());
    if (rep_.open_surface)
      rep_.warnings.push_back(
          "the body is open (open-surface mode): its faces are oriented by the winding number, the medium's "
          "reach through the holes is not modelled, and every result is flagged");
    TriMesh out = compact(body);
    if (opt_.remesh_size > 0) {
      if (rep_.open_surface) throw InputError(name_ + ": --remesh needs a closed body (not open-surface mode)");
      const Measures m0 = measure(out);
      const double a0 = m0.area;
      std::size_t features = 0;
      out = detail::remesh(out, opt_.remesh_size, opt_.remesh_iterations, opt_.feature_angle_deg, features);
      const MeshRepair r = make_repair("remesh",
                                       "isotropic, target edge " + format_double(opt_.remesh_size) + " m, " +
                                           std::to_string(features) + " edges sharper than " +
                                           format_double(opt_.feature_angle_deg) + " deg kept",
                                       m0, measure(out));
      rep_.repairs.push_back(r);
      if (std::abs(r.area_after - a0) > kRemeshAreaWarning * a0)
      {
        std::ostringstream m;
        m.precision(2);
        m << "remeshing changed the area by " << 100 * (r.area_after - a0) / a0 << "% (more than "
          << 100 * kRemeshAreaWarning
          << "%): the target edge is coarse for the body's detail; a smaller --remesh, or a smaller --feature-angle "
             "(more edges kept), changes it less";
        rep_.warnings.push_back(m.str());
      }
    }
    rep_.vertices = out.vertices.size();
    rep_.faces = out.faces.size();
    rep_.area = out.area();
    rep_.volume = out.volume();
    rep_.lo = rep_.hi = out.vertices.front();
    for (const auto& v : out.vertices) {
      rep_.lo = rep_.lo.cwiseMin(v);
      rep_.hi = rep_.hi.cwiseMax(v);
    }
    rep_.accepted = true;
    if (!opt_.unit_stated) {
      const std::string w = size_warning(rep_);
      if (!w.empty()) rep_.warnings.push_back(w);
    }
    return out;
  }
};

}  // namespace

namespace {
// The pipeline on a soup; the report goes to `report` whether the mesh is accepted or refused.
TriMesh run_pipeline(Soup soup, const std::string& name, const MeshLoadOptions& opt, MeshReport& rep,
                     MeshReport* report) {
  try {
    TriMesh out = Pipeline(std::move(soup), name, opt, rep).run();
    if (report) *report = rep;
    return out;
  } catch (const MeshError& e) {
    if (report) *report = e.report();
    throw;
  }
}
}  // namespace

TriMesh load_mesh(const std::string& path, const MeshLoadOptions& opt, MeshReport* report) {
  MeshReport rep;
  rep.file = path;
  rep.format = detail::extension(path);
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
  Soup soup;
  if (rep.format == "off") detail::read_off(path, soup);
  else if (rep.format == "obj") detail::read_obj(path, soup);
  else if (rep.format == "stl") detail::read_stl(path, soup);
  else detail::read_ply(path, soup);
  return run_pipeline(std::move(soup), path, opt, rep, report);
}

TriMesh check_mesh(const TriMesh& in, const std::string& name, const MeshLoadOptions& opt, MeshReport* report) {
  MeshReport rep;
  rep.file = name;
  rep.format = "memory";
  Soup soup;
  soup.points = in.vertices;
  for (const auto& f : in.faces) {
    for (int i : f)
      if (i < 0) throw InputError(name + ": a face refers to a negative vertex index");
    const std::size_t tri[3] = {static_cast<std::size_t>(f[0]), static_cast<std::size_t>(f[1]),
                                static_cast<std::size_t>(f[2])};
    soup.add(tri, tri + 3, 0);
  }
  return run_pipeline(std::move(soup), name, opt, rep, report);
}

}  // namespace grft::mesh
