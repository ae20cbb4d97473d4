// A mesh intruder's scene for LIGGGHTS and back (see dem/liggghts.hpp, docs/liggghts.md).
#include "grft/dem/liggghts.hpp"

#include <sys/stat.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>

#include "engine_files.hpp"
#include "grft/dem/lammps.hpp"
#include "grft/dem/intruder.hpp"
#include "grft/dem/mesh_intruder.hpp"
#include "grft/error.hpp"
#include "grft/io.hpp"

namespace grft::dem {

namespace {
constexpr const char* kSceneFile = "grft-scene.txt";
constexpr const char* kForcesFile = "forces.txt";
constexpr const char* kDeck = "in.liggghts";
constexpr const char* kSamplesFile = "grft-samples.txt";
constexpr const char* kLog = "log.liggghts";
constexpr const char* kWriter = "grft dem export --engine liggghts";
constexpr std::size_t kMaxGrainTypes = 16;
// Columns of forces.txt after the step: the body's force (3), torque about its origin (3) and
// the origin as LIGGGHTS moved it (3), each the mean over the sample's steps.
constexpr std::size_t kColumns = 10;
// grft-samples.txt: segment, end origin (3), end rotation (9), mean origin (3), depth, top depth,
// end angle about +y (sections).
constexpr std::size_t kSampleColumns = 19;

using engine::num;

std::string vec(const Eigen::Vector3d& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }

// One per-type-pair matrix of the deck: `fix ID all property/global NAME peratomtypepair T ...`,
// row by row; pairs that never touch (body-body, body-wall, wall-wall) repeat the first
// grain's value on the body, which LIGGGHTS checks but never uses.
std::string pair_matrix(const std::string& id, const std::string& property, const std::vector<std::vector<double>>& m) {
  std::ostringstream o;
  o << "fix " << id << " all property/global " << property << " peratomtypepair " << m.size();
  for (const auto& row : m) {
    o << " &\n   ";
    for (double x : row) o << ' ' << num(x);
  }
  o << '\n';
  return o.str();
}

void write_stl(const std::string& path, const TriMesh& mesh, const Eigen::Vector3d& p, const Eigen::Matrix3d& R) {
  write_file_atomic(path, [&](std::ostream& o) {
    o << std::setprecision(17) << "solid grft_intruder\n";
    for (const auto& f : mesh.faces) {
      const Eigen::Vector3d a = p + R * mesh.vertices[f[0]], b = p + R * mesh.vertices[f[1]],
                            c = p + R * mesh.vertices[f[2]];
      const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
      o << " facet normal " << vec(n) << "\n  outer loop\n   vertex " << vec(a) << "\n   vertex " << vec(b)
        << "\n   vertex " << vec(c) << "\n  endloop\n endfacet\n";
    }
    o << "endsolid grft_intruder\n";
  });
}

// What the deck and the import need of a scene, mesh or section alike: the placed world, the
// body (body frame) at its start pose, its motion in 3D, the sampling plan.
struct Scene3 {
  const World* world = nullptr;  // grains removed, the intruder set
  TriMesh mesh;                  // body frame
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  std::vector<MeshMotionSegment> motion;
  long per_sample = 0;
  std::vector<long> samples;
  std::size_t removed = 0;
  double swept_top = 0;
  bool section = false;           // a prism through the periodic slab
  const Intruder* outline = nullptr;  // sections: the exact outline, for the top's height
  double force_scale = 1.0;       // sections: l / ly (forces per length l)
  double start_depth = 0;         // m, the origin below the surface at the start
};

// The body's pose through the motion, as World::step moves it (each step by v dt, and turned
// about its origin by |w| dt about w; a section's angle by omega dt): per sample its end pose,
// its mean origin, and the mean depths of its origin and top below the surface over the
// sample's steps (what intrude_mesh() and intrude() record). The export writes these; the
// import pairs them with the engine's forces.
struct Pose {
  Eigen::Vector3d p;
  Eigen::Matrix3d R;
  double angle = 0;  // sections: about +y
};
struct SampleKinematics {
  int segment = 0;
  Pose end;
  Eigen::Vector3d mean_origin = Eigen::Vector3d::Zero();
  double depth = 0, top_depth = 0;
};
std::vector<SampleKinematics> kinematics(const Scene3& sc, double surface_z) {
  const double dt = sc.world->dt(), inv = 1.0 / static_cast<double>(sc.per_sample);
  Pose pose{sc.start, sc.rotation, sc.section ? sc.outline->angle : 0.0};
  std::optional<Intruder> outline;
  if (sc.section) outline.emplace(*sc.outline);
  auto top = [&](const Pose& q) {
    if (!sc.section) return mesh_top_z(sc.mesh, q.p, q.R);
    outline->position = {q.p.x(), q.p.z()};
    outline->angle = q.angle;
    Eigen::Vector2d lo, hi;
    outline->world_bounds(lo, hi);
    return hi.y();
  };
  std::vector<SampleKinematics> out;
  for (std::size_t k = 0; k < sc.motion.size(); ++k) {
    const MeshMotionSegment& m = sc.motion[k];
    for (long s = 0; s < sc.samples[k]; ++s) {
      SampleKinematics sk;
      sk.segment = static_cast<int>(k);
      for (long q = 0; q < sc.per_sample; ++q) {
        advance_pose(pose.p, pose.R, m.velocity, m.omega, dt);  // as World::step
        pose.angle += dt * m.omega.y();                          // a section's angle, as World::step
        sk.mean_origin += pose.p;
        sk.depth += surface_z - pose.p.z();
        sk.top_depth += surface_z - top(pose);
      }
      sk.mean_origin *= inv;
      sk.depth *= inv;
      sk.top_depth *= inv;
      sk.end = pose;
      out.push_back(sk);
    }
  }
  return out;
}

std::string scene_text(const EngineExportReport& rep, const Scene3& sc, const BedInfo& info, const World& bed,
                       const std::string& name, const std::string& medium) {
  std::ostringstream o;
  o << "# grft dem export --engine liggghts: the scene's identity and what grft dem import reads\n"
    << "engine: liggghts\nkind: " << (sc.section ? "section" : "mesh") << "\nintruder: " << name
    << "\nmedium: " << medium << "\ndt_s: " << num(bed.dt()) << "\nsteps_per_sample: " << sc.per_sample
    << "\nsegments: " << sc.motion.size() << '\n';
  for (std::size_t k = 0; k < sc.motion.size(); ++k) {
    const MeshMotionSegment& m = sc.motion[k];
    o << "segment_" << k + 1 << ": " << vec(m.velocity) << ' ' << vec(m.omega) << ' ' << num(m.duration) << ' '
      << sc.samples[k] << '\n';
  }
  o << "start_m: " << vec(sc.start) << "\nstart_rotation:";
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) o << ' ' << num(sc.rotation(i, j));
  o << "\nstart_depth_m: " << num(sc.start_depth) << "\nforce_scale: " << num(sc.force_scale)
    << "\nsurface_z_m: " << num(info.surface_z) << "\nbulk_fraction: " << num(info.bulk_fraction)
    << "\nbed_seed: " << info.seed << "\nmean_diameter_m: " << num(bed.spec().mean_diameter())
    << "\nlx_m: " << num(bed.box().lx) << "\nly_m: " << num(bed.box().ly) << "\nzhi_m: " << num(rep.zhi)
    << "\ngrains: " << rep.grains << "\nremoved: " << rep.removed << "\natom_types: " << rep.types
    << "\noverlap_ref_m: " << num(rep.overlap_ref) << "\nmesh_faces: " << sc.mesh.faces.size() << '\n';
  return o.str();
}

std::vector<std::vector<double>> read_rows(const std::string& path, std::size_t columns, const std::string& about) {
  require(engine::exists(path), path + ": missing (has the scene been run? see run-liggghts beside it)");
  return engine::read_rows(path, columns, about);
}

}  // namespace

