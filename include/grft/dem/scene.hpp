#pragma once
/// \file dem/scene.hpp
/// The paper's DEM scenes on a reduced domain: a settled bed, a plate or rod dragged through
/// it, and what is measured (Ding, Gravish & Goldman, PRL 2011, "Experiment and simulation",
/// "Plates as differential elements", footnote 2).
///
/// The reduced domain: the bed is periodic along the intruder's long axis (y) and only a few
/// grain diameters thick there (plane strain: the intruder spans the period, so the force per
/// unit length is that of a long intruder without end effects); it is as long (x) and deep (z)
/// as the flow needs. Forces reported for a length l are (force in the slab) * l / ly.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "grft/dem/stats.hpp"
#include "grft/dem/world.hpp"

namespace grft {
class CrossSection;
}

namespace grft::dem {

/// The paper's particle diameter PD = 3.2 mm, the unit of its scene sizes.
inline constexpr double kPD = 3.2e-3;

/// Progress of a long run: fraction done in [0, 1] and a one-line status.
using Progress = std::function<void(double fraction, const std::string& status)>;

struct BedConfig {
  GrainSpec grains;
  ContactLaw law;
  Numerics numerics;
  double lx = 64 * kPD;         ///< length along the motion (m)
  double ly = 5 * kPD;          ///< thickness along the periodic axis (m)
  double depth = 26 * kPD;      ///< fill height before settling (m)
  double target_fraction = 0.62;
  std::uint64_t seed = 1;
  double settle_speed = 5e-3;   ///< settled when the rms grain speed falls below this (m/s)
  double settle_min_time = 0.05;
  double settle_max_time = 2.0;
  double gravity = 9.81;        ///< m/s^2 along -z (a medium's: planetary regolith settles under its own)
  bool periodic_y = true;       ///< false: walls at y = 0 and y = ly (a 3D bed for mesh intruders)
  /// Sleeping grains in the runs on this bed (World::set_sleep; off by default; never while the
  /// bed settles). Part of a sweep's identity when on.
  SleepRule sleep;
  void validate() const;
};

struct BedReport {
  std::size_t grains = 0;
  int overlap_iterations = 0;
  double overlap_residual = 0;   ///< largest overlap / d_small after overlap removal
  double settle_time = 0;        ///< simulated (s)
  double rms_speed = 0;          ///< at the end of settling (m/s)
  double surface_z = 0;          ///< settled free surface (m): where the fraction profile halves
  double bulk_fraction = 0;      ///< measured between 3 PD above the floor and 3 PD below the surface
  double wall_seconds = 0;
};

/// Random placement at the target fraction in lx * ly * depth, overlap removal (iterated
/// pair-wise push-apart until the largest overlap is below 1e-3 d_small), then settling under
/// gravity until the rms speed is below settle_speed. Throws SimulationError if overlap
/// removal or settling does not converge.
World prepare_bed(const BedConfig& cfg, BedReport& report, const Progress& progress = {});

/// Volume-fraction profile: exact sphere volume in horizontal slices [z_k, z_k + dz) over the
/// whole box area, per slice volume.
std::vector<double> fraction_profile(const World& w, double dz, double zmax);
/// The free surface: the highest z where the profile (slices of 0.25 d_small) falls to half
/// the bulk fraction (linear interpolation). Writes the bulk fraction.
double free_surface(const World& w, double& bulk_fraction);

struct DragConfig {
  double speed = 0.1;                ///< m/s, along +x
  double depth = 12.5 * kPD;         ///< centre below the settled surface (m)
  double travel = 20 * kPD;          ///< distance dragged (m)
  double start_gap = 6 * kPD;        ///< left wall to the intruder's rear at the start (m)
  double sample_travel = 0.05 * kPD; ///< travel per recorded sample (m)
  double length = 31.3 * kPD;        ///< intruder length l the reported forces are scaled to (m)
  bool flow_field = true;
  double flow_cell = 1.9 * kPD;      ///< paper: 1.9 PD cells
  int flow_snapshots = 4;            ///< paper: four instants ...
  double flow_spacing = 0.3 * kPD;   ///< ... 0.3 PD of travel apart
  double effective_density = 1530;   ///< rho_e of W = rho_e g l A (kg/m^3)
  std::string snapshot_vtk;          ///< if set: the grains at the end, as legacy VTK (ParaView)
  /// Local surface stress on the intruder's leading surface in this many bins of alpha over
  /// [0, 180] deg (0: off), each corrected to the reference depth `depth` by depth / z (paper:
  /// "the stresses on the intruders were corrected ... assuming linear dependence on depth").
  int surface_bins = 0;
  void validate() const;
};

/// The up-flow region of the paper's footnote 2.
struct FlowField {
  double cell = 0;
  int nx = 0, nz = 0;
  double x0 = 0, z0 = 0;                 ///< lower-left corner, relative to the intruder origin
  std::vector<double> vx, vz;            ///< mean velocities per cell (NaN: empty), row-major in x
  std::vector<int> count;
  double area = 0;                       ///< A: cells with v_x > 0.1 V and v_z > 0 (m^2)
  double weight = 0;                     ///< W = rho_e g l A (N), l = DragConfig::length
  double psi = 0;                        ///< mean flow angle atan2(v_z, v_x) over A (rad)
};

/// Local stresses on the intruder's surface, per bin of the local tangent angle alpha
/// (outward normal n = (sin a, -cos a) on the leading side), at the reference depth.
struct SurfaceStress {
  std::vector<double> alpha_deg;           ///< bin centres
  std::vector<double> sigma, tau;          ///< Pa, steady-window means (NaN: no surface there)
  std::vector<double> sigma_err, tau_err;  ///< standard errors (10 block means)
  std::vector<double> area;                ///< surface area in the bin (m^2, in the slab)
};

struct DragResult {
  std::string intruder;
  std::vector<double> travel;                   ///< m, per sample
  std::vector<double> lead_fx, lead_fz, trail_fx, trail_fz, edge_fx, edge_fz;  ///< N per length l, per sample
  std::size_t steady_from = 0;                  ///< first steady sample (MSER on the drag)
  BlockMean fx, fz;                             ///< total force per length l, steady window
  BlockMean lead_x, lead_z;                     ///< leading face only
  double drift = 0;                             ///< relative change of the drag -F_x across the window (> 0: growing)
  FlowField flow;
  SurfaceStress surface;
  std::size_t grains = 0, removed = 0;
  double max_overlap = 0;                       ///< largest overlap / d_small during the drag
  double wall_seconds = 0, particle_steps_per_second = 0;
  SleepReport sleep;  ///< sleeping grains in the run (World::set_sleep), at its end
  long steps = 0;
};

/// Where and how long drag() drags: the intruder's start (world x, z of its origin: its rear
/// start_gap from the left wall, its centre `depth` below the surface), the steps per recorded
/// sample and the number of samples. Throws InputError if the intruder would come within 2
/// grain diameters of the floor or, after its travel, of the far wall. The LAMMPS export places
/// its intruder with the same plan.
struct DragPlan {
  Eigen::Vector2d start{0.0, 0.0};
  long per_sample = 0;
  std::size_t samples = 0;
};
DragPlan plan_drag(const World& bed, double surface_z, const Intruder& intruder, const DragConfig& cfg);

/// From the recorded series (travel and the six force columns, >= 20 samples): the steady
/// window (MSER-5 on the total drag), block means of the total and leading-face forces and the
/// drift. What drag() does after its run, and what an imported LAMMPS series gets.
void summarise_series(DragResult& r);

/// Removes the grains that overlap the intruder at its current position (centre inside the
/// outline, or closer to it than the grain's radius): what inserting a rigid body into a
/// settled bed does. Returns how many were removed.
std::size_t remove_overlapping(Grains& grains, const Intruder& intruder);

/// Drags `section` (placed with its centre at the configured depth below the bed's surface)
/// through a copy of the bed. Grains overlapping the intruder at insertion are removed. For a
/// plate, pass the plate's leading normal (sin a, -cos a) to separate the leading side.
DragResult drag(const World& bed, double surface_z, const CrossSection& section,
                const Eigen::Vector2d& leading_normal, const DragConfig& cfg,
                const Progress& progress = {});

/// Plate stresses from a drag of a plate of width w at angle alpha (rad): sigma = -f.n,
/// tau = f.t over the leading side, f = F_lead / (w l), with their standard errors.
struct PlateStress {
  double sigma, sigma_err, tau, tau_err;
};
PlateStress plate_stress(const DragResult& r, double alpha, double width, double length);

/// Writes the grains as a legacy-VTK point cloud (POLYDATA: radius, velocity, angular
/// velocity, id), atomically; the intruder, if any, as field data (its x, z position).
void write_grains_vtk(const std::string& path, const World& w);

/// A copy of a world (same grains, box, law, numerics, sleep rule; no intruder; all awake).
World copy_world(const World& w);

}  // namespace grft::dem
