#pragma once
/// \file mesh/mesh_io.hpp
/// Reading, diagnosing, repairing and remeshing 3D surface meshes (grft::mesh, CGAL inside).
/// docs/meshes.md is the user's guide (units, checks, repairs, open surfaces, the JSON keys).
#include <string>
#include <vector>

#include "grft/error.hpp"
#include "grft/body/trimesh.hpp"

namespace grft::mesh {

/// Points closer than this fraction of the bounding box's diagonal are reported as near
/// duplicates (and merged by --merge-vertices with no tolerance given, and by --repair).
inline constexpr double kNearDuplicateRelative = 1e-6;
/// Points closer than this fraction are the same point written with rounding (a UV sphere's
/// pole, coordinates printed with a few digits fewer): always welded, and counted.
inline constexpr double kWeldRelative = 1e-12;
/// Pieces with less than this fraction of the total area are "small" for --drop-small with no
/// fraction given, and for --repair (which drops only small pieces that are open).
inline constexpr double kSmallPieceFraction = 1e-3;
/// --remesh keeps edges whose dihedral angle is sharper than this (degrees) by default.
inline constexpr double kFeatureAngleDeg = 30.0;
/// --remesh warns when the area changes by more than this fraction.
inline constexpr double kRemeshAreaWarning = 0.01;
/// --fill-holes warns when a patch's area exceeds its hole's flat span by more than this.
inline constexpr double kFillBulgeWarning = 0.05;
/// The wrap's alpha over its offset: the offset, the distance the wrap lies outside the input,
/// is the part that changes a clean body's force (by about 3 offset / size), CGAL's own default ratio.
inline constexpr double kWrapOffsetRatio = 30.0;
/// The wrap's default alpha, as a fraction of the box's diagonal (--wrap alone).
inline constexpr double kWrapRelative = 0.01;

struct MeshLoadOptions {
  double scale = 1.0;             ///< multiplies every coordinate (1e-3 for a millimetre file)
  bool unit_stated = false;       ///< the caller named the unit (no size warning then)
  // Repairs: each off unless asked for; `repair` switches on the safe set (merge_vertices at
  // kNearDuplicateRelative, split_non_manifold, drop_small for open pieces, drop_inner).
  bool repair = false;
  double merge_vertices = 0.0;    ///< > 0: merge points closer than this fraction of the box's diagonal
  double drop_small = 0.0;        ///< > 0: drop pieces with less than this fraction of the total area
  bool split_non_manifold = false;  ///< pair the faces around edges with > 2 faces by angle
  double fill_holes = 0.0;        ///< > 0: fill holes whose size is up to this fraction of their piece's (CGAL, faired)
  bool union_overlaps = false;    ///< unite closed pieces that overlap (CGAL corefinement)
  /// > 0: the last resort for any soup (self-intersecting, finned, open, overlapping): the
  /// surface is replaced by CGAL's 3D alpha wrap, alpha = wrap times the box's diagonal (the
  /// largest gap bridged), offset = alpha / kWrapOffsetRatio outside the input.
  double wrap = 0.0;
  bool open_surface = false;      ///< accept open pieces, oriented by the winding number; flags the result
  bool check_intersections = true;  ///< false: the light check, which skips self-intersection and overlap tests
  double remesh_size = 0.0;       ///< > 0: isotropic remeshing to this target edge length (m)
  int remesh_iterations = 3;
  double feature_angle_deg = kFeatureAngleDeg;  ///< remeshing keeps edges sharper than this
  bool progress = false;          ///< progress lines on stderr for large meshes
};

/// A problem found, with where it is.
struct MeshDefect {
  std::string kind;     ///< open, non_manifold_edge, self_intersection, overlap, inner_shell, cavity, inward,
                        ///< inconsistent_winding, non_orientable, near_duplicates, degenerate, small_piece,
                        ///< non_manifold_vertex
  int piece = -1;       ///< the piece (connected component) it is in, -1 for the whole mesh
  int other = -1;       ///< the second piece (overlap, inner_shell: the enclosing one)
  std::size_t count = 0;  ///< how many instances
  Eigen::Vector3d at = Eigen::Vector3d::Zero();  ///< a point of the first instance (m, after the scale)
  std::vector<long> faces;   ///< faces of the first instances, as numbered in the file (0-based)
  std::vector<long> lines;   ///< their lines in the file (text formats; 0 if unknown)
  bool blocking = false;     ///< the mesh is refused while it stands
  std::string message;       ///< one line
  std::string fix;           ///< the option that would help, or empty
};

/// A repair made, with its effect.
struct MeshRepair {
  std::string name;          ///< weld, merge_vertices, drop_degenerate, drop_duplicates, split_non_manifold,
                             ///< drop_small, fill_holes, union, drop_inner, orient, outward, orient_open, remesh
  std::string detail;
  std::size_t faces_before = 0, faces_after = 0;
  double area_before = 0, area_after = 0;       ///< m^2
  double volume_before = 0, volume_after = 0;   ///< m^3
};

/// One connected component.
struct PieceReport {
  std::size_t faces = 0;
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
  double area = 0, volume = 0;                  ///< volume as wound (signed)
  bool closed = false;
  std::size_t holes = 0, border_edges = 0, non_manifold_edges = 0;
  double largest_hole = 0;                      ///< its box diagonal (m)
  std::string role;  ///< body, inner_shell, cavity, open (accepted in open-surface mode), dropped
  double size() const { return (hi - lo).maxCoeff(); }
};

/// What was found and what was repaired.
struct MeshReport {
  std::string file, format;        ///< stl, obj, off, ply, memory
  std::size_t points_read = 0, polygons_read = 0;
  double scale = 1.0;
  bool unit_stated = false;
  std::vector<PieceReport> pieces;   ///< of the mesh as read (after welding)
  std::vector<MeshDefect> defects;   ///< all of them, blocking or not
  std::vector<MeshRepair> repairs;   ///< in the order made
  bool accepted = false;
  bool open_surface = false;         ///< accepted in open-surface mode: flag every result
  bool intersections_checked = false;
  std::size_t vertices = 0, faces = 0;  ///< of the result
  double area = 0, volume = 0;          ///< of the result (m^2, m^3)
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();  ///< bounding box of the result (m)
  std::vector<std::string> warnings;    ///< the unit hint, remeshing's change of area, open-surface mode
  double seconds = 0;                   ///< wall time of reading and checking
  double size() const { return (hi - lo).maxCoeff(); }  ///< the box's largest extent (m)
  std::string summary() const;          ///< several lines, for `grft mesh check`
  std::string json() const;             ///< the same as JSON (keys in docs/meshes.md)
  bool has(const std::string& kind) const;
};

/// A mesh refused: the message names the defects; report() holds all of them.
class MeshError : public InputError {
 public:
  MeshError(const std::string& what, MeshReport report) : InputError(what), report_(std::move(report)) {}
  const MeshReport& report() const { return report_; }