LiggghtsPair liggghts_pair(const ContactLaw& law, double mu, double r_i, double m_i, double r_j, double m_j,
                           double overlap_ref) {
  require(r_i > 0 && m_i > 0 && r_j >= 0 && m_j >= 0, "liggghts_pair: radii and masses must be positive (0: a wall)");
  const double R = r_j > 0 ? r_i * r_j / (r_i + r_j) : r_i;
  const double m = m_j > 0 ? m_i * m_j / (m_i + m_j) : m_i;
  // Hertz (hertz/stiffness) scales every coefficient by sqrt(R delta); Hooke (hooke/stiffness)
  // takes kn, kt as they are and the dampings times m.
  const double k = law.pair_k(r_i, r_j), sR = law.hooke ? 1.0 : std::sqrt(R);
  LiggghtsPair c;
  c.kn = k / sR;
  c.gamman = law.gn / (m * sR);
  c.mu = mu;
  if (law.history) {
    c.kt = law.tangential_ratio * law.tangent_factor() * k / sR;
    c.gammat = c.gamman;
  } else {
    require_positive(overlap_ref, "LIGGGHTS tangential matching overlap");
    c.gammat = mu * k * overlap_ref / (law.slip_speed * m * sR);
  }
  return c;
}

void check_liggghts_law(const ContactLaw& law) {
  law.validate();
  require(law.mu_roll == 0.0,
          "export to LIGGGHTS: the medium has rolling resistance (mu_r = " + num(law.mu_roll) +
              "); LIGGGHTS's rolling_friction cdt scales with the total normal force and has no slip regularisation, "
              "grft's with the elastic force, regularised: it is not mapped. Export a medium without "
              "\"rolling_resistance\", or run the scene in grft (grft dem intruder)");
  require(law.grain_rotation,
          "export to LIGGGHTS: the grains are held from turning (--no-rotation); LIGGGHTS integrates every grain's "
          "spin (fix nve/sphere): run this controlled scene in grft (grft dem intruder)");
}

