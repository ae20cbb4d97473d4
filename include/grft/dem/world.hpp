#pragma once
/// \file dem/world.hpp
/// A small soft-sphere DEM: spheres in a box that is periodic along y (the long axis of the
/// plate or rod) or walled there (3D beds), with frictionless walls at x = 0, x = lx and z = 0,
/// gravity along -z, the contact law of dem/contact.hpp (the paper's by default; Hertz from a
/// material, a tangential history spring), and one rigid intruder, moved kinematically (its
/// velocity and angular velocity may change between steps): a long prism spanning the periodic
/// axis, moving in the xz plane (dem/intruder.hpp), or a closed triangle mesh moving in 3D
/// (dem/mesh_intruder.hpp). A prism run is plane strain: forces per unit length are exact for a
/// plate of any length l (times l).
///
/// Integration: velocity Verlet (half kick, drift, forces at the new positions, half kick);
/// the velocity-dependent forces (damping, friction) see the velocity predicted at the full
/// step, v_half + (dt/2) a_old, which keeps them second order in dt (with the half-step
/// velocity, as LAMMPS uses, the contact time is first order: 1e-3 off at dt = t_c / 40).
/// Every grain rotates (solid spheres, I = 2/5 m r^2).
/// Neighbours: a Verlet list with a skin, built from a cell grid and rebuilt when the largest
/// grain displacement plus the intruder's displacement since the last build exceeds half the
/// skin; grains are re-ordered by cell at each build for locality. Forces: half list, one
/// force buffer per thread (no atomics), reduced after the pair loop. The step allocates
/// nothing once the lists have grown to size.
///
/// Every step checks the largest overlap against a bound (relative to the smaller diameter)
/// and that positions and forces stay finite; a failed check throws SimulationError naming
/// the check, the step and a fix.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "grft/dem/contact.hpp"
#include "grft/dem/intruder.hpp"
#include "grft/dem/mesh_intruder.hpp"
#include "grft/error.hpp"

namespace grft {
class CrossSection;
}

