#include "grft/body/trimesh.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>

#include "grft/angles.hpp"
#include "grft/error.hpp"
#include "grft/io.hpp"

namespace grft {

using Eigen::Vector2d;
using Eigen::Vector3d;

double TriMesh::volume() const {
  double v = 0;
  for (const auto& f : faces) v += vertices[f[0]].dot(vertices[f[1]].cross(vertices[f[2]]));
  return v / 6.0;
}

double coordinate_precision(const TriMesh& mesh) {
  double largest = 0.0;
  bool floats = true;
  for (const auto& v : mesh.vertices)
    for (int k = 0; k < 3; ++k) {
      // (A value beyond float's range is not a float: the test below would be undefined.)
      floats = floats && std::abs(v[k]) <= 3.0e38 && static_cast<double>(static_cast<float>(v[k])) == v[k];
      largest = std::max(largest, std::abs(v[k]));
    }
  return floats ? std::ldexp(largest, -24) : 0.0;
}

double normal_slack(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, double eps) {
  if (!(eps > 0.0)) return 0.0;
  const double twice_area = (b - a).cross(c - a).norm();
  if (!(twice_area > 0.0)) return 0.0;
  const double perimeter = (b - a).norm() + (c - b).norm() + (a - c).norm();
  return 2.0 * eps * perimeter / twice_area;
}

double TriMesh::area() const {
  double a = 0;
  for (const auto& f : faces) a += (vertices[f[1]] - vertices[f[0]]).cross(vertices[f[2]] - vertices[f[0]]).norm();
  return a / 2.0;
}

namespace primitives {
namespace {
void need_count(int n, int min, const char* what) {
  require(n >= min, std::string(what) + " must be at least " + std::to_string(min) + ", got " + std::to_string(n));
}
void need_size(double elements, const char* what) {
  require(elements <= kMaxElements, std::string(what) + " would make " + format_double(elements) +
                                        " triangles; the limit is 1e7 (use a coarser resolution)");
}

// Quad (a, b, c, d) counter-clockwise from outside -> two triangles.
void quad(TriMesh& m, int a, int b, int c, int d) {
  m.faces.push_back({a, b, c});
  m.faces.push_back({a, c, d});
}

// Ear clipping of a simple counter-clockwise polygon (indices into pts); O(n^2), for caps.
std::vector<std::array<int, 3>> ear_clip(const std::vector<Vector2d>& pts) {
  std::vector<int> idx(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) idx[i] = static_cast<int>(i);
  std::vector<std::array<int, 3>> out;
  const auto cross = [](const Vector2d& o, const Vector2d& a, const Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::size_t guard = 0;
  while (idx.size() > 3 && guard++ < 10 * pts.size() * pts.size()) {
    bool clipped = false;
    for (std::size_t k = 0; k < idx.size(); ++k) {
      const int i0 = idx[(k + idx.size() - 1) % idx.size()], i1 = idx[k], i2 = idx[(k + 1) % idx.size()];
      if (cross(pts[i0], pts[i1], pts[i2]) <= 0) continue;  // reflex or flat corner
      bool inside = false;
      for (int j : idx) {
        if (j == i0 || j == i1 || j == i2) continue;
        if (cross(pts[i0], pts[i1], pts[j]) >= 0 && cross(pts[i1], pts[i2], pts[j]) >= 0 &&
            cross(pts[i2], pts[i0], pts[j]) >= 0) {
          inside = true;
          break;
        }
      }
      if (inside) continue;
      out.push_back({i0, i1, i2});
      idx.erase(idx.begin() + static_cast<std::ptrdiff_t>(k));
      clipped = true;
      break;
    }
    if (!clipped) throw InputError("cannot triangulate the cross-section's end cap (is the outline simple?)");
  }
  if (idx.size() == 3) out.push_back({idx[0], idx[1], idx[2]});
  return out;
}
}  // namespace

TriMesh ellipsoid(double a, double b, double c, int segments, int rings) {
  require_positive(a, "ellipsoid a");
  require_positive(b, "ellipsoid b");
  require_positive(c, "ellipsoid c");
  need_count(segments, 3, "sphere segments");
  need_count(rings, 2, "sphere rings");
  need_size(2.0 * segments * rings, "this sphere");
  TriMesh m;
  m.vertices.emplace_back(0, 0, -c);  // south pole
  for (int i = 1; i < rings; ++i) {
    const double th = kPi * i / rings;  // from the south pole
    for (int j = 0; j < segments; ++j) {
      const double ph = 2 * kPi * j / segments;
      m.vertices.emplace_back(a * std::sin(th) * std::cos(ph), b * std::sin(th) * std::sin(ph), -c * std::cos(th));
    }
  }
  m.vertices.emplace_back(0, 0, c);  // north pole
  const int north = static_cast<int>(m.vertices.size()) - 1;
  const auto at = [&](int ring, int j) { return 1 + (ring - 1) * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) m.faces.push_back({0, at(1, j + 1), at(1, j)});
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < segments; ++j) quad(m, at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j));
  for (int j = 0; j < segments; ++j) m.faces.push_back({north, at(rings - 1, j), at(rings - 1, j + 1)});
  return m;
}

TriMesh sphere(double r, int segments, int rings) {
  require_positive(r, "sphere radius");
  return ellipsoid(r, r, r, segments, rings);
}

TriMesh box(double lx, double ly, double lz, double cell) {
  require_positive(lx, "box lx");
  require_positive(ly, "box ly");
  require_positive(lz, "box lz");
  require_positive(cell, "box cell size");
  const auto cells = [&](double a) { return std::max(1.0, std::ceil(a / cell - 1e-9)); };
  need_size(4.0 * (cells(lx) * cells(ly) + cells(ly) * cells(lz) + cells(lz) * cells(lx)), "this box");
  TriMesh m;
  // One lattice of vertices (i, j, k) over the box, shared by the faces that meet at an edge,
  // so the surface is closed by index as well as by position.
  const int n[3] = {static_cast<int>(cells(lx)), static_cast<int>(cells(ly)), static_cast<int>(cells(lz))};
  const double len[3] = {lx, ly, lz};
  std::map<std::array<int, 3>, int> lattice;
  const auto vertex = [&](const std::array<int, 3>& ijk) {
    const auto it = lattice.find(ijk);
    if (it != lattice.end()) return it->second;
    Vector3d p;
    for (int c = 0; c < 3; ++c) p[c] = ijk[c] == n[c] ? len[c] / 2 : -len[c] / 2 + len[c] * ijk[c] / n[c];
    m.vertices.push_back(p);
    return lattice[ijk] = static_cast<int>(m.vertices.size()) - 1;
  };
  // Each side: the fixed axis a at lattice index at, the axes u and v it spans (u x v outward).
  const auto side = [&](int a, int at, int u, bool u_forward, int v) {
    for (int j = 0; j < n[v]; ++j)
      for (int i = 0; i < n[u]; ++i) {
        const auto corner = [&](int di, int dj) {
          std::array<int, 3> ijk{};
          ijk[a] = at;
          ijk[u] = u_forward ? i + di : n[u] - i - di;
          ijk[v] = j + dj;
          return vertex(ijk);
        };
        quad(m, corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1));
      }
  };
  side(0, n[0], 1, true, 2);   // +x: u = +y, v = +z
  side(0, 0, 1, false, 2);     // -x: u = -y, v = +z
  side(1, n[1], 0, false, 2);  // +y: u = -x, v = +z
  side(1, 0, 0, true, 2);      // -y: u = +x, v = +z
  side(2, n[2], 0, true, 1);   // +z: u = +x, v = +y
  side(2, 0, 0, false, 1);     // -z: u = -x, v = +y
  return m;
}

