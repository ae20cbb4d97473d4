#include "grft/dem/mesh_intruder.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "grft/error.hpp"
#include "merge_contacts.hpp"
#include "grft/angles.hpp"

namespace grft::dem {

namespace {
using grft::kPi;  // grft/angles.hpp
// Largest grid of the face lookup (cells): 64 MB of offsets at most.
constexpr double kMaxGridCells = 8e6;
// A candidate list of one grain: features near it (fine meshes put tens of faces within a radius).
constexpr int kMaxFeatures = 128;
}  // namespace

namespace {
// Vertices closer than 1e-9 of the mesh's size become one (primitives and STL files repeat the
// vertices faces share); faces that lose a corner to the merge are dropped.
TriMesh weld(const TriMesh& in) {
  if (in.vertices.empty()) return in;
  Eigen::Vector3d lo = in.vertices[0], hi = lo;
  for (const auto& v : in.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const double tol = 1e-9 * std::max((hi - lo).norm(), 1e-300);
  std::map<std::array<long long, 3>, std::vector<int>> grid;
  TriMesh out;
  std::vector<int> map(in.vertices.size());
  for (std::size_t i = 0; i < in.vertices.size(); ++i) {
    const Eigen::Vector3d& v = in.vertices[i];
    if (!v.allFinite()) {  // refused by the caller, by index
      map[i] = static_cast<int>(out.vertices.size());
      out.vertices.push_back(v);
      continue;
    }
    std::array<long long, 3> key;
    for (int k = 0; k < 3; ++k) key[k] = static_cast<long long>(std::floor((v[k] - lo[k]) / tol / 4.0));
    int found = -1;
    for (int dx = -1; dx <= 1 && found < 0; ++dx)
      for (int dy = -1; dy <= 1 && found < 0; ++dy)
        for (int dz = -1; dz <= 1 && found < 0; ++dz) {
          const auto it = grid.find({key[0] + dx, key[1] + dy, key[2] + dz});
          if (it == grid.end()) continue;
          for (int j : it->second)
            if ((out.vertices[j] - v).norm() <= tol) {
              found = j;
              break;
            }
        }
    if (found < 0) {
      found = static_cast<int>(out.vertices.size());
      out.vertices.push_back(v);
      grid[key].push_back(found);
    }
    map[i] = found;
  }
  for (const auto& f : in.faces) {
    std::array<int, 3> g = f;
    bool ok = true;
    for (int& k : g) {
      ok = ok && k >= 0 && static_cast<std::size_t>(k) < map.size();
      if (ok) k = map[k];
    }
    if (!ok) {
      out.faces.push_back(f);  // out of range: refused by the caller
      continue;
    }
    if (g[0] != g[1] && g[1] != g[2] && g[0] != g[2]) out.faces.push_back(g);
  }
  return out;
}
}  // namespace

MeshIntruder::MeshIntruder(const TriMesh& mesh, std::string name) : mesh_(weld(mesh)), name_(std::move(name)) {
  const auto& V = mesh_.vertices;
  const auto& F = mesh_.faces;
  require(!F.empty() && V.size() >= 4, "DEM mesh intruder '" + name_ + "': needs a closed mesh (at least 4 faces)");
  for (std::size_t i = 0; i < V.size(); ++i)
    require(V[i].allFinite() && V[i].cwiseAbs().maxCoeff() <= kMaxCoordinate,
            "DEM mesh intruder '" + name_ + "': vertex " + std::to_string(i) + " is not finite or beyond 1e6 m");
  // Edges: each undirected edge in exactly two faces, once in each direction.
  std::map<std::pair<int, int>, int> id;    // (min, max) -> edge id
  std::vector<std::array<int, 2>> dir;      // per edge: uses as (min -> max) and (max -> min)
  std::vector<std::array<int, 2>> faces_of;
  face_edges_.resize(F.size());
  valence_.assign(V.size(), 0);
  normal_.resize(F.size());
  for (std::size_t f = 0; f < F.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = F[f][k], b = F[f][(k + 1) % 3];
      require(a >= 0 && b >= 0 && static_cast<std::size_t>(a) < V.size() && static_cast<std::size_t>(b) < V.size(),
              "DEM mesh intruder '" + name_ + "': face " + std::to_string(f) + " has a vertex index out of range");
      const auto key = std::minmax(a, b);
      auto [it, fresh] = id.emplace(key, static_cast<int>(dir.size()));
      if (fresh) {
        dir.push_back({0, 0});
        faces_of.push_back({static_cast<int>(f), -1});
      } else {
        faces_of[it->second][1] = static_cast<int>(f);
      }
      ++dir[it->second][a < b ? 0 : 1];
      face_edges_[f][k] = it->second;
      ++valence_[a];
    }
    const Eigen::Vector3d c = (V[F[f][1]] - V[F[f][0]]).cross(V[F[f][2]] - V[F[f][0]]);
    const double n = c.norm();
    require(n > 0.0, "DEM mesh intruder '" + name_ + "': face " + std::to_string(f) + " has zero area");
    normal_[f] = c / n;
  }
  for (const auto& [key, e] : id) {
    if (dir[e][0] != 1 || dir[e][1] != 1) {
      std::ostringstream s;
      s << "DEM mesh intruder '" << name_ << "': the edge between vertices " << key.first << " and " << key.second
        << " is in " << dir[e][0] + dir[e][1] << " face(s)"
        << (dir[e][0] + dir[e][1] == 2 ? " with the same orientation (the faces are not consistently wound)" : "")
        << "; the DEM needs a closed, two-manifold, consistently oriented mesh (grft mesh check FILE reports and "
           "repairs one)";
      throw InputError(s.str());
    }
  }
  require(mesh_.volume() > 0.0, "DEM mesh intruder '" + name_ + "': the mesh encloses a negative volume (its faces "
                                "point inwards); reverse the winding");
  // Pseudo-normals.
  edge_normal_.assign(dir.size(), Eigen::Vector3d::Zero());
  for (std::size_t e = 0; e < dir.size(); ++e)
    edge_normal_[e] = (normal_[faces_of[e][0]] + normal_[faces_of[e][1]]).normalized();
  vertex_normal_.assign(V.size(), Eigen::Vector3d::Zero());
  for (std::size_t f = 0; f < F.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d u = (V[F[f][(k + 1) % 3]] - V[F[f][k]]).normalized();
      const Eigen::Vector3d w = (V[F[f][(k + 2) % 3]] - V[F[f][k]]).normalized();
      vertex_normal_[F[f][k]] += std::acos(std::clamp(u.dot(w), -1.0, 1.0)) * normal_[f];
    }
  for (auto& n : vertex_normal_) n.normalize();
  // Bounds and the face grid.
  lo_ = hi_ = V[0];
  double edge_sum = 0;
  for (const auto& v : V) {
    lo_ = lo_.cwiseMin(v);
    hi_ = hi_.cwiseMax(v);
    radius_ = std::max(radius_, v.norm());
  }
  for (const auto& f : F) edge_sum += (V[f[1]] - V[f[0]]).norm();
  const Eigen::Vector3d ext = hi_ - lo_;
  cell_ = std::max(edge_sum / static_cast<double>(F.size()), ext.maxCoeff() / 128.0);
  while ((ext.x() / cell_ + 1) * (ext.y() / cell_ + 1) * (ext.z() / cell_ + 1) > kMaxGridCells) cell_ *= 1.25;
  grid_lo_ = lo_;
  nx_ = static_cast<int>(ext.x() / cell_) + 1;
  ny_ = static_cast<int>(ext.y() / cell_) + 1;
  nz_ = static_cast<int>(ext.z() / cell_) + 1;
  const std::size_t ncell = static_cast<std::size_t>(nx_) * ny_ * nz_;
  std::vector<std::vector<int>> cells(ncell);
  auto ci = [&](double x, double lo, int n) { return std::clamp(static_cast<int>((x - lo) / cell_), 0, n - 1); };
  for (std::size_t f = 0; f < F.size(); ++f) {
    Eigen::Vector3d a = V[F[f][0]], b = a;
    for (int k = 1; k < 3; ++k) {
      a = a.cwiseMin(V[F[f][k]]);
      b = b.cwiseMax(V[F[f][k]]);
    }
    for (int z = ci(a.z(), grid_lo_.z(), nz_); z <= ci(b.z(), grid_lo_.z(), nz_); ++z)
      for (int y = ci(a.y(), grid_lo_.y(), ny_); y <= ci(b.y(), grid_lo_.y(), ny_); ++y)
        for (int x = ci(a.x(), grid_lo_.x(), nx_); x <= ci(b.x(), grid_lo_.x(), nx_); ++x)
          cells[(static_cast<std::size_t>(z) * ny_ + y) * nx_ + x].push_back(static_cast<int>(f));
  }
  cell_start_.assign(ncell + 1, 0);
  for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] = cell_start_[c] + static_cast<int>(cells[c].size());
  cell_faces_.reserve(cell_start_.back());
  for (const auto& c : cells) cell_faces_.insert(cell_faces_.end(), c.begin(), c.end());
  mark_.assign(F.size(), 0);
}

