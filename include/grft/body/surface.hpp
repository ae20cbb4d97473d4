#pragma once
/// \file body/surface.hpp
/// The immutable element arrays the hot path reads (structure of arrays, body frame).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "grft/body/trimesh.hpp"

namespace grft {

/// What a Surface accepts beyond a closed, consistently and outward wound body.
struct SurfaceOptions {
  /// Accept pieces with holes (an open shell, a wheel without its hub): their faces keep the
  /// winding they are given (grft::mesh's open-surface mode orients them first), and every
  /// wrench of the body carries kOpenSurface. Off, an open piece is refused.
  bool allow_open = false;
};

/// The faces of `mesh` a Surface makes elements of (inner shells and cavities left out), as a
/// mesh over the same vertices: what the Jacobian of an evaluator built from `mesh` integrates.
TriMesh body_faces(const TriMesh& mesh);

/// Flat triangular elements of a body, in its own frame. Built once from a TriMesh; faces of
/// zero area (or with non-finite area) carry no force and are dropped (counted in
/// dropped_faces()). The mesh is checked as a body (analyse_topology, mesh_topology.hpp):
/// throws InputError, naming where, for an empty mesh, a face index out of range, a non-finite
/// or huge vertex, an edge with more than two faces that cannot be paired by angle (solids
/// touching along an edge are paired, each closed on its own), faces wound against their
/// neighbours, a closed piece wound inward, or (unless SurfaceOptions::allow_open) a hole. Pieces inside
/// another closed piece (inner shells, cavities) never touch the medium: their faces are left
/// out (excluded_faces()). grft::mesh::load_mesh and check_mesh repair what can be repaired.
///
/// Element order: the arrays below hold the elements sorted by geometry (the side the normal
/// faces, then a space-filling curve through the centroids), so that the clusters the
/// evaluator culls are compact patches whatever order the faces came in (a shuffled sphere ran
/// 4.3 times slower before). The "input index" of an element is its place in the mesh's
/// faces without the dropped ones; input_index(i) maps array position i to it. Per-element
/// outputs (Evaluator::Workspace::fx(), ...) are indexed by input index.
class Surface {
 public:
  explicit Surface(const TriMesh& mesh, const SurfaceOptions& opt = {});

  std::size_t size() const { return area_.size(); }
  /// The input index of the element at array position i (see the class comment).
  std::size_t input_index(std::size_t i) const { return input_index_[i]; }
  std::size_t dropped_faces() const { return dropped_; }
  /// Faces of pieces enclosed by another closed piece (inner shells, cavities): not elements,
  /// and not counted in the input index either.
  std::size_t excluded_faces() const { return excluded_; }
  /// Some piece is open (accepted by SurfaceOptions::allow_open); the evaluator flags its
  /// wrenches kOpenSurface.
  bool open() const { return open_; }
  double total_area() const;