namespace grft::dem {

/// A DEM check failed during a run (overlap bound, non-finite value, grain inside intruder).
class SimulationError : public Error {
 public:
  using Error::Error;
};

/// The grains: spheres of two diameters mixed by number (the paper's glass beads by default;
/// d_small = d_large: one size), or, with `uniform`, diameters spread uniformly by number over
/// [d_small, d_large].
struct GrainSpec {
  double d_small = 3.0e-3;     ///< m
  double d_large = 3.4e-3;     ///< m
  double density = 2470.0;     ///< kg/m^3
  double fraction_small = 0.5; ///< by number (two sizes; unused when uniform or with classes)
  bool uniform = false;        ///< a continuous range instead of two sizes
  /// More than two discrete sizes (a sieve analysis): the diameters, ascending, and their
  /// number fractions (summing to 1). When given, d_small and d_large must be the first and the
  /// last diameter, and fraction_small and uniform are unused. Empty: one or two sizes as above.
  std::vector<double> class_diameters, class_fractions;
  bool classes() const { return !class_diameters.empty(); }
  /// The diameter of grain i of n in a bed (two sizes: the first round(fraction_small n) small;
  /// uniform: stratified, d_small + (i + 1/2) / n (d_large - d_small); classes: class k for
  /// round(F_{k-1} n) <= i < round(F_k n), F_k the cumulative fractions).
  double diameter_of(std::size_t i, std::size_t n) const;
  void validate() const;
  double mean_volume() const;  ///< mean grain volume (m^3) of the mixture
  double mass(double d) const;
  double mean_diameter() const;  ///< number mean (m)
};

/// The box: walls at x = 0 and x = lx, floor at z = 0, open top; in y periodic with period ly
/// (the slab of plane-strain scenes) or, for 3D scenes, walls at y = 0 and y = ly.
struct Box {
  double lx = 0.2;
  double ly = 0.016;
  bool periodic_y = true;
};

/// Numerical settings of a run.
struct Numerics {
  double impact_speed = 0.5;     ///< largest expected impact speed (m/s), sets the time step
  double dt_safety = 40.0;       ///< dt = (Hertz collision time at impact_speed) / dt_safety
  double skin = 0.1;             ///< Verlet skin as a fraction of the small diameter
  double max_overlap = 0.02;     ///< bound on the overlap / small diameter; exceeded -> error (docs/dem.md)
  int threads = 1;               ///< worker threads for the force loop (>= 1)
  void validate() const;
};

/// Sleeping grains (off by default): a grain away from the intruder that has stayed quiet stops
/// being integrated, and the pairs of two sleeping grains leave the Verlet list, so the part of
/// a bed that the intruder does not disturb costs little (docs/dem.md, "Sleeping grains").
///   Falls asleep, at a neighbour build (every few hundred steps while an intruder moves, and
///   at least every `check_steps`), a grain farther than `margin` mean diameters from the
///   intruder's contact candidates that has been quiet for `time`: at every build since then
///   slower than `speed` (its centre and its surface, r |w|) and displaced by less than `speed`
///   times the interval; `time` is at least 2 speed / |g|, so that a grain falling from rest,
///   slow at first, is never quiet for long enough. Its velocities are set to zero and it
///   stays where it is, held by its contacts as they were (its frozen pairs: two sleeping
///   grains' pair force, the elastic normal force at rest, kept from the build).
///   Wakes a sleeping grain (i) at a build, when the intruder's margin reaches it: the active
///   region follows the intruder; (ii) at any step, when its net force or torque has changed
///   since it fell asleep by more than `force` of its weight (times its radius): an impact, a
///   collapse. The paper's stiff contacts make a resting bed's contact forces ring by several
///   weights (a threshold of 10 weights leaves a few grains of a settled bed waking over and
///   over), hence the default of 30. A woken grain is integrated from rest; its pairs with
///   sleeping grains are computed again from that step on (serially, as extra pairs, until
///   the next build).
/// The history law is not supported (a sleeping pair's spring would have to be kept).
/// What sleeping did in a run (a run's provenance: its forces are not a full simulation's).
struct SleepReport {
  bool on = false;
  double speed = 0, force = 0, time = 0, margin = 0;  ///< the rule (SleepRule)
  double asleep_fraction = 0;                          ///< of the grains, at the end
  long wakes = 0;                                      ///< wake-ups over the run
};

struct SleepRule {
  double speed = 0.0;       ///< m/s; 0: no grain sleeps
  double force = 30.0;      ///< the wake threshold: a change of net force, in the grain's weight
  double time = 0.01;       ///< s a grain must stay quiet before it falls asleep
  /// Mean grain diameters around the intruder's candidates kept awake. 20: on the 3D sphere
  /// (docs/dem.md) 10 moved the forces by 1.5-2 standard errors, 20 gave the full run's.
  double margin = 20.0;
  long check_steps = 1000;  ///< longest interval between two builds while sleeping is on
  bool on() const { return speed > 0.0; }
  void validate() const;
};

/// Force on the intruder from the grains in one step (N, over the slab's period ly: the whole
/// intruder in the box).
struct IntruderLoad {
  Eigen::Vector2d lead{0.0, 0.0};    ///< (F_x, F_z) from contacts on the leading face
  Eigen::Vector2d trail{0.0, 0.0};   ///< (F_x, F_z) from contacts on the trailing face
  Eigen::Vector2d edge{0.0, 0.0};    ///< (F_x, F_z) from contacts on the plate's ends
  double torque = 0.0;               ///< M_y about the body origin, r_z F_x - r_x F_z (N m)
  /// The whole force and the torque about the body origin in 3D (world frame): a mesh
  /// intruder's load; for a section intruder (F_x, F_y, F_z) and (0, M_y, 0).
  Eigen::Vector3d force3{0.0, 0.0, 0.0}, torque3{0.0, 0.0, 0.0};
  Eigen::Vector2d total() const { return lead + trail + edge; }
};

/// One grain-intruder contact of the last force evaluation (recorded on request).
struct IntruderContact {
  Eigen::Vector2d point;    ///< the outline point, world offset from the body origin (m)
  Eigen::Vector2d normal;   ///< unit normal there, towards the grain (world)
  Eigen::Vector2d force;    ///< (F_x, F_z) on the intruder (N, in the slab)
};

/// One grain-mesh-intruder contact of the last force evaluation (recorded on request).
struct MeshIntruderContact {
  Eigen::Vector3d point;    ///< the surface point, world offset from the body origin (m)
  Eigen::Vector3d normal;   ///< unit normal there, towards the grain (world)
  Eigen::Vector3d force;    ///< on the intruder (N)
};

/// The grains' state, structure of arrays. `id` is a permanent label (re-ordering permutes it).
struct Grains {
  std::vector<double> x, y, z, vx, vy, vz, wx, wy, wz, r, m;
  std::vector<std::int32_t> id;
  std::size_t size() const { return x.size(); }
  void resize(std::size_t n);
  void add(double px, double py, double pz, double radius, double mass);
  void erase_if(const std::vector<char>& remove);
};

class World {
 public:
  World(Box box, GrainSpec spec, ContactLaw law, Numerics num, Grains grains);
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  /// Advances n steps of dt. Throws SimulationError if a check fails.
  void step(long n = 1);

