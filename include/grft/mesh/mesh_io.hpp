#pragma once
/// \file mesh/mesh_io.hpp
/// Reading, checking, repairing and remeshing 3D surface meshes (grft::mesh, CGAL inside).
#include <string>

#include "grft/trimesh.hpp"

namespace grft::mesh {

struct MeshLoadOptions {
  double scale = 1.0;         ///< multiplies every coordinate (1e-3 for a millimetre file)
  double remesh_size = 0.0;   ///< > 0: isotropic remeshing to this target edge length (m)
  int remesh_iterations = 3;
};

/// What was found and what was repaired.
struct MeshReport {
  std::string format;              ///< stl, obj, off, ply
  std::size_t points_read = 0, polygons_read = 0;
  std::size_t duplicate_points_merged = 0;  ///< by CGAL's polygon-soup repair
  std::size_t polygons_removed = 0;         ///< degenerate or duplicate polygons dropped by the repair
  bool reoriented = false;                  ///< faces were not consistently oriented; fixed
  bool non_manifold_split = false;          ///< non-manifold vertices were duplicated to orient
  bool flipped_outward = false;             ///< the closed surface pointed inward; reversed
  std::size_t degenerate_faces = 0;         ///< zero-area triangles left (carry no force)
  bool remeshed = false;
  std::size_t vertices = 0, faces = 0;      ///< of the result
  double area = 0, volume = 0;              ///< of the result (m^2, m^3)
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();  ///< bounding box of the result (m)
  double size() const { return (hi - lo).maxCoeff(); }  ///< the box's largest extent (m)
  std::string summary() const;              ///< several lines, for `grft mesh check`
};

/// The body sizes (m) a mesh in metres plausibly has: 1 mm to 5 m. A body outside them whose
/// unit was not given is most likely in another unit (a millimetre CAD export read as metres
/// is 1000 times too large): size_warning says so, and the CLI prints it.
inline constexpr double kPlausibleSize[2] = {1e-3, 5.0};
/// A one-line warning when rep.size() is outside kPlausibleSize, else empty.
std::string size_warning(const MeshReport& rep);
/// The factor to metres of a length unit: m, cm, mm or in (InputError otherwise).
double unit_scale(const std::string& unit);

/// Reads STL (ASCII or binary), OBJ, OFF or PLY by extension (OFF and OBJ are read by grft
/// itself, line by line: CGAL 5.5's OFF scanner misbehaves on malformed colour, texture and
/// index data, and its OBJ reader stops without saying where; grft's errors name the line);
/// repairs the polygon soup (merges
/// duplicate points, drops degenerate and duplicate polygons), orients it consistently,
/// triangulates, checks, orients outward and optionally remeshes. Throws InputError, naming the
/// file, for: an unreadable or empty file, garbage, non-finite coordinates, a surface that is
/// open (n border edges) or self-intersecting (n pairs of faces), or a scale that is not > 0.
TriMesh load_mesh(const std::string& path, const MeshLoadOptions& opt = {}, MeshReport* report = nullptr);

/// Checks (and repairs) an in-memory mesh the same way.
TriMesh check_mesh(const TriMesh& in, const std::string& name, const MeshLoadOptions& opt = {},
                   MeshReport* report = nullptr);

}  // namespace grft::mesh