  // Element arrays, length size(), in the geometric order: centroid c, unit outward normal n, area A, and the radius
  // rho = max distance from centroid to a vertex (bounds the element's vertical extent).
  const double* cx() const { return cx_.data(); }
  const double* cy() const { return cy_.data(); }
  const double* cz() const { return cz_.data(); }
  const double* nx() const { return nx_.data(); }
  const double* ny() const { return ny_.data(); }
  const double* nz() const { return nz_.data(); }
  const double* area() const { return area_.data(); }
  const double* radius() const { return rho_.data(); }
  /// The bound on each element's normal error from the mesh's coordinate precision
  /// (normal_slack of coordinate_precision: 0 for double data, about 1e-7 to 1e-4 for float
  /// data): the evaluator takes an element within it of a tie as at the tie (the leading test's
  /// n . v = 0, a vertical face's n_z = 0), so float32 rounding cannot flip its force.
  const double* slack() const { return slack_.data(); }
  double max_slack() const { return max_slack_; }
  /// Second moment of area about the centroid, J = int (r - c)(r - c)^T dA = A/12 sum e_i e_i^T
  /// (e_i = vertex - centroid), body frame, components xx, yy, zz, xy, yz, zx. With depth
  /// linear over the element, int r depth dA = c int depth dA - J z_hat: the exact lever arm.
  const double* jxx() const { return j_[0].data(); }
  const double* jyy() const { return j_[1].data(); }
  const double* jzz() const { return j_[2].data(); }
  const double* jxy() const { return j_[3].data(); }
  const double* jyz() const { return j_[4].data(); }
  const double* jzx() const { return j_[5].data(); }
  /// Clusters: consecutive runs of kClusterSize elements (the last may be shorter), each with a
  /// bounding sphere (centre, radius: every element's centroid-to-vertex sphere lies inside) and
  /// a normal cone (unit axis, cos and sin of the half-angle; cos <= 0 means no useful cone).
  /// The evaluator skips whole clusters that are dry, or (translating) face away from the motion.
  static constexpr std::size_t kClusterSize = 32;
  std::size_t clusters() const { return cl_cx_.size(); }
  const double* cluster_cx() const { return cl_cx_.data(); }
  const double* cluster_cy() const { return cl_cy_.data(); }
  const double* cluster_cz() const { return cl_cz_.data(); }
  const double* cluster_radius() const { return cl_r_.data(); }
  const double* cluster_ax() const { return cl_ax_.data(); }
  const double* cluster_ay() const { return cl_ay_.data(); }
  const double* cluster_az() const { return cl_az_.data(); }
  const double* cluster_cos() const { return cl_cos_.data(); }
  const double* cluster_sin() const { return cl_sin_.data(); }
  /// The cluster's box: three orthogonal half-axes a_j (component c of axis j at
  /// cluster_box(3 j + c)) such that every vertex P of its elements has z . (P - centre) <=
  /// sum_j |z . a_j| for every unit z. Along a flat or long cluster's short direction that is
  /// far below the bounding sphere's radius: the evaluator proves a cluster wholly wet with it.
  const double* cluster_box(int k) const { return cl_box_[k].data(); }
  /// Vertex k (0..2) of element i, body frame.
  void vertex(std::size_t i, int k, double& x, double& y, double& z) const {
    x = vx_[k][i];
    y = vy_[k][i];
    z = vz_[k][i];
  }
  /// Vertex k's coordinates of every element (arrays of length size()): the evaluator's
  /// vectorised pass over the elements near the free surface reads them.
  const double* vertex_x(int k) const { return vx_[k].data(); }
  const double* vertex_y(int k) const { return vy_[k].data(); }
  const double* vertex_z(int k) const { return vz_[k].data(); }
  /// Vertex k's index in the mesh the surface was built from, per element (length size()):
  /// where a shape derivative of element i lands (Evaluator::jacobian with vertices).
  const std::uint32_t* vertex_id(int k) const { return vid_[k].data(); }
  /// The number of vertices of that mesh (the vertex Jacobian has 3 columns per vertex).
  std::size_t mesh_vertices() const { return mesh_vertices_; }

 private:
  std::vector<double> cx_, cy_, cz_, nx_, ny_, nz_, area_, rho_;
  std::vector<double> vx_[3], vy_[3], vz_[3];
  std::vector<std::uint32_t> vid_[3];
  std::size_t mesh_vertices_ = 0;
  std::vector<double> j_[6];
  std::vector<double> cl_cx_, cl_cy_, cl_cz_, cl_r_, cl_ax_, cl_ay_, cl_az_, cl_cos_, cl_sin_;
  std::vector<double> cl_box_[9];
  std::vector<double> slack_;
  double max_slack_ = 0.0;
  std::vector<std::size_t> input_index_;
  std::size_t dropped_ = 0, excluded_ = 0;
  bool open_ = false;
  void order_by_geometry();
};

}  // namespace grft