namespace {
EngineExportReport write_scene(const World& bed, const BedInfo& info, const Scene3& sc, const std::string& name,
                               const std::string& medium_name, const std::string& dir, double overlap_ref) {
  const ContactLaw& law = bed.law();
  const World& w = *sc.world;
  const std::vector<double> rs = engine::radii(w.grains());
  require(rs.size() <= kMaxGrainTypes,
          "export to LIGGGHTS: the bed has " + std::to_string(rs.size()) + " grain sizes; at most " +
              std::to_string(kMaxGrainTypes) +
              " are written (one atom type each, so each pair's radius and mass are exact)");
  EngineExportReport rep;
  rep.grains = w.grains().size();
  rep.removed = sc.removed;
  const std::size_t n = rs.size(), body_t = n + 1, wall_t = n + 2;
  rep.types = static_cast<int>(n + 2);
  if (!law.history) {
    rep.overlap_ref = overlap_ref > 0 ? overlap_ref : lammps_overlap_ref(bed, info.surface_z, sc.start_depth);
    rep.notes.push_back(
        "regularised Coulomb: below the Coulomb bound LIGGGHTS's tangential no_history is viscous, with a "
        "slope equal to grft's mu F_n / v_reg only at the overlap delta_ref = " +
        num(rep.overlap_ref) + " m");
    bool turns = false;
    for (const MeshMotionSegment& m : sc.motion) turns = turns || m.omega.squaredNorm() > 0.0;
    if (turns)
      rep.notes.push_back(
          "the body turns: with this law a turning body's forces differed by 8-15% between the engines in the side "
          "by side, and agreed with a history-spring medium (docs/liggghts.md); to compare engines, export with "
          "one (--medium data/media/silbert2001_hertz.json)");
  } else {
    rep.notes.push_back("history spring: LIGGGHTS caps the spring alone at mu |F_n| and adds the tangential damping "
                        "only while sticking; grft caps the spring and damping together");
  }
  const Grains& g = w.grains();
  double top = 0;
  for (std::size_t i = 0; i < g.size(); ++i) top = std::max(top, g.z[i] + g.r[i]);
  const double d = w.spec().mean_diameter();
  rep.zhi = std::max(top, sc.swept_top) + 10.0 * d;
  for (const long s : sc.samples) rep.steps += s * sc.per_sample;
  const std::vector<SampleKinematics> kin = kinematics(sc, info.surface_z);

  engine::make_dir(dir);
  const std::string scene = scene_text(rep, sc, info, bed, name, medium_name), scene_path = dir + "/" + kSceneFile;
  if (engine::exists(scene_path))
    require(read_file(scene_path) == scene,
            dir + " holds an exported scene with other parameters (see its " + kSceneFile + "); use another directory");
  engine::write_data(dir + "/data.grains", w, rs, n + 2, rep.zhi, kWriter);
  write_stl(dir + "/intruder.stl", sc.mesh, sc.start, sc.rotation);
  write_checkpoint(dir + "/bed.grftdem", bed, info);

  // Per-type-pair coefficients: grains with grains (mu_pp), with the body (mu_pi), with the
  // walls (frictionless).
  auto mass_of = [&](double r) { return w.spec().mass(2.0 * r); };  // GrainSpec: the grains' own masses
  std::vector<std::vector<double>> kn(n + 2, std::vector<double>(n + 2)), kt = kn, gamman = kn, gammat = kn, mu = kn;
  auto put = [&](std::size_t a, std::size_t b, const LiggghtsPair& c) {
    for (auto [i, j] : {std::pair{a, b}, std::pair{b, a}}) {
      kn[i][j] = c.kn;
      kt[i][j] = law.history ? c.kt : c.kn;  // no_history reads no kt; LIGGGHTS requires it positive
      gamman[i][j] = c.gamman;
      gammat[i][j] = c.gammat;
      mu[i][j] = c.mu;
    }
  };
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i; j < n; ++j)
      put(i, j, liggghts_pair(law, law.mu_pp, rs[i], mass_of(rs[i]), rs[j], mass_of(rs[j]), rep.overlap_ref));
    put(i, body_t - 1, liggghts_pair(law, law.mu_pi, rs[i], mass_of(rs[i]), 0, 0, rep.overlap_ref));
    put(i, wall_t - 1, liggghts_pair(law, 0.0, rs[i], mass_of(rs[i]), 0, 0, rep.overlap_ref));
  }
  const LiggghtsPair unused = liggghts_pair(law, law.mu_pi, rs[0], mass_of(rs[0]), 0, 0, rep.overlap_ref);
  for (std::size_t a : {body_t - 1, wall_t - 1})
    for (std::size_t b : {body_t - 1, wall_t - 1}) put(a, b, unused);

  const std::string model = std::string(law.hooke ? "model hooke/stiffness" : "model hertz/stiffness") +
                            " tangential " + (law.history ? "history" : "no_history");
  const Box& box = w.box();
  rep.deck = dir + "/" + kDeck;
  write_file_atomic(rep.deck, [&](std::ostream& o) {
    o << std::setprecision(17);
    o << "# " << kWriter << ": " << name << (sc.section ? " through the periodic slab (" : " in a 3D bed (")
      << medium_name << "), grft's scene.\n"
      << "# Run: mpirun -np N liggghts -in in.liggghts -log log.liggghts; then: grft dem import " << dir << "\n"
      << "# Law mapped term by term in docs/liggghts.md. Atom types 1-" << n << ": grain sizes (radii";
    for (double r : rs) o << ' ' << r;
    o << " m); " << body_t << ": the body; " << wall_t << ": the bed's walls.\n"
      << "# Output: forces.txt, per sample of " << sc.per_sample
      << " steps, the mean force (N) and torque about the body origin (N m) that the grains exert on the body,\n"
      << "# and the origin where LIGGGHTS moved it (m).\n\n"
      << "atom_style granular\natom_modify map array\nboundary f " << (sc.section ? "p" : "f")
      << " fm\nnewton off\ncommunicate single vel yes\n"
      << "units si\nprocessors * * 1\nread_data data.grains\n\n"
      << "neighbor " << w.numerics().skin * w.spec().d_small << " bin\nneigh_modify delay 0\n\n";
    o << pair_matrix("m1", "kn", kn) << pair_matrix("m2", "kt", kt) << pair_matrix("m3", "gamman", gamman)
      << pair_matrix("m4", "gammat", gammat) << pair_matrix("m5", "coefficientFriction", mu);
    o << "\npair_style gran " << model << " limitForce on\npair_coeff * *\n"
      << "timestep " << w.dt() << "\nfix gravity all gravity " << w.gravity() << " vector 0.0 0.0 -1.0\n\n"
      << (sc.section ? "# frictionless walls: x = 0, x = lx, floor z = 0 (periodic in y)\n"
                     : "# frictionless walls: x = 0, x = lx, y = 0, y = ly, floor z = 0\n");
    const char* planes[5][2] = {
        {"xw0", "xplane 0"}, {"xw1", "xplane"}, {"yw0", "yplane 0"}, {"yw1", "yplane"}, {"zw0", "zplane 0"}};
    for (int k = 0; k < 5; ++k) {
      if (sc.section && (k == 2 || k == 3)) continue;  // periodic in y
      o << "fix " << planes[k][0] << " all wall/gran " << model << " primitive type " << wall_t << ' ' << planes[k][1];
      if (k == 1) o << ' ' << num(box.lx);
      if (k == 3) o << ' ' << num(box.ly);
      o << " limitForce on\n";
    }
    o << "\n# the body\nfix body all mesh/surface/stress file intruder.stl type " << body_t
      << " stress on reference_point " << vec(sc.start) << "\nfix bodywall all wall/gran " << model
      << " mesh n_meshes 1 meshes body limitForce on\n\nfix integrate all nve/sphere\n"
      << "# each sample's means, printed at full precision (ave/time's own file keeps 6 digits)\n"
      << "fix forces all ave/time 1 " << sc.per_sample << ' ' << sc.per_sample;
    for (int c = 1; c <= 9; ++c) o << " f_body[" << c << ']';
    o << "\nvariable step equal step\n";
    for (int c = 1; c <= 9; ++c) o << "variable f" << c << " equal f_forces[" << c << "]\n";
    o << "fix out all print " << sc.per_sample << " \"${step}";
    for (int c = 1; c <= 9; ++c) o << " ${f" << c << '}';
    o << "\" file " << kForcesFile
      << " screen no title \"# step, force (N), torque about the origin (N m), origin (m)\"\n"
      << "thermo_style custom step atoms ke f_body[1] f_body[3]\nthermo " << 20 * sc.per_sample << "\n";
    Pose pose{sc.start, sc.rotation};
    std::size_t next = 0;  // the first sample of the segment
    for (std::size_t k = 0; k < sc.motion.size(); ++k) {
      const MeshMotionSegment& m = sc.motion[k];
      const long steps = sc.samples[k] * sc.per_sample;
      const double wn = m.omega.norm();
      o << "\n# motion segment " << k + 1 << ": v = (" << vec(m.velocity) << ") m/s, omega = (" << vec(m.omega)
        << ") rad/s, " << sc.samples[k] << " samples\n";
      const bool moves = m.velocity.squaredNorm() > 0.0, turns = wn > 0.0;
      // linear first: the rotation's axis then moves with the body (LIGGGHTS superposes movers
      // in the order they are defined).
      if (moves) o << "fix lin" << k + 1 << " all move/mesh mesh body linear " << vec(m.velocity) << '\n';
      if (turns)
        o << "fix rot" << k + 1 << " all move/mesh mesh body rotate origin " << vec(pose.p) << " axis "
          << vec(m.omega / wn) << " period " << num(2.0 * kPi / wn) << '\n';
      o << "run " << steps << '\n';
      if (turns) o << "unfix rot" << k + 1 << '\n';
      if (moves) o << "unfix lin" << k + 1 << '\n';
      next += static_cast<std::size_t>(sc.samples[k]);
      if (next > 0) pose = kin[next - 1].end;
    }
  });
  write_file_atomic(dir + "/" + kSamplesFile, [&](std::ostream& o) {
    o << "# " << kWriter << ": grft's kinematics of the body, per sample: its segment, the end pose (origin, "
      << "rotation row by row), the mean origin, the mean depth of the origin and of the top below the surface, and "
      << "the end angle about +y\n"
      << std::setprecision(17);
    for (const SampleKinematics& k : kin) {
      o << k.segment + 1 << ' ' << vec(k.end.p);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) o << ' ' << k.end.R(i, j);
      o << ' ' << vec(k.mean_origin) << ' ' << k.depth << ' ' << k.top_depth << ' ' << k.end.angle << '\n';
    }
  });
  write_file_atomic(scene_path, [&](std::ostream& o) { o << scene; });
  write_file_atomic(dir + "/run-liggghts", [&](std::ostream& o) {
    o << "#!/usr/bin/env bash\n# Runs the exported scene with LIGGGHTS: run-liggghts [RANKS] (default 2).\n"
      << "set -euo pipefail\ncd \"$(dirname \"$0\")\"\nranks=${1:-2}\n"
      << "mpirun --allow-run-as-root --oversubscribe -np \"$ranks\" liggghts -in " << kDeck << " -log " << kLog
      << " -echo none > screen.liggghts\n";
  });
  ::chmod((dir + "/run-liggghts").c_str(), 0755);
  // LIGGGHTS 3.8.0 measured here on the million-grain foot bed: 1000 steps in 184 s on 2 ranks, 2.8e6
  // particle-steps per core-second (1.30e7 on 2 ranks for 7,465 grains: small beds run faster; docs/liggghts.md).
  constexpr double kLiggghtsPerCore = 2.8e6;
  const double core_hours_hint =
      static_cast<double>(rep.grains) * static_cast<double>(rep.steps) / kLiggghtsPerCore / 3600.0;
  const std::size_t tasks = std::max<std::size_t>(1, rep.grains / 5000);  // several thousand grains per rank
  const int hours = std::max(1, static_cast<int>(std::ceil(2.0 * core_hours_hint / static_cast<double>(tasks))));
  write_file_atomic(dir + "/slurm.sh", [&](std::ostream& o) {
    o << "#!/usr/bin/env bash\n# A Slurm job for this scene: sbatch slurm.sh. " << rep.grains << " grains, "
      << rep.steps << " steps: about " << std::setprecision(3) << core_hours_hint << " core-hours at "
      << kLiggghtsPerCore
      << " particle-steps per core-second\n# (LIGGGHTS 3.8.0 measured by grft's side by side; measure yours with a "
      << "short run first), so " << tasks << " ranks and twice\n# the expected wall time. Each motion segment is one "
      << "run: it cannot resume from a restart in its middle.\n"
      << "#SBATCH --job-name=grft-liggghts\n#SBATCH --ntasks=" << tasks << "\n#SBATCH --time=" << hours << ":00:00\n"
      << "set -euo pipefail\ncd \"$SLURM_SUBMIT_DIR\"\nsrun liggghts -in " << kDeck << " -log " << kLog
      << " -echo none > screen.liggghts\n";
  });
  return rep;
}
}  // namespace

