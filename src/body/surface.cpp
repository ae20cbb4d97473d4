#include "grft/body/surface.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

#include "grft/angles.hpp"
#include "grft/error.hpp"
#include "grft/body/mesh_topology.hpp"

namespace grft {

namespace {
// Surface's reading of a body: solids touching along an edge are paired by angle, each closed
// on its own.
MeshTopology body_topology(const TriMesh& mesh) {
  TopologyOptions to;
  to.pair_non_manifold = true;
  return analyse_topology(mesh, to);
}
}  // namespace

TriMesh body_faces(const TriMesh& mesh) { return outer_body(mesh, body_topology(mesh)); }

Surface::Surface(const TriMesh& mesh, const SurfaceOptions& opt) {
  require(!mesh.faces.empty(), "mesh has no faces");
  const int nv = static_cast<int>(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& v = mesh.vertices[i];
    if (!v.allFinite()) throw InputError("mesh vertex " + std::to_string(i) + " has a non-finite coordinate");
    if (!(v.cwiseAbs().maxCoeff() <= kMaxCoordinate))
      throw InputError("mesh vertex " + std::to_string(i) + " = (" + std::to_string(v.x()) + ", " +
                       std::to_string(v.y()) + ", " + std::to_string(v.z()) +
                       ") m lies beyond 1e6 m: not a body in metres (a unit error, or "
                       "a corrupt vertex)");
  }
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.faces[f][k] < 0 || mesh.faces[f][k] >= nv)
        throw InputError("mesh face " + std::to_string(f) + " refers to vertex " + std::to_string(mesh.faces[f][k]) +
                         ", but the mesh has " + std::to_string(nv) + " vertices");
  const MeshTopology topo = body_topology(mesh);
  const std::vector<std::string> problems = body_problems(mesh, topo, opt.allow_open);
  if (!problems.empty()) {
    std::string msg = "the mesh is not a closed, outward-wound body:";
    for (const auto& p : problems) msg += "\n  " + p;
    msg += "\n(grft::mesh::check_mesh, or `grft mesh check --repair`, repairs and orients meshes; an open surface "
           "can be accepted with SurfaceOptions::allow_open, and its results are flagged)";
    throw InputError(msg);
  }
  for (const auto& p : topo.pieces) open_ = open_ || !p.closed();
  const double eps = coordinate_precision(mesh);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& t = mesh.faces[f];
    const int piece = topo.piece_of_face[f];
    if (piece >= 0 && topo.pieces[piece].depth > 0) {
      ++excluded_;
      continue;
    }
    const Eigen::Vector3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const Eigen::Vector3d nn = (b - a).cross(c - a);
    const double a2 = nn.norm();
    if (!(a2 > 0.0) || !std::isfinite(a2)) {
      ++dropped_;
      continue;
    }
    const Eigen::Vector3d n = nn / a2, cen = (a + b + c) / 3.0;
    cx_.push_back(cen.x());
    cy_.push_back(cen.y());
    cz_.push_back(cen.z());
    nx_.push_back(n.x());
    ny_.push_back(n.y());
    nz_.push_back(n.z());
    area_.push_back(0.5 * a2);
    rho_.push_back(std::max({(a - cen).norm(), (b - cen).norm(), (c - cen).norm()}));
    slack_.push_back(normal_slack(a, b, c, eps));
    max_slack_ = std::max(max_slack_, slack_.back());
    const Eigen::Vector3d* abc[3] = {&a, &b, &c};
    for (int k = 0; k < 3; ++k) {
      vx_[k].push_back(abc[k]->x());
      vy_[k].push_back(abc[k]->y());
      vz_[k].push_back(abc[k]->z());
      vid_[k].push_back(static_cast<std::uint32_t>(t[k]));
    }
    Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
    for (const auto* p : {&a, &b, &c}) J += (*p - cen) * (*p - cen).transpose();
    J *= 0.5 * a2 / 12.0;
    const double js[6] = {J(0, 0), J(1, 1), J(2, 2), J(0, 1), J(1, 2), J(2, 0)};
    for (int k = 0; k < 6; ++k) j_[k].push_back(js[k]);
  }
  require(!area_.empty(), "mesh has only zero-area faces");
  mesh_vertices_ = mesh.vertices.size();
  order_by_geometry();
  // Clusters of consecutive elements. The centre is the midpoint of the centroids' box; the
  // radius bounds |c_i - centre| + rho_i (so every vertex), enlarged by 1e-12 relative to cover
  // rounding. The cone axis is the normalised mean normal; its half-angle the largest angle to
  // a member's normal (cos >= 0 kept only when every normal is within 90 degrees of it).
  const std::size_t n = area_.size();
  for (std::size_t b = 0; b < n; b += kClusterSize) {
    const std::size_t e = std::min(n, b + kClusterSize);
    Eigen::Vector3d lo(cx_[b], cy_[b], cz_[b]), hi = lo, axis = Eigen::Vector3d::Zero();
    for (std::size_t i = b; i < e; ++i) {
      const Eigen::Vector3d c(cx_[i], cy_[i], cz_[i]);
      lo = lo.cwiseMin(c);
      hi = hi.cwiseMax(c);
      axis += Eigen::Vector3d(nx_[i], ny_[i], nz_[i]);
    }
    const Eigen::Vector3d centre = 0.5 * (lo + hi);
    double r = 0.0;
    for (std::size_t i = b; i < e; ++i)
      r = std::max(r, (Eigen::Vector3d(cx_[i], cy_[i], cz_[i]) - centre).norm() + rho_[i]);
    double cmin = -1.0;
    if (axis.norm() > 1e-9) {
      axis.normalize();
      cmin = 1.0;
      for (std::size_t i = b; i < e; ++i) cmin = std::min(cmin, axis.dot(Eigen::Vector3d(nx_[i], ny_[i], nz_[i])));
      cmin -= 1e-12;  // rounding of the normals' dot products
    } else {
      axis = Eigen::Vector3d::UnitZ();
    }
    cl_cx_.push_back(centre.x());
    cl_cy_.push_back(centre.y());
    cl_cz_.push_back(centre.z());
    cl_r_.push_back(r * (1 + 1e-12) + 1e-300);
    cl_ax_.push_back(axis.x());
    cl_ay_.push_back(axis.y());
    cl_az_.push_back(axis.z());
    cl_cos_.push_back(cmin);
    cl_sin_.push_back(cmin > 0.0 ? std::sqrt(std::max(0.0, 1.0 - cmin * cmin)) : 1.0);
    // The box along the principal axes of the cluster's vertices (the eigenvectors v_j of
    // their second moment about the centre), half-extents e_j = max_P |v_j . (P - centre)|: any
    // vertex has z . (P - centre) <= sum_j |z . v_j| e_j for every unit z (the box's support
    // function), stored as the axes e_j v_j, enlarged by 1e-9 relative and 1e-12 r for the
    // rounding of the axes' orthonormality. A long cluster lying flat (a rod's side, a box's
    // face) has a small vertical extent where its bounding sphere is large.
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (std::size_t i = b; i < e; ++i)
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d d = Eigen::Vector3d(vx_[k][i], vy_[k][i], vz_[k][i]) - centre;
        C += d * d.transpose();
      }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
    const Eigen::Matrix3d V = eig.eigenvectors();
    Eigen::Vector3d half = Eigen::Vector3d::Zero();
    for (std::size_t i = b; i < e; ++i)
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d d = Eigen::Vector3d(vx_[k][i], vy_[k][i], vz_[k][i]) - centre;
        half = half.cwiseMax((V.transpose() * d).cwiseAbs());
      }
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d a = (half[j] * (1 + 1e-9) + 1e-12 * r) * V.col(j);
      cl_box_[3 * j + 0].push_back(a.x());
      cl_box_[3 * j + 1].push_back(a.y());
      cl_box_[3 * j + 2].push_back(a.z());
    }
  }
}

