#pragma once
/// \file body/trimesh.hpp
/// Triangle meshes as plain arrays, and the 3D primitives grft builds without CGAL.
/// Body frame: x forward, y along the long axis of rods, z up; every primitive is centred on
/// the centre of its bounding box. Faces are counter-clockwise seen from outside (outward normals).
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "grft/plane/section.hpp"

namespace grft {

/// The largest coordinate magnitude (m) a body's vertex may have: 1000 km. No body grft can
/// model is larger, and a coordinate beyond it is a unit or file error (a millimetre mesh read
/// as kilometres, a corrupt vertex at 1e308 whose face areas overflow); Surface and the mesh
/// readers refuse it, naming the vertex.
inline constexpr double kMaxCoordinate = 1e6;

struct TriMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> faces;
  /// Enclosed volume by the divergence theorem (> 0 for a closed, outward mesh).
  double volume() const;
  double area() const;
};

/// The precision of the mesh's coordinates (m): 2^-24 of the largest |coordinate| when every
/// coordinate is exactly a float (an STL's, or MuJoCo's, vertices: float32 rounding of the
/// source), else 0 (double data: the laws' own tolerances suffice). Faces within their
/// normal_slack of a tie (parallel to the motion, vertical) are taken at the tie, so that the
/// rounding cannot flip them (docs/meshes.md, "Float32 meshes").
double coordinate_precision(const TriMesh& mesh);
/// A bound on the error of the unit normal of the triangle (a, b, c) whose vertices are each
/// off by up to eps per coordinate: eps times the perimeter over the area (twice the first-order
/// bound sqrt(3) eps (|ab| + |ac|) / (2 A), and at least it for every triangle). 0 when eps is 0
/// or the area is.
double normal_slack(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, double eps);

/// Writes the mesh as binary STL (float32 coordinates, facet normals from the vertices),
/// atomically; for other tools (MuJoCo, ParaView, CAD). Throws Error if the file cannot be written.
void write_stl(const TriMesh& mesh, const std::string& path);

/// Largest element count a primitive or a discretisation may produce (about 2 GB of element
/// arrays); asking for more is an InputError, not an out-of-memory crash.
inline constexpr double kMaxElements = 1e7;

/// Primitives. Resolution arguments are segment counts (>= 3 around, >= 1 along).
namespace primitives {
/// Sphere of radius r: `segments` around the z axis, `rings` from pole to pole (UV sphere,
/// 2 * segments * (rings - 1) triangles, vertices on the sphere).
TriMesh sphere(double r, int segments, int rings);
/// Ellipsoid with semi-axes (a, b, c) along (x, y, z): a scaled UV sphere.
TriMesh ellipsoid(double a, double b, double c, int segments, int rings);
/// Box of size (lx, ly, lz); each face split into a grid of squares of side about `cell`
/// (at least 1 per edge), two triangles each.
TriMesh box(double lx, double ly, double lz, double cell);
/// Extrusion of a cross-section (in the x-z plane) along y over `length`, with flat end caps
/// (ear-clipped). `segments_per_turn` discretises curved outlines; `along` splits the length.
TriMesh extrude(const CrossSection& section, double length, int segments_per_turn, int along = 1);
/// Finite cylinder with caps, axis along y (a rod): extrude(cylinder(d)).
TriMesh cylinder(double diameter, double length, int segments, int along = 1);
/// Half cylinder along y, curved side up (or down).
TriMesh half_cylinder(double diameter, double length, int segments, bool curved_side_up = true, int along = 1);
/// Cone with its axis along z, apex up, base radius r, height h, with a base cap.
TriMesh cone(double r, double h, int segments, int rings = 8);
/// Thin plate: width w in the x-z plane at tangent angle alpha, length l along y, thickness t > 0.
TriMesh plate(double width, double length, double thickness, double alpha, double cell);
}  // namespace primitives

}  // namespace grft
