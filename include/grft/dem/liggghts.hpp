#pragma once
/// \file dem/liggghts.hpp
/// A `grft dem intruder` mesh scene (any closed mesh, any motion: a list of segments of constant
/// velocity and angular velocity) on LIGGGHTS, the MPI-parallel DEM code (Debian 12:
/// `apt-get install liggghts`, 3.8.0), and LIGGGHTS's force series back into the same
/// IntrusionResult, with the same steady-state detection and errors. docs/liggghts.md maps the
/// contact law term by term.
///
/// Export writes into a directory: `data.grains` (the bed after the body's insertion removed the
/// grains it overlaps; one atom type per grain size, then the body's type and the walls'),
/// `intruder.stl` (the body at its start pose, world frame), `in.liggghts` (the deck: the same
/// box with walls on every side but the top, gravity, time step, the law as `model
/// hertz/stiffness` with per-type-pair coefficients, the body as `fix mesh/surface/stress` under
/// `fix wall/gran`, each motion segment one `run` under `fix move/mesh linear` and `rotate`, the
/// body's force and torque about its origin averaged per sample into forces.txt),
/// `grft-scene.txt` (the scene's identity and what the import needs), `bed.grftdem` (the bed,
/// for grft's own run of the same scene), `run-liggghts` and `slurm.sh`.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "grft/body/trimesh.hpp"
#include "grft/dem/checkpoint.hpp"
#include "grft/dem/contact.hpp"
#include "grft/dem/intrusion.hpp"
#include "grft/plane/section.hpp"

namespace grft::dem {

/// LIGGGHTS `model hertz/stiffness` coefficients of one type pair (grain-grain, or grain on the
/// body or a wall with r_j = m_j = 0), for which LIGGGHTS computes
///   F_n = kn sqrt(R delta) delta - gamman m sqrt(R delta) v_n,
///   history: F_t = -kt sqrt(R delta) xi - gammat m sqrt(R delta) v_t, spring capped at mu |F_n|;
///   no_history: F_t = -min(gammat m sqrt(R delta) |v_t|, mu |F_n|) t
/// (R, m the pair's effective radius and mass; R = r_i, m = m_i on a wall). So
///   kn = k / sqrt(R),  gamman = G_n / (m sqrt(R))                   (exact)
///   history:    kt = ratio (3/2) k / sqrt(R),  gammat = gamman      (exact; see the cap below)
///   no_history: gammat = mu k delta_ref / (v_reg m sqrt(R))         (grft's slope at delta_ref)
/// with k = ContactLaw::pair_k(r_i, r_j). The Hookean law (ContactLaw::hooke) is `model
/// hooke/stiffness`, F_n = kn delta - gamman m v_n, F_t = -(kt xi + gammat m v_t): kn = k, kt =
/// ratio k, gamman = gammat = G_n / m; no_history: gammat = mu k delta_ref / (v_reg m).
struct LiggghtsPair {
  double kn = 0, kt = 0, gamman = 0, gammat = 0, mu = 0;
};
LiggghtsPair liggghts_pair(const ContactLaw& law, double mu, double r_i, double m_i, double r_j, double m_j,
                           double overlap_ref);

/// Throws InputError, naming the term and the way forward, for a law LIGGGHTS cannot take as
/// written: rolling resistance (LIGGGHTS's cdt model scales with the total normal force and is
/// not regularised), grains held from turning.
void check_liggghts_law(const ContactLaw& law);

struct EngineExportReport {
  std::string deck;              ///< the input deck's path
  std::size_t grains = 0;        ///< after the body's insertion
  std::size_t removed = 0;
  int types = 0;                 ///< atom types: grain sizes, the body, the walls
  long steps = 0;                ///< all segments
  double overlap_ref = 0;        ///< m; 0 for the history law (nothing is matched)
  double zhi = 0;                ///< the deck's box height (m)
  std::vector<std::string> notes;  ///< what maps approximately, and how
};

/// Writes the scene: the bed (as prepared, with `info`), the mesh at the start pose that
/// place_mesh() gives, and the motion of `cfg`, into `dir` (created if missing; refused if it
/// holds another scene). Every file is written atomically. Throws InputError for a law that does
/// not map (check_liggghts_law), more than 16 grain sizes, or what place_mesh() refuses.
/// overlap_ref (m; 0: lammps_overlap_ref at the body's start depth) matches the regularised
/// Coulomb law's slope; the history law needs none.
EngineExportReport export_liggghts(const World& bed, const BedInfo& info, const TriMesh& mesh, const std::string& name,
                                   const MeshIntrusionConfig& cfg, const std::string& medium_name,
                                   const std::string& dir, double overlap_ref = 0.0);

/// The same for a section through the periodic slab (a `dem intruder --section/--shape` scene:
/// the bed periodic in y): the section as a prism spanning the period, y in [0, ly], its facets
/// at most a tenth of the small grain diameter along curved outlines, the motion in the xz plane
/// with the rotation about +y; the engine's forces are scaled to the length cfg.length as
/// intrude() reports them.
EngineExportReport export_liggghts(const World& bed, const BedInfo& info, const CrossSection& section,
                                   const IntrusionConfig& cfg, const std::string& medium_name, const std::string& dir,
                                   double overlap_ref = 0.0);

/// An imported run: the series and segment statistics as intrude_mesh() gives them, the motion,
/// and what the scene file and the engine's log say.
struct EngineImport {
  IntrusionResult result;
  MeshIntrusionConfig cfg;       ///< the motion in 3D (and the start rotation)
  bool section = false;          ///< a section through the periodic slab (forces per length l)
  IntrusionConfig section_cfg;   ///< sections: the motion in the xz plane, l and the start depth
  double length = 0;             ///< sections: l (m)
  std::string medium, engine, version;
  double lx = 0, ly = 0, dt = 0;
  /// Largest distance between the engine's reference point (the body origin it moved) and
  /// grft's kinematics, at the samples' ends (m): the check that the motion was mapped.
  double max_origin_error = 0;
};

/// Reads `dir` (written by export_liggghts and run by LIGGGHTS). A forces.txt that is missing,
/// short (the run did not finish) or malformed is an InputError naming the file and line.
EngineImport import_liggghts(const std::string& dir);

}  // namespace grft::dem
