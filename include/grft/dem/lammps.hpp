#pragma once
/// \file dem/lammps.hpp
/// The DEM's plate-drag scenes on LAMMPS (pair_style granular), and LAMMPS's force series back
/// into the same PlateTable. docs/lammps.md maps the contact law term by term.
///
/// Export writes, per plate angle, a directory `alpha_<deg>/` with a LAMMPS data file of the
/// same grains (positions, velocities, spins, radii, densities; one atom type per grain size so
/// each pair's effective radius and mass are exact), an input deck (same box, periodic y,
/// frictionless walls at x = 0, x = lx and z = 0, gravity, time step, the plate as a rotated,
/// moving block region under fix wall/gran/region, its force on the leading face, the trailing
/// face and the ends averaged over each sample into forces.txt), and at the top a
/// `grft-scene.txt` with the sweep's identity (every parameter that changes a result) and a
/// `run-lammps` script. Import reads every `alpha_*/forces.txt` with the scene file and applies
/// the built-in DEM's steady-state detection and block averages (summarise_series,
/// plate_stress).
#include <string>
#include <vector>

#include "grft/dem/checkpoint.hpp"
#include "grft/dem/sweep.hpp"

namespace grft::dem {

/// LAMMPS pair_style granular coefficients for one contact (grain-grain, or grain-wall with
/// r_j = m_j = infinity, given as 0): hertz k_n eta_n0, damping viscoelastic, tangential
/// linear_nohistory x_gamma_t mu, limit_damping.
///   k_n = k / sqrt(R_eff)                 (LAMMPS: F_ne = k_n sqrt(R_eff) delta^{3/2})
///   eta_n0 = G_n / (sqrt(R_eff) m_eff)    (LAMMPS: eta_n = eta_n0 sqrt(R_eff delta) m_eff)
///   x_gamma_t = mu k delta_ref / (G_n v_reg)
/// with k the contact's stiffness (ContactLaw::pair_k: the paper's k, or (4/3) E* sqrt(R*) for a
/// material law, where k_n is (4/3) E*, LAMMPS's hertz/material constant).
/// The first two are exact; the third makes LAMMPS's viscous tangential regime (slope
/// x_gamma_t eta_n) equal to grft's (mu F_n / v_reg) at the overlap delta_ref only.
/// The Hookean law (ContactLaw::hooke) maps to `hooke k_n eta_n0 damping velocity` instead, with
/// k_n = k and eta_n0 = G_n (exact), and the same x_gamma_t.
struct LammpsCoeff {
  double kn, eta_n0, x_gamma_t, mu;
  bool hooke = false;
};
LammpsCoeff lammps_coeff(const ContactLaw& law, double mu, double r_i, double m_i, double r_j, double m_j,
                         double overlap_ref);

/// The overlap at which the tangential regimes are matched: the mean overlap of the touching
/// grain pairs within 4 PD of the plate's depth in the bed (m). Throws if there are none.
double lammps_overlap_ref(const World& bed, double surface_z, double depth);

/// A rod scene instead of the plate sweep: the paper's cylinder or square of this diameter or
/// side, spanning the slab; every contact counts. (The half cylinder is refused: see lammps.cpp.)
struct LammpsRod {
  std::string shape;  ///< cylinder | square
  double size = 0;    ///< m
  /// Pressed down (-z) at the drag speed over the drag travel, from its centre at the drag depth
  /// (< 0: above the surface) and x where grft's intrude() places it, instead of dragged along
  /// +x: a general scene (a vertical penetration) on both engines.
  bool press = false;
};

struct LammpsExportReport {
  std::vector<std::string> decks;  ///< one input deck per angle
  std::size_t grains = 0;          ///< in the bed (before the plate's insertion)
  double overlap_ref = 0;          ///< m
  long steps = 0;                  ///< per angle
};

/// Writes the sweep `cfg` (its bed, drag and plate settings and angles; any number of angles)
/// for LAMMPS into `dir` (created if missing; refused if it holds a different scene). Files
/// are written atomically. Throws InputError for a bed LAMMPS cannot take as written (more than
/// 16 grain sizes).
/// With `rod`, the scene is that rod dragged as cfg.drag says (cfg's angles and plate are not
/// used), written to `dir/rod_<shape>/`.
LammpsExportReport export_lammps(const World& bed, const BedInfo& info, const SweepConfig& cfg,
                                 const std::string& dir, double overlap_ref = 0.0, const LammpsRod* rod = nullptr);

/// One imported angle (or the rod): its series summarised as the built-in DEM summarises its own.
struct LammpsAngle {
  double alpha_deg = 0;                 ///< NaN for a rod scene
  std::string rod;                      ///< the rod's shape, empty for a plate
  DragResult result;
  PlateStress stress{};                 ///< plates only (NaN for a rod)
  /// A pressed rod: per sample the centre's depth below the surface (m, at the sample's middle)
  /// and the force-depth fit of F_x, F_z over the samples with the rod wholly submerged
  /// (block_line_fit, 10 blocks), as grft's intrude() fits its own.
  std::vector<double> depth;
  LineFit fit_x, fit_z;
  double wall_seconds = 0;              ///< LAMMPS's loop time (log.lammps), 0 if absent
  double particle_steps_per_second = 0; ///< from the log's "Loop time ... steps with N atoms"
  int procs = 0;                        ///< MPI ranks of the run (log)
  long atoms = 0;                       ///< grains at the end of the run (log)
};

/// Reads `dir` (as written by export_lammps and run by LAMMPS). Angles without forces.txt are
/// skipped and listed in `missing`; a forces.txt that is malformed or too short is an
/// InputError naming the file and line.
std::vector<LammpsAngle> import_lammps(const std::string& dir, std::vector<double>* missing = nullptr);

/// The plate table from imported angles (which must span 0 to 180 degrees): provenance from
/// the scene file, source dem-lammps, the LAMMPS version from the logs.
PlateTable lammps_table(const std::string& dir, const std::vector<LammpsAngle>& angles);

}  // namespace grft::dem