// Elements sorted by (facing up or down, the body-frame height in bands of two median element
// radii, the angle around the vertical axis through the centroids' box centre), so that the
// clusters of consecutive elements are arcs of thin horizontal bands of one side of the body,
// whatever order the faces came in. Why this key: the free surface is horizontal and a body
// usually moves near the orientation it was modelled in, so a band's clusters are wholly
// submerged or dry together and the elements near the surface form long spans; along a band
// the normals turn slowly, so the clusters' normal cones are narrow; facing up or down keeps
// the two sides of a thin horizontal body (a plate, a foot's sole and top) apart. Measured on
// the benchmark sphere (docs/performance.md): a 3D space-filling curve instead made squarer
// patches and ran 1.6 times slower; bands of half or one element radius split the sphere's
// rings unevenly (10-60% slower); two radii ran 10-13% faster than the generated rings. Ties
// keep the input order (stable sort).
void Surface::order_by_geometry() {
  const std::size_t n = area_.size();
  Eigen::Vector3d lo(cx_[0], cy_[0], cz_[0]), hi = lo;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d c(cx_[i], cy_[i], cz_[i]);
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  const Eigen::Vector3d mid = 0.5 * (lo + hi);
  std::vector<double> r = rho_;
  std::nth_element(r.begin(), r.begin() + n / 2, r.end());
  const double band = std::max(2.0 * r[n / 2], 1e-300);
  constexpr double kCells = (1 << 20) - 1;
  std::vector<std::pair<std::uint64_t, std::size_t>> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t side = nz_[i] < 0.0 ? 1 : 0;  // facing down or up
    const std::uint64_t level = static_cast<std::uint64_t>(std::min((cz_[i] - lo.z()) / band, kCells));
    // Around the vertical axis through the centroids' box centre: arcs of a band stay together.
    const double turn = std::atan2(cy_[i] - mid.y(), cx_[i] - mid.x()) / (2.0 * kPi) + 0.5;
    const std::uint64_t around = static_cast<std::uint64_t>(std::clamp(turn, 0.0, 1.0) * kCells);
    key[i] = {side << 60 | level << 40 | around << 20, i};
  }
  std::stable_sort(key.begin(), key.end(), [](const auto& p, const auto& q) { return p.first < q.first; });
  input_index_.resize(n);
  for (std::size_t k = 0; k < n; ++k) input_index_[k] = key[k].second;
  std::vector<double> tmp(n);
  auto permute = [&](std::vector<double>& v) {
    for (std::size_t k = 0; k < n; ++k) tmp[k] = v[input_index_[k]];
    v.swap(tmp);
  };
  for (auto* v : {&cx_, &cy_, &cz_, &nx_, &ny_, &nz_, &area_, &rho_, &slack_}) permute(*v);
  for (int k = 0; k < 3; ++k) {
    permute(vx_[k]);
    permute(vy_[k]);
    permute(vz_[k]);
    std::vector<std::uint32_t> ids(n);
    for (std::size_t i = 0; i < n; ++i) ids[i] = vid_[k][input_index_[i]];
    vid_[k].swap(ids);
  }
  for (auto& v : j_) permute(v);
}

double Surface::total_area() const { return std::accumulate(area_.begin(), area_.end(), 0.0); }

}  // namespace grft
