#pragma once
// Small mesh edits the topology and repair tests share (tests/body/test_mesh_topology.cpp,
// tests/mesh/test_mesh_repair.cpp).
#include <utility>

#include "grft/body/trimesh.hpp"

namespace grft::test {

/// Every face's winding reversed.
inline TriMesh reversed(TriMesh m) {
  for (auto& f : m.faces) std::swap(f[1], f[2]);
  return m;
}

/// Scaled by s about the origin, then moved by d.
inline TriMesh moved(TriMesh m, const Eigen::Vector3d& d, double s = 1.0) {
  for (auto& v : m.vertices) v = s * v + d;
  return m;
}

/// Both meshes in one (b's vertices after a's).
inline TriMesh joined(const TriMesh& a, const TriMesh& b) {
  TriMesh m = a;
  const int off = static_cast<int>(a.vertices.size());
  m.vertices.insert(m.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (auto f : b.faces) m.faces.push_back({f[0] + off, f[1] + off, f[2] + off});
  return m;
}

}  // namespace grft::test