void MeshIntruder::query(const Eigen::Vector3d& p, double reach) const {
  hits_.clear();
  if (++stamp_ == 0) {
    std::fill(mark_.begin(), mark_.end(), 0);
    stamp_ = 1;
  }
  const Eigen::Vector3d a = p.array() - reach, b = p.array() + reach;
  if ((a.array() > hi_.array()).any() || (b.array() < lo_.array()).any()) return;
  auto ci = [&](double x, double lo, int n) { return std::clamp(static_cast<int>((x - lo) / cell_), 0, n - 1); };
  for (int z = ci(a.z(), grid_lo_.z(), nz_); z <= ci(b.z(), grid_lo_.z(), nz_); ++z)
    for (int y = ci(a.y(), grid_lo_.y(), ny_); y <= ci(b.y(), grid_lo_.y(), ny_); ++y)
      for (int x = ci(a.x(), grid_lo_.x(), nx_); x <= ci(b.x(), grid_lo_.x(), nx_); ++x) {
        const std::size_t c = (static_cast<std::size_t>(z) * ny_ + y) * nx_ + x;
        for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
          const int f = cell_faces_[k];
          if (mark_[f] == stamp_) continue;
          mark_[f] = stamp_;
          hits_.push_back(f);
        }
      }
}

int MeshIntruder::closest(int f, const Eigen::Vector3d& p, Eigen::Vector3d& q) const {
  const Eigen::Vector3d& a = mesh_.vertices[mesh_.faces[f][0]];
  const Eigen::Vector3d& b = mesh_.vertices[mesh_.faces[f][1]];
  const Eigen::Vector3d& c = mesh_.vertices[mesh_.faces[f][2]];
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) { q = a; return 4; }
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) { q = b; return 5; }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) { q = a + d1 / (d1 - d3) * ab; return 1; }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) { q = c; return 6; }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) { q = a + d2 / (d2 - d6) * ac; return 3; }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
    q = b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
    return 2;
  }
  const double den = 1.0 / (va + vb + vc);
  q = a + ab * (vb * den) + ac * (vc * den);
  return 0;
}