  /// The time step: the undamped Hertz collision time of the lightest pair at impact_speed,
  /// over dt_safety.
  double dt() const { return dt_; }
  double collision_time() const { return t_collision_; }
  double time() const { return time_; }
  void set_time(double t) { time_ = t; }
  long steps() const { return steps_; }

  const Box& box() const { return box_; }
  const GrainSpec& spec() const { return spec_; }
  const ContactLaw& law() const { return law_; }
  const Numerics& numerics() const { return num_; }
  const Grains& grains() const { return g_; }
  /// Mutable access invalidates the neighbour list (rebuilt at the next step).
  Grains& grains_mut();

  void set_gravity(double g) { gravity_ = g; }
  double gravity() const { return gravity_; }
  /// Sleeping grains (SleepRule); throws InputError for a bad rule or the history law.
  void set_sleep(const SleepRule& rule);
  /// Replaces the contact law's rolling resistance (ContactLaw::mu_roll; validated).
  void set_rolling_resistance(double mu_roll);
  /// Replaces ContactLaw::grain_rotation (off: the angular velocities are zeroed and stay 0).
  void set_grain_rotation(bool on);
  /// Replaces Numerics::max_overlap, the bound of the numerics check (validated): a bound on
  /// what a run may do, not part of the bed's state.
  void set_max_overlap(double bound);
  const SleepRule& sleep() const { return sleep_; }
  /// Grains asleep now, and wake-ups since the world was made.
  std::size_t asleep_count() const;
  long wakes() const { return wakes_; }
  /// The rule and the state now (asleep fraction, wake-ups), for a run's report.
  SleepReport sleep_report() const;
  /// Whether grain i (current order) is asleep.
  bool asleep(std::size_t i) const;

  /// A ceiling wall at z = h (frictionless), used while preparing a bed; NaN: none.
  void set_ceiling(double h) { ceiling_ = h; }

  /// One intruder at a time: a section (prism through the periodic slab) or a mesh; setting one
  /// removes the other.
  void set_intruder(std::unique_ptr<Intruder> intr);
  Intruder* intruder() { return intruder_.get(); }
  const Intruder* intruder() const { return intruder_.get(); }
  void set_mesh_intruder(std::unique_ptr<MeshIntruder> intr);
  MeshIntruder* mesh_intruder() { return mesh_.get(); }
  const MeshIntruder* mesh_intruder() const { return mesh_.get(); }
  /// The intruder's load from the last force evaluation.
  const IntruderLoad& load() const { return load_; }
  /// Keep every grain-intruder contact of each force evaluation (off by default).
  void record_contacts(bool on) { record_ = on; }
  const std::vector<IntruderContact>& contacts() const { return contacts_; }
  /// The same for a mesh intruder.
  const std::vector<MeshIntruderContact>& mesh_contacts() const { return mesh_contacts_; }

