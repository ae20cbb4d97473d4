#pragma once
/// The DEM's stress resolved along the intruder's surface: the body cut into elements (2D:
/// pieces of the outline; 3D: the mesh's faces), and per sample of a run the force each element
/// felt. This is the truth an RFT law's per-element stress is compared with, element by element
/// (issue 35, "the truth per element"): it shows where superposition fails, not only by how much
/// the total does.
///
/// A contact belongs to the element nearest its surface point (body coordinates). A grain on an
/// edge or vertex shared by elements goes to one of them, as the RFT sum gives an edge's area to
/// one element; the elements' forces add up to the body's force in every sample (tested).
#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace grft {
class CrossSection;
struct TriMesh;
}  // namespace grft

namespace grft::dem {

struct IntrusionResult;
struct SegmentSummary;

struct SurfaceElements {
  int dim = 2;  ///< 2: outline pieces of a section through the slab; 3: mesh faces
  /// Body coordinates. 2D: the piece's ends as (x, 0, z), counter-clockwise; 3D: unused.
  std::vector<Eigen::Vector3d> a, b;
  std::vector<Eigen::Vector3d> centroid;  ///< body coordinates (m)
  std::vector<Eigen::Vector3d> normal;    ///< outward unit normal, body coordinates
  std::vector<double> area;               ///< 2D: the piece's length (m); 3D: its area (m^2)
  /// Per recorded sample, element-major: 3 force components (on the body, N; 2D: F_x, F_y, F_z
  /// per length l, as the body's force) and the centroid's mean depth below the settled
  /// surface over the sample's steps (m).
  std::vector<double> force, depth;

  std::size_t size() const { return area.size(); }
  std::size_t samples() const { return size() == 0 ? 0 : depth.size() / size(); }
  Eigen::Vector3d force_at(std::size_t sample, std::size_t e) const {
    const double* f = &force[3 * (sample * size() + e)];
    return {f[0], f[1], f[2]};
  }
  double depth_at(std::size_t sample, std::size_t e) const { return depth[sample * size() + e]; }
  /// 2D: the piece nearest a body-frame point (x, z). Linear in the pieces (a few hundred).
  std::size_t nearest_piece(double x, double z) const;
};

/// The outline of a section cut into pieces of at most max_length (m; > 0): each segment of
/// the discretised outline (arcs at about max_length per step) split into equal parts.
/// Throws InputError for a max_length that is not positive and finite.
SurfaceElements outline_elements(const CrossSection& section, double max_length);
/// The faces of a mesh, one element each.
SurfaceElements mesh_elements(const TriMesh& mesh);

/// One element's force over a window of samples.
struct ElementMean {
  Eigen::Vector3d force{0, 0, 0};  ///< mean (N)
  /// Block standard error of the mean (10 blocks); NaN with fewer than 20 samples.
  Eigen::Vector3d error{0, 0, 0};
  double depth = 0;                ///< the centroid's mean depth over the window (m)
};

/// The samples a segment's per-element means are taken over: a steady segment's steady window
/// [steady_from, end); a segment through depth (a press, an oblique motion) the samples whose
/// origin is within half_band (m) of the force-depth fit's middle depth, where the benchmark
/// compares the body's force; otherwise the whole segment.
std::vector<std::size_t> element_window(const IntrusionResult& r, const SegmentSummary& s, double half_band);

/// Per element, the mean over the given samples.
std::vector<ElementMean> element_means(const SurfaceElements& el, const std::vector<std::size_t>& samples);

}  // namespace grft::dem