int MeshIntruder::contacts(const Eigen::Vector3d& p, double r, MeshContact* out) const {
  if (p.squaredNorm() > (radius_ + r) * (radius_ + r)) return 0;  // beyond the bounding sphere
  query(p, r);
  struct Feature { int id, count; Eigen::Vector3d q; double d; };
  Feature edges[kMaxFeatures], verts[kMaxFeatures];
  int ne = 0, nv = 0;
  constexpr int kCap = 2 * kMaxGrainContacts;
  MeshContact cand[kCap];
  int nc = 0;
  auto push = [&](const Eigen::Vector3d& q, double d) {
    if (nc < kCap) cand[nc++] = {q, (p - q) / d, d};
  };
  auto note = [&](Feature* list, int& n, int id, const Eigen::Vector3d& q, double d) {
    for (int k = 0; k < n; ++k)
      if (list[k].id == id) {
        ++list[k].count;
        return;
      }
    if (n < kMaxFeatures) list[n++] = {id, 1, q, d};
  };
  for (const int f : hits_) {
    Eigen::Vector3d q;
    const int feat = closest(f, p, q);
    const double d = (p - q).norm();
    if (!(d < r) || d == 0.0) continue;
    if (feat == 0) {
      if ((p - q).dot(normal_[f]) > 0.0) push(q, d);  // the outer side only
    } else if (feat <= 3) {
      note(edges, ne, face_edges_[f][feat - 1], q, d);
    } else {
      note(verts, nv, mesh_.faces[f][feat - 4], q, d);
    }
  }
  for (int k = 0; k < ne; ++k)
    if (edges[k].count == 2) push(edges[k].q, edges[k].d);
  for (int k = 0; k < nv; ++k)
    if (verts[k].count == valence_[verts[k].id]) push(verts[k].q, verts[k].d);
  return detail::merge_contacts(cand, nc, out);
}

bool MeshIntruder::contains(const Eigen::Vector3d& p) const {
  if ((p.array() < lo_.array()).any() || (p.array() > hi_.array()).any()) return false;
  double solid = 0.0;  // total solid angle
  for (const auto& f : mesh_.faces) {
    const Eigen::Vector3d a = mesh_.vertices[f[0]] - p, b = mesh_.vertices[f[1]] - p, c = mesh_.vertices[f[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    solid += 2.0 * std::atan2(num, den);
  }
  return solid > 2.0 * kPi;  // 4 pi inside, 0 outside
}

MeshIntruder::Nearest MeshIntruder::nearest(const Eigen::Vector3d& p, double reach) const {
  Nearest best;
  best.distance = reach;
  if (p.squaredNorm() > (radius_ + reach) * (radius_ + reach)) return best;  // beyond the bounding sphere
  query(p, reach);
  for (const int f : hits_) {
    Eigen::Vector3d q;
    const int feat = closest(f, p, q);
    const double d = (p - q).norm();
    if (d < best.distance) best = {d, f, feat, q};
  }
  return best;
}

double MeshIntruder::surface_distance(const Eigen::Vector3d& p, double reach) const {
  return nearest(p, reach).distance;
}

bool MeshIntruder::inside_near_surface(const Eigen::Vector3d& p, double reach) const {
  const Nearest b = nearest(p, reach);
  if (b.face < 0) return false;
  const Eigen::Vector3d& n = b.feature == 0   ? normal_[b.face]
                             : b.feature <= 3 ? edge_normal_[face_edges_[b.face][b.feature - 1]]
                                              : vertex_normal_[mesh_.faces[b.face][b.feature - 4]];
  return (p - b.point).dot(n) < 0.0;
}

}  // namespace grft::dem