TriMesh extrude(const CrossSection& section, double length, int segments_per_turn, int along) {
  require_positive(length, "extrusion length");
  need_count(along, 1, "extrusion segments along the length");
  need_size(2.0 * segments_per_turn * (along + 1), "this extrusion");
  const Polygon2 poly = section.discretise(segments_per_turn);
  const int n = static_cast<int>(poly.vertices.size());
  require(n >= 3 && section.area() > 0.0,
          "extrusion needs a cross-section with area (a zero-thickness plate cannot be extruded)");
  TriMesh m;
  // Section point (x, z) -> (x, y, z). A counter-clockwise outline in (x right, z up) is
  // counter-clockwise seen from -y, so the y = -L/2 cap keeps the outline's order and the side
  // quad (a, a + n, b + n, b) has normal dy (e_z, 0, -e_x): the outline's outward normal.
  for (int k = 0; k <= along; ++k) {
    const double y = -length / 2 + length * k / along;
    for (const auto& p : poly.vertices) m.vertices.emplace_back(p.x(), y, p.y());
  }
  for (int k = 0; k < along; ++k)
    for (int i = 0; i < n; ++i) {
      const int a = k * n + i, b = k * n + (i + 1) % n;
      quad(m, a, a + n, b + n, b);
    }
  const auto tris = ear_clip(poly.vertices);
  const int top = along * n;
  for (const auto& t : tris) {
    m.faces.push_back({t[0], t[1], t[2]});              // y = -L/2 cap
    m.faces.push_back({top + t[0], top + t[2], top + t[1]});  // y = +L/2 cap
  }
  return m;
}

