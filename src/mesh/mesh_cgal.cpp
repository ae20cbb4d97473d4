// The only translation unit that includes CGAL's polygon-mesh processing (mesh_internal.hpp).
#include "mesh_internal.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/alpha_wrap_3.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/detect_features.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <iterator>
#include <limits>
#include <mutex>

#include "grft/error.hpp"

namespace grft::mesh::detail {

namespace PMP = CGAL::Polygon_mesh_processing;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;

namespace {

Point point(const Eigen::Vector3d& v) { return Point(v.x(), v.y(), v.z()); }

// A TriMesh as a Surface_mesh. Non-manifold vertices (two pieces touching at a point) are
// duplicated by CGAL's soup orientation first; the winding given is kept where consistent.
Mesh to_mesh(const TriMesh& m) {
  std::vector<Point> pts;
  pts.reserve(m.vertices.size());
  for (const auto& v : m.vertices) pts.push_back(point(v));
  std::vector<std::vector<std::size_t>> polys;
  polys.reserve(m.faces.size());
  for (const auto& f : m.faces)
    polys.push_back({static_cast<std::size_t>(f[0]), static_cast<std::size_t>(f[1]), static_cast<std::size_t>(f[2])});
  PMP::orient_polygon_soup(pts, polys);
  Mesh out;
  PMP::polygon_soup_to_polygon_mesh(pts, polys, out);
  return out;
}

TriMesh to_trimesh(const Mesh& m) {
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
    for (auto v : CGAL::vertices_around_face(m.halfedge(f), m)) {
      if (k == 3) throw NumericalError("grft::mesh: CGAL returned a face that is not a triangle");
      t[k++] = index[v.idx()];
    }
    out.faces.push_back(t);
  }
  return out;
}

}  // namespace

void read_ply(const std::string& path, Soup& soup) {
  check_ply_counts(path);
  std::vector<Point> pts;
  std::vector<std::vector<std::size_t>> polys;
  bool ok = false;
  try {
    ok = CGAL::IO::read_polygon_soup(path, pts, polys, CGAL::parameters::verbose(false));
  } catch (const std::exception& e) {
    throw InputError(path + ": not a valid ply file (" + e.what() + ")");
  }
  if (!ok) throw InputError(path + ": not a valid ply file (CGAL's PLY reader stopped; grft reads ASCII and binary PLY "
                                   "with a vertex element x, y, z and a face element of index lists)");
  for (const auto& p : pts) soup.points.emplace_back(p.x(), p.y(), p.z());
  for (std::size_t i = 0; i < polys.size(); ++i)
    soup.add(polys[i].data(), polys[i].data() + polys[i].size(), static_cast<long>(i + 1));
}

namespace {

// Whether faces f and g of m (real triangles) meet beyond a vertex or an edge they share: exact
// predicates, with filtered orientation tests first for the common cases.
bool meet(const std::vector<Point>& pts, const TriMesh& m, int f, int g) {
  const auto &s = m.faces[static_cast<std::size_t>(f)], &t = m.faces[static_cast<std::size_t>(g)];
  int shared = 0, si = -1, ti = -1;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (s[i] == t[j]) {
        ++shared;
        si = i;
        ti = j;
      }
  if (shared >= 3) return true;  // the same triangle twice
  if (shared == 2) {
    // Sharing an edge: they overlap only if folded onto each other (coplanar, same side).
    int s3 = -1, t3 = -1;
    for (int i = 0; i < 3; ++i) {
      if (s[i] != t[0] && s[i] != t[1] && s[i] != t[2]) s3 = s[i];
      if (t[i] != s[0] && t[i] != s[1] && t[i] != s[2]) t3 = t[i];
    }
    int e0 = -1, e1 = -1;
    for (int i = 0; i < 3; ++i)
      if (s[i] != s3) (e0 < 0 ? e0 : e1) = s[i];
    return CGAL::coplanar(pts[e0], pts[e1], pts[s3], pts[t3]) &&
           CGAL::coplanar_orientation(pts[e0], pts[e1], pts[s3], pts[t3]) == CGAL::POSITIVE;
  }
  if (shared == 1) {
    // Sharing a vertex: they intersect if the edge opposite it in one meets the other. An
    // edge whose ends lie strictly on one side of the other's plane cannot (one filtered
    // orientation each).
    const Point &s1 = pts[s[(si + 1) % 3]], &s2 = pts[s[(si + 2) % 3]], &t1 = pts[t[(ti + 1) % 3]],
                &t2 = pts[t[(ti + 2) % 3]];
    const Point& w = pts[s[si]];
    const CGAL::Orientation a1 = CGAL::orientation(w, s1, s2, t1), a2 = CGAL::orientation(w, s1, s2, t2);
    const CGAL::Orientation b1 = CGAL::orientation(w, t1, t2, s1), b2 = CGAL::orientation(w, t1, t2, s2);
    const bool t_clear = a1 == a2 && a1 != CGAL::COPLANAR, s_clear = b1 == b2 && b1 != CGAL::COPLANAR;
    if (t_clear && s_clear) return false;
    const K::Triangle_3 ts(pts[s[0]], pts[s[1]], pts[s[2]]), tt(pts[t[0]], pts[t[1]], pts[t[2]]);
    return (!t_clear && CGAL::do_intersect(ts, K::Segment_3(t1, t2))) ||
           (!s_clear && CGAL::do_intersect(tt, K::Segment_3(s1, s2)));
  }
  // Disjoint corners: no intersection if one lies wholly on one side of the other's plane.
  const auto side = [&](const std::array<int, 3>& p, const std::array<int, 3>& q) {
    const CGAL::Orientation o0 = CGAL::orientation(pts[p[0]], pts[p[1]], pts[p[2]], pts[q[0]]);
    return o0 != CGAL::COPLANAR && CGAL::orientation(pts[p[0]], pts[p[1]], pts[p[2]], pts[q[1]]) == o0 &&
           CGAL::orientation(pts[p[0]], pts[p[1]], pts[p[2]], pts[q[2]]) == o0;
  };
  return !side(s, t) && !side(t, s) &&
         CGAL::do_intersect(K::Triangle_3(pts[s[0]], pts[s[1]], pts[s[2]]),
                            K::Triangle_3(pts[t[0]], pts[t[1]], pts[t[2]]));
}

std::vector<Point> points(const TriMesh& m) {
  std::vector<Point> pts;
  pts.reserve(m.vertices.size());
  for (const auto& v : m.vertices) pts.push_back(point(v));
  return pts;
}

// The faces of `faces` (all when empty) that are real triangles: a face with no area carries
// no force, and CGAL's triangle tests need a real triangle.
std::vector<int> real_triangles(const std::vector<Point>& pts, const TriMesh& m, const std::vector<int>& faces) {
  std::vector<int> out;
  const auto add = [&](int f) {
    const auto& t = m.faces[static_cast<std::size_t>(f)];
    if (!CGAL::collinear(pts[t[0]], pts[t[1]], pts[t[2]])) out.push_back(f);
  };
  if (faces.empty())
    for (int f = 0; f < static_cast<int>(m.faces.size()); ++f) add(f);
  else
    for (int f : faces) add(f);
  return out;
}

}  // namespace

