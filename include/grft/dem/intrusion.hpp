#pragma once
/// \file dem/intrusion.hpp
/// Any intruder, any motion in the slab: a cross-section (dem/intruder.hpp) started at a depth
/// and moved through a settled bed by a list of segments, each a constant velocity in the xz
/// plane and a constant angular velocity about y for a duration (a press, then a drag; a
/// vertical penetration; an oblique intrusion; a wheel section turning with slip). What is
/// measured: the force and torque series, and per segment either steady-state statistics (the
/// MSER window, block means, drift and whether a trend remains) or, where the depth changes,
/// the force against depth with its slope (stress per unit depth times the loaded width).
///
/// The bed can be sized for the scene (size_scene): its length and fill height follow from the
/// intruder's extent, its start depth and the region it sweeps, with the margins named below.
#include <Eigen/Core>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "grft/dem/scene.hpp"
#include "grft/dem/stats.hpp"
#include "grft/dem/surface_elements.hpp"
#include "grft/dem/world.hpp"

namespace grft {
class CrossSection;
}

namespace grft::dem {

/// Margins of a scene sized for its intruder, in mean grain diameters d or body sizes (the
/// larger applies), measured from the region the body sweeps:
///   behind (against the horizontal motion): kBehindGrains d or one body width;
///   ahead (after the travel): kAheadDepths times the deepest bottom depth (the failure wedge in
///     front of a dragged body reaches the surface about that far ahead), kAheadGrains d at least;
///   below the deepest bottom: kBelowWidths body widths (the pressure bulb under a footing), or
///     kBelowGrains d;
/// and the wall or floor never closer than kWallGrains d to the body at any time (checked).
inline constexpr double kBehindGrains = 6.0;
inline constexpr double kAheadDepths = 2.5;
inline constexpr double kAheadGrains = 8.0;
inline constexpr double kBelowWidths = 1.5;
inline constexpr double kBelowGrains = 8.0;
inline constexpr double kWallGrains = 2.0;
/// A motion whose net horizontal displacement is below this fraction of the body's width is "in
/// place" (a press, a rotation): the body starts in the middle of the bed, and a sized bed gives
/// it on both sides the larger of the margin behind and its deepest bottom depth.
inline constexpr double kInPlaceFraction = 0.5;
/// A segment whose body-origin depth changes by at least this many mean grain diameters gets
/// a force-against-depth fit; others get steady-state statistics.
inline constexpr double kDepthFitGrains = 2.0;

struct MotionSegment {
  Eigen::Vector2d velocity{0.0, 0.0};  ///< m/s in the xz plane
  double omega = 0.0;                  ///< rad/s about +y (intruder.hpp's sense)
  double duration = 0.0;               ///< s
};

struct IntrusionConfig {
  std::vector<MotionSegment> motion;
  double depth = 0.0;        ///< body origin below the settled surface at the start (m); < 0: above it
  double start_x = std::numeric_limits<double>::quiet_NaN();  ///< world x of the origin; NaN: placed by the plan
  double angle = 0.0;        ///< initial rotation about +y (rad)
  /// Steps per recorded sample; 0: the time to travel 0.05 PD at the fastest speed of any
  /// body point (translation plus omega times the bounding radius).
  long sample_steps = 0;
  double length = 31.3 * kPD;  ///< the intruder length l the forces are reported for (m)
  Eigen::Vector2d leading_normal{0.0, 0.0};  ///< plates: see Intruder::leading_normal
  bool record_contacts = false;              ///< keep the contacts of each step for the hooks
  /// Closest approach allowed to a wall or the floor (m); NaN: kWallGrains mean grain diameters.
  double wall_margin = std::numeric_limits<double>::quiet_NaN();
  /// Multiplies the sizing margins (behind, ahead, below, and the sides in 3D) of size_scene and
  /// of the planned start: the convergence knob of a sized bed (scripts/dem-convergence --scene);
  /// in [0.25, 10]. The wall check keeps its own minimum.
  double margin_scale = 1.0;
  std::string snapshot_vtk;                  ///< if set: the grains at the end (legacy VTK)
  /// > 0: record the force on each piece of the outline, pieces at most this long (m), in
  /// IntrusionResult::elements (surface_elements.hpp); 0: off.
  double element_size = 0.0;
  /// Throws InputError naming the segment and the problem (no segment, a non-finite or
  /// > 2 m/s speed, |omega| > 500 rad/s, a non-positive duration, a bad start).
  void validate() const;
  /// Total displacement and rotation of the motion.
  Eigen::Vector2d displacement() const;
  double rotation() const;
};

/// Force against depth over a segment (samples with the body wholly below the surface):
/// F = intercept + slope * depth for each component, from block means (stats.hpp).
struct DepthFit {
  LineFit fx, fz;
  double depth_from = 0, depth_to = 0;  ///< the fitted range of the origin's depth (m)
  /// The same fits in depth - depth_mid (depth_mid the middle of the range): their intercepts
  /// are the forces at depth_mid with their own errors.
  LineFit fx_mid, fz_mid;
  double depth_mid = 0;
};

struct SegmentSummary {
  std::size_t first = 0, end = 0;   ///< its samples [first, end)
  bool depth_varying = false;       ///< the depth changes by >= kDepthFitGrains d: see `fit`
  bool has_stats = false;           ///< enough samples (>= 20) for the statistics below
  // Steady-state statistics (meaningful when !depth_varying):
  std::size_t steady_from = 0;      ///< first steady sample (MSER-5 on the resisting force)
  BlockMean fx{}, fz{}, torque{};   ///< over [steady_from, end)
  BlockMean fy{}, mx{}, mz{};       ///< mesh intruders only
  double drift = 0;                 ///< relative change of the resisting force across the window
  /// No significant trend: the slope of the resisting force against time over the window is
  /// within 2 standard errors of 0 (block_line_fit). False: the run is too short to be steady.
  bool steady = false;
  DepthFit fit;                     ///< force against depth (when depth_varying and submerged)
  bool has_fit = false;
  std::string note;                 ///< why a statistic is missing, or that no steady state was reached
};

struct IntrusionResult {
  std::string intruder;
  /// Per sample: at its end, the time (s), the origin's world x and z (m) and the angle (rad);
  /// over its steps, the mean depth of the origin and of the body's top below the surface (m;
  /// top_depth > 0: wholly submerged) and the mean forces on the intruder per length l (N) and
  /// torque M_y about the body origin (N m per length l).
  std::vector<double> time, x, z, angle, depth, top_depth;
  std::vector<double> lead_fx, lead_fz, trail_fx, trail_fz, edge_fx, edge_fz, torque;
  std::vector<int> segment;                 ///< per sample, its motion segment
  /// Mesh intruders (3D): per sample F_y and the torque's x and z about the body origin, with
  /// lead_fx, lead_fz holding F_x, F_z and torque M_y (trail and edge zero); empty otherwise.
  std::vector<double> fy, mx, mz;
  std::vector<double> y;                    ///< mesh intruders: the origin's world y at the sample end
  std::vector<SegmentSummary> segments;
  std::size_t grains = 0, removed = 0;
  double surface_z = 0;
  double max_overlap = 0;
  double wall_seconds = 0, particle_steps_per_second = 0;
  SleepReport sleep;  ///< sleeping grains in the run (World::set_sleep), at its end
  /// Per sample, the force on each surface element (empty unless the config asked for them).
  SurfaceElements elements;
  long steps = 0, per_sample = 0;
  double fx_at(std::size_t s) const { return lead_fx[s] + trail_fx[s] + edge_fx[s]; }
  double fz_at(std::size_t s) const { return lead_fz[s] + trail_fz[s] + edge_fz[s]; }
};

/// Called after every step (with the steps done so far) and after every sample (with its index).
struct IntrusionHooks {
  std::function<void(const World&, long done)> step;
  std::function<void(std::size_t sample)> sample;
};

/// A bed for the scene: its length and fill height, where the origin starts, and a report of
/// how each follows from the margins above (metres and grain diameters).
struct SceneSize {
  double lx = 0, fill_depth = 0;  ///< m
  double start_x = 0;             ///< world x of the body origin at the start
  double surface_z = 0;           ///< the surface height the plan assumed (fill minus one grain)
  std::string report;
};
SceneSize size_scene(const CrossSection& section, const IntrusionConfig& cfg, const GrainSpec& grains);

/// Where the origin starts in a bed whose surface is at surface_z: cfg.start_x, or behind the
/// swept region by the margin; throws InputError naming the wall or floor and the fix if the
/// body would come within the wall margin of one at any time of the motion (checked at every
/// segment end, and at the bounding circle when turning).
Eigen::Vector2d plan_start(const World& bed, double surface_z, const Intruder& body, const IntrusionConfig& cfg);
/// The same for a bed not prepared yet (its box, grains and expected surface): the check a
/// command runs before it spends minutes on a bed.
Eigen::Vector2d plan_start(const Box& box, const GrainSpec& grains, double surface_z, const Intruder& body,
                           const IntrusionConfig& cfg);

/// A section placed in a copy of a bed, ready to run (what intrude() runs, and what an export to
/// another engine writes): the grains it overlapped removed, the body at its start (plan_start),
/// and the sampling plan.
struct SectionScene {
  World world;
  Eigen::Vector2d start{0.0, 0.0};  ///< world (x, z) of the origin
  double angle = 0.0;               ///< rad, about +y
  long per_sample = 0;
  std::vector<long> samples;        ///< per motion segment
  std::size_t removed = 0;
};
SectionScene place_section(const World& bed, double surface_z, const CrossSection& section, const IntrusionConfig& cfg);

/// Runs the motion through a copy of the bed (grains overlapping the body at insertion are
/// removed) and summarises every segment. Throws InputError for a bad configuration,
/// SimulationError if a check of the DEM fails.
IntrusionResult intrude(const World& bed, double surface_z, const CrossSection& section, const IntrusionConfig& cfg,
                        const Progress& progress = {}, const IntrusionHooks& hooks = {});

/// The statistics of the samples [s.first, s.end) of a segment moving as m (what intrude()
/// does after its run); grain_d is the mean grain diameter. `resist`, if given, is the
/// resisting force per sample of the segment (a 3D motion's -F.v/|v|); else it follows from m.
void summarise_segment(const IntrusionResult& r, const MotionSegment& m, double grain_d, SegmentSummary& s,
                       const std::vector<double>* resist = nullptr);

/// A mesh intruder's motion segment: velocity and angular velocity in 3D (world frame).
struct MeshMotionSegment {
  Eigen::Vector3d velocity{0.0, 0.0, 0.0};
  Eigen::Vector3d omega{0.0, 0.0, 0.0};
  double duration = 0.0;
};

struct MeshIntrusionConfig {
  std::vector<MeshMotionSegment> motion;
  double depth = 0.0;  ///< body origin below the settled surface at the start (m); < 0: above it
  double start_x = std::numeric_limits<double>::quiet_NaN();  ///< NaN: behind the swept region by the margin
  double start_y = std::numeric_limits<double>::quiet_NaN();  ///< NaN: the middle of the bed
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();   ///< body to world at the start
  long sample_steps = 0;      ///< 0: 0.05 PD of travel of the fastest body point per sample
  double wall_margin = std::numeric_limits<double>::quiet_NaN();  ///< NaN: kWallGrains grain diameters
  double margin_scale = 1.0;  ///< as IntrusionConfig::margin_scale
  std::string snapshot_vtk;
  bool record_elements = false;  ///< record the force on each face in IntrusionResult::elements
  void validate() const;
};

/// A 3D bed with walls on every side for a mesh intruder: length (x) and width (y) from the
/// region the body sweeps with the margins above (behind, ahead, and on each side kBehindGrains
/// d or one body width along x), the fill height from the deepest point and kBelowWidths. The
/// body's extent is that of its turned vertices on each axis (a long plate across the motion
/// gets a bed as wide as the plate plus the margins, not one sized by its bounding sphere); a
/// motion that turns the body takes the bounding sphere.
SceneSize size_mesh_scene(const TriMesh& mesh, const MeshIntrusionConfig& cfg, const GrainSpec& grains, double& ly);

/// A mesh intruder placed in a copy of a bed, ready to run (what intrude_mesh() runs, and what
/// an export to another engine writes): the grains it overlapped removed, the body at its start
/// pose, and the sampling plan (steps per sample, whole samples per segment).
struct MeshScene {
  World world;
  Eigen::Vector3d start = Eigen::Vector3d::Zero();            ///< world position of the origin
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();     ///< body to world at the start
  long per_sample = 0;
  std::vector<long> samples;  ///< per motion segment
  std::size_t removed = 0;
  double swept_top = 0;       ///< highest z the body's extent reaches over the motion (m)
};
/// Throws as intrude_mesh() does for a periodic bed, a bad configuration or a body too close to
/// a wall or the floor.
MeshScene place_mesh(const World& bed, double surface_z, const TriMesh& mesh, const std::string& name,
                     const MeshIntrusionConfig& cfg);

/// The highest z of the mesh's vertices at a pose (world frame).
double mesh_top_z(const TriMesh& mesh, const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation);
/// Appends one sample of a mesh intrusion to res's series (F_x, F_z in lead_fx, lead_fz; M_y in
/// torque; trail and edge zero).
void push_mesh_sample(IntrusionResult& res, int segment, double time, const Eigen::Vector3d& position,
                      const Eigen::Matrix3d& start_rotation, const Eigen::Matrix3d& rotation, double depth,
                      double top_depth, const Eigen::Vector3d& force, const Eigen::Vector3d& torque);
/// The per-segment statistics of a mesh intrusion's series (res.segment numbers the samples;
/// the resisting force is -F.v/|v|, or -M.w/|w| for a rotation in place): res.segments.
void summarise_mesh_segments(IntrusionResult& res, const MeshIntrusionConfig& cfg, double grain_d);

/// Runs a mesh intruder through a copy of a bed with walls in y (grains inside it or touching
/// it at insertion are removed); statistics per segment as intrude() gives them, with the 3D
/// force and torque. Throws InputError for a periodic bed, a bad configuration or a body that
/// would come within the wall margin of a wall or the floor.
IntrusionResult intrude_mesh(const World& bed, double surface_z, const TriMesh& mesh, const std::string& name,
                             const MeshIntrusionConfig& cfg, const Progress& progress = {});

}  // namespace grft::dem