TriMesh cylinder(double diameter, double length, int segments, int along) {
  return extrude(CrossSection::cylinder(diameter), length, segments, along);
}

TriMesh half_cylinder(double diameter, double length, int segments, bool curved_side_up, int along) {
  return extrude(CrossSection::half_cylinder(diameter, curved_side_up), length, segments, along);
}

TriMesh cone(double r, double h, int segments, int rings) {
  require_positive(r, "cone radius");
  require_positive(h, "cone height");
  need_count(segments, 3, "cone segments");
  need_count(rings, 1, "cone rings");
  need_size(2.0 * segments * (rings + 1), "this cone");
  TriMesh m;
  m.vertices.emplace_back(0, 0, -h / 2);  // base centre
  for (int i = 0; i < rings; ++i) {        // rings from the base rim up toward the apex
    const double f = 1.0 - double(i) / rings;
    for (int j = 0; j < segments; ++j) {
      const double ph = 2 * kPi * j / segments;
      m.vertices.emplace_back(r * f * std::cos(ph), r * f * std::sin(ph), -h / 2 + h * (1 - f));
    }
  }
  m.vertices.emplace_back(0, 0, h / 2);
  const int apex = static_cast<int>(m.vertices.size()) - 1;
  const auto at = [&](int i, int j) { return 1 + i * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) m.faces.push_back({0, at(0, j + 1), at(0, j)});
  for (int i = 0; i + 1 < rings; ++i)
    for (int j = 0; j < segments; ++j) quad(m, at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j));
  for (int j = 0; j < segments; ++j) m.faces.push_back({apex, at(rings - 1, j), at(rings - 1, j + 1)});
  return m;
}

TriMesh plate(double width, double length, double thickness, double alpha, double cell) {
  require_positive(thickness, "3D plate thickness");
  require(alpha >= 0.0 && alpha <= kPi, "plate angle must be in [0, 180] degrees");
  TriMesh m = box(width, length, thickness, cell);
  // Box width along x, thickness along z; turn about -y by alpha so its tangent is (cos a, 0, sin a).
  const Eigen::Matrix3d R = Eigen::AngleAxisd(-alpha, Vector3d::UnitY()).toRotationMatrix();
  for (auto& v : m.vertices) v = R * v;
  return m;
}
}  // namespace primitives

void write_stl(const TriMesh& mesh, const std::string& path) {
  write_file_atomic(path, [&](std::ostream& o) {
    char header[80] = {};
    std::strncpy(header, "binary STL written by grft", sizeof header - 1);
    o.write(header, sizeof header);
    const auto n = static_cast<std::uint32_t>(mesh.faces.size());
    o.write(reinterpret_cast<const char*>(&n), 4);
    for (const auto& f : mesh.faces) {
      const Eigen::Vector3d a = mesh.vertices.at(f[0]), b = mesh.vertices.at(f[1]), c = mesh.vertices.at(f[2]);
      const Eigen::Vector3d nrm = (b - a).cross(c - a);
      const Eigen::Vector3d u = nrm.norm() > 0 ? Eigen::Vector3d(nrm.normalized()) : Eigen::Vector3d::Zero();
      float buf[12];
      for (int k = 0; k < 3; ++k) {
        buf[k] = static_cast<float>(u[k]);
        buf[3 + k] = static_cast<float>(a[k]);
        buf[6 + k] = static_cast<float>(b[k]);
        buf[9 + k] = static_cast<float>(c[k]);
      }
      o.write(reinterpret_cast<const char*>(buf), sizeof buf);
      const std::uint16_t attr = 0;
      o.write(reinterpret_cast<const char*>(&attr), 2);
    }
  });
}

}  // namespace grft