EngineExportReport export_liggghts(const World& bed, const BedInfo& info, const TriMesh& mesh, const std::string& name,
                                   const MeshIntrusionConfig& cfg, const std::string& medium_name,
                                   const std::string& dir, double overlap_ref) {
  check_liggghts_law(bed.law());
  const MeshScene placed = place_mesh(bed, info.surface_z, mesh, name, cfg);
  Scene3 sc;
  sc.world = &placed.world;
  sc.mesh = placed.world.mesh_intruder()->mesh();
  sc.start = placed.start;
  sc.rotation = placed.rotation;
  sc.motion = cfg.motion;
  sc.per_sample = placed.per_sample;
  sc.samples = placed.samples;
  sc.removed = placed.removed;
  sc.swept_top = placed.swept_top;
  sc.start_depth = cfg.depth;
  return write_scene(bed, info, sc, name, medium_name, dir, overlap_ref);
}

EngineExportReport export_liggghts(const World& bed, const BedInfo& info, const CrossSection& section,
                                   const IntrusionConfig& cfg, const std::string& medium_name, const std::string& dir,
                                   double overlap_ref) {
  check_liggghts_law(bed.law());
  require(bed.box().periodic_y, "export to LIGGGHTS: a section runs through the periodic slab; this bed has walls in y "
                                "(give the body as a mesh for a 3D bed)");
  const SectionScene placed = place_section(bed, info.surface_z, section, cfg);
  const Intruder& in = *placed.world.intruder();
  const double ly = bed.box().ly, d_small = bed.spec().d_small;
  Scene3 sc;
  sc.world = &placed.world;
  sc.section = true;
  sc.outline = &in;
  // The prism through the slab, y in [0, ly] (extrude centres it on y = 0), with facets of at
  // most a tenth of the small grain diameter along curved outlines.
  const int turn = std::max(64, static_cast<int>(std::ceil(2.0 * kPi * in.bounding_radius() / (0.1 * d_small))));
  // Its side faces only: the caps lie inside the body on the periodic boundary, where no grain
  // reaches them, and LIGGGHTS refuses the thin fan of a curved cap as duplicate elements.
  const TriMesh prism = primitives::extrude(section, ly, turn);
  sc.mesh.vertices = prism.vertices;
  for (const auto& f : prism.faces)
    if (!(prism.vertices[f[0]].y() == prism.vertices[f[1]].y() && prism.vertices[f[1]].y() == prism.vertices[f[2]].y()))
      sc.mesh.faces.push_back(f);
  sc.start = {placed.start.x(), 0.5 * ly, placed.start.y()};
  const double c = std::cos(placed.angle), s = std::sin(placed.angle);
  sc.rotation << c, 0, s, 0, 1, 0, -s, 0, c;  // about +y: +x towards -z for a positive angle
  for (const MotionSegment& m : cfg.motion)
    sc.motion.push_back({{m.velocity.x(), 0.0, m.velocity.y()}, {0.0, m.omega, 0.0}, m.duration});
  sc.per_sample = placed.per_sample;
  sc.samples = placed.samples;
  sc.removed = placed.removed;
  sc.swept_top = sc.start.z() + in.bounding_radius();
  Eigen::Vector3d p = sc.start;
  for (const MeshMotionSegment& m : sc.motion) {
    p += m.duration * m.velocity;
    sc.swept_top = std::max(sc.swept_top, p.z() + in.bounding_radius());
  }
  sc.force_scale = cfg.length / ly;
  sc.start_depth = cfg.depth;
  return write_scene(bed, info, sc, section.name(), medium_name, dir, overlap_ref);
}

