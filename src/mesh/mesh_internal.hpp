#pragma once
// grft::mesh's insides: the polygon soup the readers fill (mesh_readers.cpp), and what it asks
// of CGAL behind plain types (mesh_cgal.cpp, the only translation unit that includes CGAL's
// polygon-mesh processing: each such unit takes ~20 s to compile).
#include <Eigen/Core>
#include <array>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "grft/body/trimesh.hpp"

namespace grft::mesh::detail {

/// A polygon soup as read: points, polygons (indices), and per polygon where it came from in
/// the file (a 1-based line, or a record number; 0 if unknown).
struct Soup {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::size_t> index;     ///< every polygon's corners, one after the other
  std::vector<std::size_t> start{0};  ///< polygon p: index[start[p]] .. index[start[p + 1] - 1]
  std::vector<long> origin;
  std::size_t polygons() const { return start.size() - 1; }
  void add(const std::size_t* b, const std::size_t* e, long from) {
    index.insert(index.end(), b, e);
    start.push_back(index.size());
    origin.push_back(from);
  }
};

/// The readers grft has itself (errors name the line or facet): plain ASCII OFF, OBJ, STL
/// (binary or ASCII). Each throws InputError naming the file and where.
void read_off(const std::string& path, Soup& soup);
void read_obj(const std::string& path, Soup& soup);
void read_stl(const std::string& path, Soup& soup);
/// A file's whole contents (InputError if it cannot be read).
std::string slurp(const std::string& path);
/// PLY: refuses a file holding more records than its header announces (mesh_readers.cpp).
void check_ply_counts(const std::string& path);
/// The extension of path, lower case, without the dot.
std::string extension(const std::string& path);
/// "(x, y, z)" for reports.
std::string point_text(const Eigen::Vector3d& v);

/// Triangles of one polygon (indices into pts), appended to out: ear clipping in the plane of
/// its Newell normal (corners flat to rounding are never clipped), then Lawson's flips to the
/// constrained Delaunay triangulation of that projection (up to 64 corners). A polygon with no
/// area is a fan.
void triangulate(const std::vector<Eigen::Vector3d>& pts, const std::vector<std::size_t>& poly,
                 std::vector<std::array<int, 3>>& out);

/// PLY through CGAL's reader (origin: the face's number, 1-based).
void read_ply(const std::string& path, Soup& soup);

/// Pairs of faces of m (indices of welded vertices) that intersect beyond sharing a vertex or
/// an edge (exact predicates), sorted, each as (smaller, larger). `faces`: the faces to test
/// (all when empty); faces with no area are not tested. The first `limit` pairs in that order
/// are returned; `count` gets how many there are. Broad phase: visit_face_pairs; exact tests: CGAL.
std::vector<std::pair<int, int>> intersecting_faces(const TriMesh& m, const std::vector<int>& faces, std::size_t limit,
                                                    std::size_t& count);
/// The same pairs by testing every pair of faces whose boxes overlap (O(n^2)): the reference
/// the tests compare intersecting_faces with.
std::vector<std::pair<int, int>> intersecting_faces_by_all_pairs(const TriMesh& m, const std::vector<int>& faces);

/// The broad phase (face_pairs.cpp, no CGAL): calls visit(f, g), f < g, once for each pair of
/// `faces` (real triangles) that the exact test must decide, from up to two threads at once
/// (visit must be safe for that), in no fixed order. A bounding-volume hierarchy over the
/// faces' boxes (single precision, rounded outward) is traversed against itself; of the pairs
/// whose boxes overlap, those that share a vertex or an edge are dropped when a shared vertex
/// passes fan_vertices, and those with no corner in common when a separating axis keeps them
/// apart. Nothing is stored per pair: a mesh whose faces all overlap costs time, not memory.
void visit_face_pairs(const TriMesh& m, const std::vector<int>& faces, const std::function<void(int, int)>& visit);

/// Per vertex of m: whether its faces among `faces` form one fan (a simple cycle or path of
/// faces through the vertex) that, projected along its mean normal, covers the plane exactly
/// once (cycle) or less than once (path), each face clearly turning the same way, with margins
/// above the rounding of the projection. Then no two of those faces meet beyond the edges and
/// the vertex they share: their projections overlap only there, and the projection is one to
/// one on each face.
std::vector<char> fan_vertices(const TriMesh& m, const std::vector<int>& faces);

/// Fills the holes of a consistently wound piece whose box diagonal is at most max_size (m):
/// CGAL's triangulate, refine and fair. Returns the piece with the fills; `filled` and
/// `left` count the holes filled and not.
TriMesh fill_holes(const TriMesh& piece, double max_size, std::size_t& filled, std::size_t& left);

/// The union of two closed outward pieces (CGAL corefinement). Throws InputError if CGAL
/// cannot (the pieces self-intersect).
TriMesh unite(const TriMesh& a, const TriMesh& b);

/// CGAL's 3D alpha wrap of a triangle soup (any faces: open, crossing, non-manifold): a
/// closed, two-manifold, outward surface without self-intersections that strictly contains the
/// input, alpha the largest gap it bridges and offset its distance outside the input (m).
/// project: the wrap's vertices within two offsets of the input are moved onto it (its flat
/// faces come back flat); the result may then self-intersect where the input does, and is
/// checked by the caller.
TriMesh alpha_wrap(const TriMesh& soup, double alpha, double offset, bool project);

/// Isotropic remeshing of a closed outward body to `size` (m), the edges sharper than
/// feature_angle_deg kept as constrained polylines (split, never flipped or moved off) and
/// their corners fixed. `features` gets how many edges were kept.
TriMesh remesh(const TriMesh& body, double size, int iterations, double feature_angle_deg, std::size_t& features);

}  // namespace grft::mesh::detail