 private:
  MeshReport report_;
};

/// The body sizes (m) a mesh in metres plausibly has: 1 mm to 5 m. A body outside them whose
/// unit was not given is most likely in another unit (a millimetre CAD export read as metres
/// is 1000 times too large): size_warning says so, and the CLI prints it.
inline constexpr double kPlausibleSize[2] = {1e-3, 5.0};
/// A one-line warning when rep.size() is outside kPlausibleSize, else empty.
std::string size_warning(const MeshReport& rep);
/// The factor to metres of a length unit: m, cm, mm or in (InputError otherwise).
double unit_scale(const std::string& unit);

/// Reads STL (ASCII or binary), OBJ, OFF or PLY by extension (STL, OFF and OBJ by grft itself,
/// so that errors name the line or facet), diagnoses it (MeshReport: pieces, holes,
/// non-manifold edges, winding, near-duplicate points, degenerate faces, self-intersections,
/// overlapping pieces, inner shells and cavities), makes the repairs asked for, and returns the
/// body: closed, consistently and outward wound, inner shells and cavities left out. Throws
/// MeshError (an InputError) with the report when a blocking defect remains, InputError for an
/// unreadable file.
TriMesh load_mesh(const std::string& path, const MeshLoadOptions& opt = {}, MeshReport* report = nullptr);

/// Writes a mesh by extension: .stl (binary, float32), .obj or .off (text, full precision),
/// atomically (the file appears whole or not at all). InputError for another extension, and
/// for an STL whose float32 rounding would make the body read back refused (nothing written).
void write_mesh(const TriMesh& mesh, const std::string& path);

/// Checks (and repairs) an in-memory mesh the same way.
TriMesh check_mesh(const TriMesh& in, const std::string& name, const MeshLoadOptions& opt = {},
                   MeshReport* report = nullptr);

}  // namespace grft::mesh