  /// The walls' and floor's (and ceiling's) force on the grains at the last force evaluation
  /// (F_x, F_z; N, in the slab).
  Eigen::Vector2d wall_force() const { return {wall_force_.x(), wall_force_.z()}; }
  /// The same in 3D (F_x, F_y, F_z): walls in y (Box::periodic_y false) push along y.
  Eigen::Vector3d wall_force3() const { return wall_force_; }
  /// Kinetic energy (J): translational + rotational.
  double kinetic_energy() const;
  /// Potential energy (J): gravity (m g z) + elastic Hertz energy 2/5 k delta^{5/2} of every
  /// overlap (pairs and walls).
  double potential_energy() const;
  /// Largest overlap / small diameter at the last force evaluation.
  double max_overlap_ratio() const { return max_overlap_; }
  /// Total linear momentum (kg m/s).
  Eigen::Vector3d momentum() const;
  /// Pairs of grains (by id, smaller first, sorted) that overlap, found through the current
  /// Verlet list: a test compares them with a brute-force search.
  std::vector<std::pair<std::int32_t, std::int32_t>> contact_pairs_by_id();
  long rebuilds() const { return rebuilds_; }
  /// Force and torque on every grain at the current state (F_x, F_y, F_z, T_x, T_y, T_z, n
  /// each, in the current grain order), from the vectorised pair loop step() runs or from the
  /// straightforward one (`reference`): a test compares the two. Rebuilds the neighbour list
  /// if needed (re-ordering grains); the next step starts from these forces.
  std::array<std::vector<double>, 6> forces_now(bool reference);
  /// step() with the straightforward pair loop instead of the vectorised one (off by default;
  /// several times slower): a test compares whole runs of the two, where a contact's history
  /// spring must follow it from step to step.
  void set_reference_pair_loop(bool on) { reference_loop_ = on; }

 private:
  struct Impl;
  Box box_;
  GrainSpec spec_;
  ContactLaw law_;
  Numerics num_;
  SleepRule sleep_;
  Grains g_;
  std::unique_ptr<Intruder> intruder_;
  std::unique_ptr<MeshIntruder> mesh_;
  std::unique_ptr<Impl> impl_;
  double dt_ = 0, t_collision_ = 0, time_ = 0, gravity_ = 9.81, ceiling_;
  bool reference_loop_ = false;
  long steps_ = 0, rebuilds_ = 0, wakes_ = 0;
  double max_overlap_ = 0;
  const char* overlap_at_ = "between two grains";  // where max_overlap_ is (the check's message)
  IntruderLoad load_;
  Eigen::Vector3d wall_force_{0.0, 0.0, 0.0};
  bool record_ = false;
  std::vector<IntruderContact> contacts_;
  std::vector<MeshIntruderContact> mesh_contacts_;
  // What compute_forces does after the forces: nothing, close the step (half kick), or close
  // it and open the next (half kick and drift).
  enum class Kick { kNone, kClose, kCloseAndOpen };
  void rebuild(bool in_step = false);
  void freeze_pairs();
  void extra_forces(double& dmax);
  void wake_grains();
  void pair_forces(int thread, bool reference);
  // thread < 0: the pairs of grains woken since the build with sleeping grains (extra_forces).
  // kRolling: rolling resistance (ContactLaw::mu_roll > 0) in the same pass.
  template <bool kMaterial, bool kHistory, bool kRolling>
  void pair_forces_law(int thread, bool reference);
  void compute_forces(bool reference, Kick kick);
  template <Kick kick, bool walls_y, bool sleeping>
  void finish_pass(int thread, std::size_t i0, std::size_t i1);
  void mesh_forces(double& dmax);
  // The history law on intruder contacts (world.cpp): a contact's tangential force from its
  // grain's spring, and the end of a step's springs.
  Eigen::Vector3d body_spring(std::int32_t id, double nx, double ny, double nz, double vx, double vy, double vz,
                              double kt, double gt, double cap);
  void advance_body_springs();
  void open_pass(int thread, std::size_t i0, std::size_t i1);
  void check_state() const;
  /// Throws SimulationError if an intruder candidate's centre is inside the outline: run at
  /// every neighbour build, and after every step in builds without NDEBUG.
  void check_outside_intruder() const;
};

}  // namespace grft::dem