std::vector<std::pair<int, int>> intersecting_faces(const TriMesh& m, const std::vector<int>& faces, std::size_t limit,
                                                    std::size_t& count) {
  const std::vector<Point> pts = points(m);
  // The `limit` smallest pairs found, as a max-heap, whatever order the threads find them in.
  std::vector<std::pair<int, int>> out;
  std::mutex lock;
  count = 0;
  visit_face_pairs(m, real_triangles(pts, m, faces), [&](int f, int g) {
    if (!meet(pts, m, f, g)) return;
    const std::pair<int, int> p(f, g);
    const std::lock_guard<std::mutex> hold(lock);
    ++count;
    if (out.size() < limit) {
      out.push_back(p);
      std::push_heap(out.begin(), out.end());
    } else if (limit > 0 && p < out.front()) {
      std::pop_heap(out.begin(), out.end());
      out.back() = p;
      std::push_heap(out.begin(), out.end());
    }
  });
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::pair<int, int>> intersecting_faces_by_all_pairs(const TriMesh& m, const std::vector<int>& faces) {
  const std::vector<Point> pts = points(m);
  const std::vector<int> real = real_triangles(pts, m, faces);
  std::vector<CGAL::Bbox_3> box;
  box.reserve(real.size());
  for (int f : real) {
    const auto& t = m.faces[static_cast<std::size_t>(f)];
    box.push_back(pts[t[0]].bbox() + pts[t[1]].bbox() + pts[t[2]].bbox());
  }
  std::vector<std::pair<int, int>> out;
  for (std::size_t i = 0; i < real.size(); ++i)
    for (std::size_t j = i + 1; j < real.size(); ++j)
      if (CGAL::do_overlap(box[i], box[j]) && meet(pts, m, real[i], real[j]))
        out.emplace_back(std::min(real[i], real[j]), std::max(real[i], real[j]));
  std::sort(out.begin(), out.end());
  return out;
}

TriMesh fill_holes(const TriMesh& piece, double max_size, std::size_t& filled, std::size_t& left) {
  Mesh m = to_mesh(piece);
  filled = left = 0;
  std::vector<Mesh::Halfedge_index> starts;
  std::vector<char> seen(m.number_of_halfedges(), 0);
  for (auto h : m.halfedges()) {
    if (!m.is_border(h) || seen[h.idx()]) continue;
    for (auto g : CGAL::halfedges_around_face(h, m)) seen[g.idx()] = 1;
    starts.push_back(h);
  }
  for (auto h : starts) {
    CGAL::Bbox_3 box;
    for (auto g : CGAL::halfedges_around_face(h, m)) box += m.point(m.target(g)).bbox();
    const double dx = box.xmax() - box.xmin(), dy = box.ymax() - box.ymin(), dz = box.zmax() - box.zmin();
    if (std::sqrt(dx * dx + dy * dy + dz * dz) > max_size) {
      ++left;
      continue;
    }
    std::vector<Mesh::Face_index> new_faces;
    std::vector<Mesh::Vertex_index> new_vertices;
    const auto r = PMP::triangulate_refine_and_fair_hole(m, h, std::back_inserter(new_faces),
                                                         std::back_inserter(new_vertices));
    if (std::get<0>(r)) ++filled;
    else ++left;
  }
  return to_trimesh(m);
}

TriMesh unite(const TriMesh& a, const TriMesh& b) {
  Mesh ma = to_mesh(a), mb = to_mesh(b), out;
  bool ok = false;
  try {
    ok = PMP::corefine_and_compute_union(ma, mb, out);
  } catch (const std::exception& e) {
    throw InputError(std::string("the union of overlapping pieces failed in CGAL (") + e.what() + ")");
  }
  if (!ok) throw InputError("the union of overlapping pieces failed (CGAL: the result would not bound a volume)");
  return to_trimesh(out);
}

TriMesh alpha_wrap(const TriMesh& soup, double alpha, double offset, bool project) {
  std::vector<Point> pts;
  pts.reserve(soup.vertices.size());
  for (const auto& v : soup.vertices) pts.push_back(point(v));
  std::vector<std::array<std::size_t, 3>> tris;
  tris.reserve(soup.faces.size());
  for (const auto& f : soup.faces)
    tris.push_back({static_cast<std::size_t>(f[0]), static_cast<std::size_t>(f[1]), static_cast<std::size_t>(f[2])});
  Mesh out;
  CGAL::alpha_wrap_3(pts, tris, alpha, offset, out);
  if (out.number_of_faces() == 0) throw NumericalError("grft::mesh: CGAL's alpha wrap returned no surface");
  TriMesh w = to_trimesh(out);
  if (!project) return w;
  // The wrap's skin lies about `offset` outside the input, its facets tilted at random on the
  // input's flat faces: under RFT's leading rule a face parallel to the motion must stay exactly
  // parallel. Each vertex within kSkin offsets of the input moves to its closest input point, so
  // the input's flat faces come back flat; vertices farther out (bridging a gap wider than the
  // skin) stay where the wrap put them.
  constexpr double kSkin = 2.0;
  std::vector<K::Triangle_3> faces;
  faces.reserve(tris.size());
  for (const auto& t : tris) {
    K::Triangle_3 tri(pts[t[0]], pts[t[1]], pts[t[2]]);
    if (!tri.is_degenerate()) faces.push_back(tri);
  }
  using Primitive = CGAL::AABB_triangle_primitive<K, std::vector<K::Triangle_3>::const_iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
  Tree tree(faces.cbegin(), faces.cend());
  tree.accelerate_distance_queries();
  const std::vector<Eigen::Vector3d> wrapped = w.vertices;
  for (auto& v : w.vertices) {
    const Point q = tree.closest_point(point(v));
    const Eigen::Vector3d c(q.x(), q.y(), q.z());
    if ((c - v).norm() <= kSkin * offset) v = c;
  }
  // Where moving onto the input made faces cross (a sharp tip, a thin fin), their corners go
  // back to the wrap's own places, which never cross; a few rounds settle it, and the last
  // round puts every vertex of a face still crossing back.
  constexpr int kRounds = 8;
  for (int round = 0; round < kRounds; ++round) {
    std::size_t count = 0;
    const auto pairs = intersecting_faces(w, {}, std::numeric_limits<std::size_t>::max(), count);
    if (pairs.empty()) break;
    for (const auto& [f, g] : pairs)
      for (const int face : {f, g})
        for (const int v : w.faces[static_cast<std::size_t>(face)])
          w.vertices[static_cast<std::size_t>(v)] = wrapped[static_cast<std::size_t>(v)];
  }
  return w;
}

TriMesh remesh(const TriMesh& body, double size, int iterations, double feature_angle_deg, std::size_t& features) {
  Mesh m = to_mesh(body);
  auto ecm = m.add_property_map<Mesh::Edge_index, bool>("e:feature", false).first;
  auto vcm = m.add_property_map<Mesh::Vertex_index, bool>("v:corner", false).first;
  PMP::detect_sharp_edges(m, feature_angle_deg, ecm);
  features = 0;
  std::vector<int> degree(m.number_of_vertices() + m.number_of_removed_vertices(), 0);
  for (auto e : m.edges())
    if (get(ecm, e)) {
      ++features;
      ++degree[m.vertex(e, 0).idx()];
      ++degree[m.vertex(e, 1).idx()];
    }
  // The ends and junctions of feature lines (corners) stay where they are.
  for (auto v : m.vertices())
    if (degree[v.idx()] != 0 && degree[v.idx()] != 2) put(vcm, v, true);
  PMP::isotropic_remeshing(faces(m), size, m,
                           CGAL::parameters::number_of_iterations(static_cast<unsigned>(iterations))
                               .edge_is_constrained_map(ecm)
                               .vertex_is_constrained_map(vcm));
  m.collect_garbage();
  return to_trimesh(m);
}

}  // namespace grft::mesh::detail
