#include "grft/surface.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "grft/error.hpp"

namespace grft {

Surface::Surface(const TriMesh& mesh) {
  require(!mesh.faces.empty(), "mesh has no faces");
  const int nv = static_cast<int>(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    if (!mesh.vertices[i].allFinite())
      throw InputError("mesh vertex " + std::to_string(i) + " has a non-finite coordinate");
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& t = mesh.faces[f];
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || t[k] >= nv)
        throw InputError("mesh face " + std::to_string(f) + " refers to vertex " + std::to_string(t[k]) +
                         ", but the mesh has " + std::to_string(nv) + " vertices");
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
    for (const auto* p : {&a, &b, &c}) v_.insert(v_.end(), {p->x(), p->y(), p->z()});
    Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
    for (const auto* p : {&a, &b, &c}) J += (*p - cen) * (*p - cen).transpose();
    J *= 0.5 * a2 / 12.0;
    const double js[6] = {J(0, 0), J(1, 1), J(2, 2), J(0, 1), J(1, 2), J(2, 0)};
    for (int k = 0; k < 6; ++k) j_[k].push_back(js[k]);
  }
  require(!area_.empty(), "mesh has only zero-area faces");
}

double Surface::total_area() const { return std::accumulate(area_.begin(), area_.end(), 0.0); }

}  // namespace grft