EngineImport import_liggghts(const std::string& dir) {
  const std::string scene_path = dir + "/" + kSceneFile;
  require(engine::exists(scene_path), dir + ": no " + kSceneFile + " (not a directory written by " + kWriter + ")");
  const auto keys = engine::parse_keys(read_file(scene_path));
  auto number = [&](const std::string& k) { return engine::key_number(keys, k, scene_path, kWriter); };
  auto numbers = [&](const std::string& k, std::size_t count) {
    const auto it = keys.find(k);
    require(it != keys.end(), scene_path + ": missing key '" + k + "'");
    std::istringstream in(it->second);
    std::vector<double> v;
    std::string cell;
    while (in >> cell) {
      double x = 0;
      require(parse_double(cell, x) && std::isfinite(x),
              scene_path + ": key '" + k + "': '" + cell + "' is not a number");
      v.push_back(x);
    }
    require(v.size() == count, scene_path + ": key '" + k + "' holds " + std::to_string(v.size()) + " numbers, " +
                                   std::to_string(count) + " expected");
    return v;
  };
  require(keys.count("engine") && keys.at("engine") == "liggghts", scene_path + ": not a LIGGGHTS scene");
  EngineImport im;
  im.engine = "liggghts";
  im.medium = keys.count("medium") ? keys.at("medium") : "";
  im.dt = number("dt_s");
  im.lx = number("lx_m");
  im.ly = number("ly_m");
  const long per_sample = std::lround(number("steps_per_sample"));
  const std::size_t nseg = static_cast<std::size_t>(std::lround(number("segments")));
  require(per_sample > 0 && nseg > 0 && nseg <= 100, scene_path + ": bad steps_per_sample or segments");
  std::vector<long> samples;
  for (std::size_t k = 0; k < nseg; ++k) {
    const std::vector<double> v = numbers("segment_" + std::to_string(k + 1), 8);
    im.cfg.motion.push_back({{v[0], v[1], v[2]}, {v[3], v[4], v[5]}, v[6]});
    samples.push_back(std::lround(v[7]));
  }
  const std::vector<double> p0 = numbers("start_m", 3), r0 = numbers("start_rotation", 9);
  Pose pose{{p0[0], p0[1], p0[2]}, Eigen::Matrix3d::Identity()};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) pose.R(i, j) = r0[static_cast<std::size_t>(3 * i + j)];
  im.cfg.rotation = pose.R;
  const double surface_z = number("surface_z_m"), grain_d = number("mean_diameter_m");
  const double scale = number("force_scale");
  const std::string kind = keys.count("kind") ? keys.at("kind") : "";
  require(kind == "mesh" || kind == "section", scene_path + ": kind '" + kind + "': expected mesh or section");
  im.section = kind == "section";
  // A mesh's forces are the body's; a section's the slab's, scaled to l: a tampered scale would
  // give a plausible-looking force.
  require(scale > 0.0 && (im.section || scale == 1.0),
          scene_path + ": force_scale " + num(scale) + ": expected 1 for a mesh, l / ly > 0 for a section");
  if (im.section) {
    im.length = scale * im.ly;
    for (const MeshMotionSegment& m : im.cfg.motion)
      im.section_cfg.motion.push_back({{m.velocity.x(), m.velocity.z()}, m.omega.y(), m.duration});
    im.section_cfg.length = im.length;
    im.section_cfg.depth = number("start_depth_m");
  }

  // grft's kinematics per sample, as the export computed them.
  const std::vector<std::vector<double>> kin =
      read_rows(dir + "/" + kSamplesFile, kSampleColumns, "segment, end pose, mean origin, depths, angle");
  IntrusionResult& res = im.result;
  res.intruder = keys.count("intruder") ? keys.at("intruder") : "mesh";
  res.surface_z = surface_z;
  res.per_sample = per_sample;
  res.grains = static_cast<std::size_t>(std::lround(number("grains")));
  res.removed = static_cast<std::size_t>(std::lround(number("removed")));
  const std::string fpath = dir + "/" + kForcesFile;
  require(engine::exists(fpath), fpath + ": missing (has the scene been run? " + dir + "/run-liggghts)");
  const std::vector<std::vector<double>> rows = read_rows(fpath, kColumns, "step, force, torque, origin");
  for (std::size_t r = 0; r < rows.size(); ++r)
    require(std::lround(rows[r][0]) == static_cast<long>(r + 1) * per_sample,
            fpath + ": row " + std::to_string(r + 1) + " is at step " + num(rows[r][0]) + ", expected " +
                std::to_string(static_cast<long>(r + 1) * per_sample) + " (one row per sample of " +
                std::to_string(per_sample) + " steps)");
  std::size_t expected = 0;
  for (const long s : samples) expected += static_cast<std::size_t>(s);
  require(rows.size() == expected, fpath + ": " + std::to_string(rows.size()) + " samples of " +
                                       std::to_string(expected) + " (did the LIGGGHTS run finish? see " + dir + "/" +
                                       kLog + ")");
  require(kin.size() == expected, dir + "/" + kSamplesFile + ": " + std::to_string(kin.size()) +
                                      " samples, the scene has " + std::to_string(expected));
  long step = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::vector<double>& v = rows[r];
    const std::vector<double>& k = kin[r];
    Eigen::Matrix3d R;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) R(i, j) = k[static_cast<std::size_t>(4 + 3 * i + j)];
    step += per_sample;
    // The engine's reference point is the body origin as it moved it: its mean over the sample
    // against grft's kinematics checks the mapping of the motion.
    im.max_origin_error = std::max(im.max_origin_error,
                                   (Eigen::Vector3d(v[7], v[8], v[9]) - Eigen::Vector3d(k[13], k[14], k[15])).norm());
    const int seg = static_cast<int>(std::lround(k[0])) - 1;
    require(seg >= 0 && static_cast<std::size_t>(seg) < nseg, dir + "/" + kSamplesFile + ": bad segment number");
    push_mesh_sample(res, seg, static_cast<double>(step) * im.dt, {k[1], k[2], k[3]}, im.cfg.rotation, R, k[16], k[17],
                     scale * Eigen::Vector3d(v[1], v[2], v[3]), scale * Eigen::Vector3d(v[4], v[5], v[6]));
    if (im.section) res.angle.back() = k[18];
  }
  res.steps = step;
  if (im.section) {  // as intrude() summarises a section's run
    for (auto* v : {&res.fy, &res.mx, &res.mz, &res.y}) v->clear();
    res.segments.assign(nseg, SegmentSummary{});
    std::size_t first = 0;
    for (std::size_t k = 0; k < nseg; ++k) {
      res.segments[k].first = first;
      first += static_cast<std::size_t>(samples[k]);
      res.segments[k].end = first;
      summarise_segment(res, im.section_cfg.motion[k], grain_d, res.segments[k]);
    }
  } else {
    summarise_mesh_segments(res, im.cfg, grain_d);
  }
  const engine::LogRuns log = engine::read_log_runs(dir + "/" + kLog);
  im.version = log.first_line;
  res.wall_seconds = log.seconds;
  if (log.seconds > 0) res.particle_steps_per_second = log.steps * static_cast<double>(log.atoms) / log.seconds;
  return im;
}

}  // namespace grft::dem
