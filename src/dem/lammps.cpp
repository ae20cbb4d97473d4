// The plate-drag scenes for LAMMPS and back (see dem/lammps.hpp, docs/lammps.md).
#include "grft/dem/lammps.hpp"

#include "grft/dem/intrusion.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <map>
#include <memory>
#include <sstream>

#include "grft/io.hpp"
#include "grft/plane/section.hpp"
#include "grft/angles.hpp"
#include "engine_files.hpp"

namespace grft::dem {

namespace {
using grft::kPi;  // grft/angles.hpp
constexpr const char* kSceneFile = "grft-scene.txt";
constexpr const char* kForcesFile = "forces.txt";
using engine::exists;
using engine::make_dir;
using engine::num;
using engine::parse_keys;
using engine::radii;
using engine::type_of;
double key_number(const std::map<std::string, std::string>& m, const std::string& key, const std::string& file) {
  return engine::key_number(m, key, file, "grft dem export-lammps");
}
void write_data(const std::string& path, const World& w, const std::vector<double>& rs, double zhi) {
  engine::write_data(path, w, rs, rs.size(), zhi, "grft dem export-lammps");
}

std::string angle_dir(double a) {
  std::ostringstream s;
  s << "alpha_" << std::fixed << std::setprecision(3) << a;
  return s.str();
}

// The drag as drag() sets it up: the plate's section, its start position and how many steps.
struct Setup {
  CrossSection plate;
  Eigen::Vector2d position;
  long per_sample = 0;
  std::size_t samples = 0;
};

CrossSection body_section(const SweepConfig& cfg, double alpha_deg, const LammpsRod* rod) {
  if (!rod) return CrossSection::plate(cfg.plate_width, cfg.plate_thickness, alpha_deg * kPi / 180.0);
  if (rod->shape == "cylinder") return CrossSection::cylinder(rod->size);
  if (rod->shape == "square") return CrossSection::square(rod->size);
  if (rod->shape == "half-cylinder")
    throw InputError("export: the half cylinder is not exported: it needs an intersect region, which this LAMMPS "
                     "(29 Sep 2021) refuses to move, and moving its parts instead gave wrong forces (Fz +3.5 N "
                     "against grft's -0.3 N in a test scene); cylinder and square are exported");
  throw InputError("export: rod shape '" + rod->shape + "': expected cylinder or square");
}

// The pressed rod's motion as grft's intrude() runs it.
IntrusionConfig press_config(const SweepConfig& cfg) {
  IntrusionConfig ic;
  ic.motion = {MotionSegment{{0.0, -cfg.drag.speed}, 0.0, cfg.drag.travel / cfg.drag.speed}};
  ic.depth = cfg.drag.depth;
  return ic;
}

Setup setup(const World& bed, double surface_z, const SweepConfig& cfg, double alpha_deg, const LammpsRod* rod) {
  Setup s{body_section(cfg, alpha_deg, rod), {}, 0, 0};
  if (rod && rod->press) {  // placed, sampled and timed as intrude() does it
    const IntrusionConfig ic = press_config(cfg);
    s.position = plan_start(bed, surface_z, Intruder(s.plate), ic);
    s.per_sample = std::max(1L, std::lround(cfg.drag.sample_travel / cfg.drag.speed / bed.dt()));
    s.samples = static_cast<std::size_t>(
        std::floor(ic.motion[0].duration / (static_cast<double>(s.per_sample) * bed.dt()) + 1e-9));
    return s;
  }
  const DragPlan plan = plan_drag(bed, surface_z, Intruder(s.plate), cfg.drag);  // as drag() places it
  s.position = plan.start;
  s.per_sample = plan.per_sample;
  s.samples = plan.samples;
  return s;
}

// The largest divisor of per_sample that is at most half a collision time in steps
// (dt_safety / 2): how often the deck sums the face forces.
long face_sampling(long per_sample, double dt_safety) {
  const long cap = std::max(1L, static_cast<long>(dt_safety / 2));
  for (long d = std::min(cap, per_sample); d > 1; --d)
    if (per_sample % d == 0) return d;
  return 1;
}

std::string coeff_args(const LammpsCoeff& c) {
  return std::string(c.hooke ? "hooke " : "hertz ") + num(c.kn) + " " + num(c.eta_n0) + " damping " +
         (c.hooke ? "velocity" : "viscoelastic") + " tangential linear_nohistory " + num(c.x_gamma_t) + " " +
         num(c.mu) + " limit_damping";
}

void write_deck(const std::string& path, const World& w, const SweepConfig& cfg, double alpha_deg, const Setup& s,
                const std::vector<double>& rs, double overlap_ref, double surface_z, const LammpsRod* rod) {
  const ContactLaw& law = w.law();
  const double a = alpha_deg * kPi / 180.0;
  auto mass = [&](double r) { return w.spec().mass(2.0 * r); };
  const long steps = s.per_sample * static_cast<long>(s.samples);
  write_file_atomic(path, [&](std::ostream& o) {
    o << std::setprecision(17);
    o << "# grft dem export-lammps: plate drag at alpha = " << alpha_deg << " deg (grft's reduced DEM scene).\n"
      << "# Run: mpirun -np N lmp -in in.drag   (one run: LAMMPS derives the plate's velocity from its\n"
      << "# displacement since the region was defined, so the drag must not be split across runs).\n"
      << "# Contact law mapped term by term in docs/lammps.md; tangential regimes matched at overlap "
      << overlap_ref << " m.\n"
      << "# Output: forces.txt, per sample of " << s.per_sample << " steps: the plate's force (N, in the slab of "
      << "period ly) from contacts on the leading face, the trailing face and the ends.\n\n"
      << "units si\natom_style sphere\nboundary f p fm\ncomm_modify vel yes\nprocessors * 1 1\n"
      << "read_data data.grains\n\n";
    for (std::size_t t = 0; t < rs.size(); ++t) o << "group t" << t + 1 << " type " << t + 1 << '\n';
    o << "\npair_style granular\n";
    for (std::size_t i = 0; i < rs.size(); ++i)
      for (std::size_t j = i; j < rs.size(); ++j)
        o << "pair_coeff " << i + 1 << ' ' << j + 1 << ' '
          << coeff_args(lammps_coeff(law, law.mu_pp, rs[i], mass(rs[i]), rs[j], mass(rs[j]), overlap_ref)) << '\n';
    o << "\nneighbor " << w.numerics().skin * w.spec().d_small << " bin\nneigh_modify delay 0 every 1 check yes\n"
      << "timestep " << w.dt() << "\nfix gravity all gravity " << w.gravity() << " vector 0 0 -1\n"
      << "fix integrate all nve/sphere\n\n# frictionless walls: x = 0, x = lx, floor z = 0 (one fix per grain size)\n";
    for (std::size_t t = 0; t < rs.size(); ++t) {
      const std::string c = coeff_args(lammps_coeff(law, 0.0, rs[t], mass(rs[t]), 0, 0, overlap_ref));
      o << "fix xwalls_t" << t + 1 << " t" << t + 1 << " wall/gran granular " << c << " xplane 0 " << w.box().lx << '\n'
        << "fix floor_t" << t + 1 << " t" << t + 1 << " wall/gran granular " << c << " zplane 0 NULL\n";
    }
    const double hw = 0.5 * cfg.plate_width, ht = 0.5 * cfg.plate_thickness;
    const double X0 = s.position.x(), Z0 = s.position.y();
    const bool press = rod && rod->press;
    // The rod's displacement: along +x (a drag) or -z (a press) at the drag speed.
    const std::string move = press ? " move NULL NULL v_dz" : " move v_dx NULL NULL";
    if (press) o << "\nvariable dz equal vdisplace(0," << -cfg.drag.speed << ")\n";
    else o << "\nvariable dx equal vdisplace(0," << cfg.drag.speed << ")\n";
    if (!rod) {
      o << "# the plate: width " << cfg.plate_width << " m along its tangent (cos a, sin a), thickness "
        << cfg.plate_thickness << " m, spanning y; rotated by alpha about -y through its centre,\n"
        << "# then moved along +x at " << cfg.drag.speed << " m/s from its start (" << X0 << ", " << Z0 << ")\n"
        << "variable alpha equal " << a << "\n"
        << "region plate block " << X0 - hw << ' ' << X0 + hw << " INF INF " << Z0 - ht << ' ' << Z0 + ht
        << " side out move v_dx NULL NULL rotate v_alpha " << X0 << " 0 " << Z0 << " 0 -1 0 units box\n";
    } else {
      // grft's rod sections, centred on their bounding box; every contact counts (no faces).
      const double r = 0.5 * rod->size;
      o << "# the rod: " << rod->shape << ", " << rod->size << " m, spanning y, moved along " << (press ? "-z" : "+x")
        << " at " << cfg.drag.speed << " m/s from its start (" << X0 << ", " << Z0 << ")\n";
      if (rod->shape == "cylinder") {
        o << "region plate cylinder y " << X0 << ' ' << Z0 << ' ' << r << " INF INF side out" << move << " units box\n";
      } else if (rod->shape == "square") {
        o << "region plate block " << X0 - r << ' ' << X0 + r << " INF INF " << Z0 - r << ' ' << Z0 + r
          << " side out" << move << " units box\n";
      }
    }
    for (std::size_t t = 0; t < rs.size(); ++t)
      o << "fix plate_t" << t + 1 << " t" << t + 1 << " wall/gran/region granular "
        << coeff_args(lammps_coeff(law, law.mu_pi, rs[t], mass(rs[t]), 0, 0, overlap_ref))
        << " region plate contacts\n";
    // Which face a contact is on, without per-atom variables (LAMMPS evaluates those per atom
    // and step at ~0.3 us each, more than the whole simulation): a grain touches the leading
    // face's interior exactly when its centre lies within its radius in front of that face and
    // over it, i.e. inside a block region over the face, moving and rotated with the plate
    // (the same rule as grft's closest-point normal test). Same for the trailing face; the
    // ends are the rest.
    const double reach = 1.5 * rs.back();
    const long every = face_sampling(s.per_sample, w.numerics().dt_safety);
    auto side_region = [&](const char* name, double z0, double z1) {
      o << "region " << name << " block " << s.position.x() - hw << ' ' << s.position.x() + hw << " INF INF "
        << s.position.y() + z0 << ' ' << s.position.y() + z1 << " side in move v_dx NULL NULL rotate v_alpha "
        << s.position.x() << " 0 " << s.position.y() << " 0 -1 0 units box\n";
    };
    std::string cols;
    for (std::size_t t = 0; t < rs.size(); ++t)
      cols += " f_plate_t" + std::to_string(t + 1) + "[2] f_plate_t" + std::to_string(t + 1) + "[4]";
    const std::vector<const char*> parts =
        rod ? std::vector<const char*>{"total"} : std::vector<const char*>{"lead", "trail", "total"};
    if (!rod) {
      o << "\n# the faces: the leading face's outward normal is (sin a, 0, -cos a), body -z\n";
      side_region("lead_face", -ht - reach, -ht);
      side_region("trail_face", ht, ht + reach);
      o << "compute lead all reduce/region lead_face sum" << cols << "\ncompute trail all reduce/region trail_face sum"
        << cols << '\n';
    }
    o << "compute total all reduce sum" << cols << '\n';
    std::string out;
    for (const char* c : parts)
      for (std::size_t k = 0; k < 2 * rs.size(); ++k) out += " c_" + std::string(c) + "[" + std::to_string(k + 1) + "]";
    o << "# forces.txt: step, then the force ON THE GRAINS (x, z per grain size) summed over "
      << (rod ? "all contacts" : "the leading\n# face, the trailing face and all contacts")
      << "; the intruder feels minus these (grft dem import-lammps)\n"
      << "# sampled every " << every << " steps (" << s.per_sample / every << " values per sample of " << s.per_sample
      << " steps): the face sums cost LAMMPS more than a step, and " << every << " steps is under half a\n"
      << "# collision time, so the sample mean is the same time average with the same statistics\n"
      << "fix forces all ave/time " << every << ' ' << s.per_sample / every << ' ' << s.per_sample << out << " file "
      << kForcesFile << "\n"
      << "thermo " << 20 * s.per_sample << "\nthermo_style custom step time atoms c_total[1] c_total[2] cpu\n"
      << "thermo_modify lost error\n"
      << "# " << s.samples << " samples x " << s.per_sample << " steps = " << steps << " steps, "
      << cfg.drag.travel << " m of travel; free surface at z = " << surface_z << " m\n"
      << "run " << steps << '\n';
  });
}

std::string scene_text(const SweepConfig& cfg, const BedInfo& info, const World& bed, const Setup& s,
                       double overlap_ref, const LammpsRod* rod) {
  std::ostringstream o;
  o << "# grft dem export-lammps: the scene's identity (as a grft sweep's parameters.txt) and what import needs\n"
    << sweep_identity(cfg) << "engine: lammps (pair_style granular)\n";
  if (rod) {
    o << "rod_shape: " << rod->shape << "\nrod_size_m: " << num(rod->size);
    if (rod->press) o << "\nrod_press: 1\nrod_start_z_m: " << num(s.position.y());
  } else {
    o << "alphas_deg:";
    for (double a : cfg.alpha_deg) o << ' ' << num(a);
  }
  o << "\ndt_s: " << num(bed.dt()) << "\nsteps_per_sample: " << s.per_sample << "\nsamples: " << s.samples
    << "\ngrain_types: " << radii(bed.grains()).size() << "\nslab_ly_m: " << num(bed.box().ly)
    << "\nsurface_z_m: " << num(info.surface_z) << "\nbulk_fraction: " << num(info.bulk_fraction)
    << "\nbed_grains: " << bed.grains().size() << "\noverlap_ref_m: " << num(overlap_ref) << "\n";
  return o.str();
}

// "Loop time of X on P procs for S steps with N atoms" from log.lammps.
void read_log(const std::string& path, LammpsAngle& a, std::string* version) {
  const engine::LogRuns r = engine::read_log_runs(path);
  if (version && !r.first_line.empty()) *version = r.first_line;
  if (r.seconds <= 0) return;
  a.wall_seconds = r.seconds;
  a.procs = r.procs;
  a.atoms = r.atoms;
  a.particle_steps_per_second = r.steps * static_cast<double>(r.atoms) / r.seconds;
}

}  // namespace

LammpsCoeff lammps_coeff(const ContactLaw& law, double mu, double r_i, double m_i, double r_j, double m_j,
                         double overlap_ref) {
  require(r_i > 0 && m_i > 0 && r_j >= 0 && m_j >= 0, "lammps_coeff: radii and masses must be positive (0: a wall)");
  require_positive(overlap_ref, "LAMMPS tangential matching overlap");
  const double R = r_j > 0 ? r_i * r_j / (r_i + r_j) : r_i;
  const double m = m_j > 0 ? m_i * m_j / (m_i + m_j) : m_i;
  LammpsCoeff c{};
  const double k = law.pair_k(r_i, r_j);  // the paper's k, or the pair's material stiffness
  c.hooke = law.hooke;
  // Hooke: F = k delta + G_n delta' is LAMMPS's hooke k_n with damping velocity (eta_n = eta_n0).
  c.kn = law.hooke ? k : k / std::sqrt(R);
  c.eta_n0 = law.hooke ? law.gn : law.gn / (std::sqrt(R) * m);
  c.x_gamma_t = mu > 0 ? mu * k * overlap_ref / (law.gn * law.slip_speed) : 0.0;
  c.mu = mu;
  return c;
}

double lammps_overlap_ref(const World& bed, double surface_z, double depth) {
  const Grains& g = bed.grains();
  const double zc = surface_z - depth, band = 4 * kPD, ly = bed.box().ly;
  std::vector<std::size_t> near;
  for (std::size_t i = 0; i < g.size(); ++i)
    if (std::abs(g.z[i] - zc) < band + g.r[i]) near.push_back(i);
  double sum = 0;
  long n = 0;
  for (std::size_t a = 0; a < near.size(); ++a)
    for (std::size_t b = a + 1; b < near.size(); ++b) {
      const std::size_t i = near[a], j = near[b];
      double dy = g.y[i] - g.y[j];
      dy -= ly * std::round(dy / ly);
      const double dx = g.x[i] - g.x[j], dz = g.z[i] - g.z[j];
      const double d = std::sqrt(dx * dx + dy * dy + dz * dz), ov = g.r[i] + g.r[j] - d;
      if (ov > 0 && std::abs(0.5 * (g.z[i] + g.z[j]) - zc) < band) {
        sum += ov;
        ++n;
      }
    }
  require(n > 0, "export: no touching grains within 4 PD of the plate's depth; is the bed settled?");
  return sum / static_cast<double>(n);
}

LammpsExportReport export_lammps(const World& bed, const BedInfo& info, const SweepConfig& cfg, const std::string& dir,
                                 double overlap_ref, const LammpsRod* rod) {
  cfg.drag.validate();
  require(
      !bed.law().history,
      "export: the history spring is not exported: LAMMPS's linear_history (constant k_t) and mindlin (k_t = 8 G* a) "
      "differ from grft's k_t = ratio (3/2) k sqrt(delta); run grft's DEM, export the paper's regularised law, or "
      "export the scene to LIGGGHTS, which maps the history spring (grft dem export --engine liggghts)");
  require(bed.law().grain_rotation,
          "export: grains without rotation are not exported (LAMMPS's nve/sphere turns them)");
  require(bed.law().mu_roll == 0.0,
          "export: rolling resistance is not exported: grft's is the constant directional torque model, LAMMPS's "
          "granular style has only 'rolling sds' (a spring-dashpot-slider); export with --mu-roll 0");
  if (rod) {
    require_positive(rod->size, "rod size");
    body_section(cfg, 0, rod);  // names a bad shape
  } else {
    require(!cfg.alpha_deg.empty(), "export: no plate angles given");
    for (double a : cfg.alpha_deg)
      require(std::isfinite(a) && a >= 0 && a <= 180, "export: plate angles must be in [0, 180] degrees");
    require_positive(cfg.plate_width, "plate width");
    require_positive(cfg.plate_thickness, "plate thickness (LAMMPS needs a block region of non-zero thickness)");
  }
  const std::vector<double> rs = radii(bed.grains());
  require(!rs.empty(), "export: the bed has no grains");
  require(rs.size() <= 16, "export: the bed has " + std::to_string(rs.size()) +
                               " grain sizes; one LAMMPS atom type per size is written, at most 16 are supported");
  LammpsExportReport rep;
  rep.grains = bed.grains().size();
  // A pressed rod: matched at the middle of the depths it travels through.
  const double ref_depth = rod && rod->press ? std::max(cfg.drag.depth, 0.0) + 0.5 * cfg.drag.travel : cfg.drag.depth;
  rep.overlap_ref = overlap_ref > 0 ? overlap_ref : lammps_overlap_ref(bed, info.surface_z, ref_depth);
  const std::vector<double> angles = rod ? std::vector<double>{90.0} : cfg.alpha_deg;
  const Setup s0 = setup(bed, info.surface_z, cfg, angles.front(), rod);
  rep.steps = s0.per_sample * static_cast<long>(s0.samples);
  make_dir(dir);
  const std::string scene = scene_text(cfg, info, bed, s0, rep.overlap_ref, rod), scene_path = dir + "/" + kSceneFile;
  if (exists(scene_path))
    require(read_file(scene_path) == scene,
            dir + " holds an exported scene with other parameters (see its " + kSceneFile + "); use another directory");
  double ztop = 0;
  for (std::size_t i = 0; i < bed.grains().size(); ++i) ztop = std::max(ztop, bed.grains().z[i] + bed.grains().r[i]);
  const double zhi = 2 * std::max(ztop, info.surface_z);
  for (double a : angles) {
    const Setup s = setup(bed, info.surface_z, cfg, a, rod);
    World w = copy_world(bed);
    Intruder body(s.plate);
    body.position = s.position;
    remove_overlapping(w.grains_mut(), body);
    const std::string ad = dir + "/" + (rod ? "rod_" + rod->shape : angle_dir(a));
    make_dir(ad);
    write_data(ad + "/data.grains", w, rs, zhi);
    write_deck(ad + "/in.drag", w, cfg, a, s, rs, rep.overlap_ref, info.surface_z, rod);
    rep.decks.push_back(ad + "/in.drag");
  }
  write_file_atomic(dir + "/run-lammps", [&](std::ostream& o) {
    o << "#!/usr/bin/env bash\n# Runs every exported angle with LAMMPS: run-lammps [RANKS] (default 2). Each angle's\n"
      << "# forces.txt and log.lammps land in its directory; then: grft dem import-lammps " << dir << "\n"
      << "set -euo pipefail\nnp=${1:-2}\ncd \"$(dirname \"$0\")\"\nfor d in " << (rod ? "rod_*/" : "alpha_*/")
      << "; do\n"
      << "  echo \"== $d (mpirun -np $np lmp)\" >&2\n"
      << "  (cd \"$d\" && mpirun --allow-run-as-root --oversubscribe -np \"$np\" lmp -in in.drag -log log.lammps "
         "-screen none)\ndone\n";
  });
  ::chmod((dir + "/run-lammps").c_str(), 0755);
  write_file_atomic(scene_path, [&](std::ostream& o) { o << scene; });
  return rep;
}

std::vector<LammpsAngle> import_lammps(const std::string& dir, std::vector<double>* missing) {
  const std::string scene_path = dir + "/" + kSceneFile;
  require(exists(scene_path), dir + ": no " + kSceneFile + " (not a directory written by grft dem export-lammps)");
  const auto keys = parse_keys(read_file(scene_path));
  const double speed = key_number(keys, "speed_m_s", scene_path), dt = key_number(keys, "dt_s", scene_path);
  const double ly = key_number(keys, "slab_ly_m", scene_path), length = key_number(keys, "plate_length_m", scene_path);
  const double width = key_number(keys, "plate_width_m", scene_path);
  const double per_sample = key_number(keys, "steps_per_sample", scene_path);
  const double types_d = key_number(keys, "grain_types", scene_path);
  require(types_d >= 1 && types_d <= 16 && types_d == std::floor(types_d), scene_path + ": grain_types must be 1..16");
  const auto types = static_cast<std::size_t>(types_d);
  require(speed > 0 && dt > 0 && ly > 0 && length > 0 && width > 0 && per_sample >= 1,
          scene_path + ": speed, dt, slab, plate length and width must be positive");
  const auto rod_it = keys.find("rod_shape");
  const std::string rod = rod_it == keys.end() ? std::string() : rod_it->second;
  const std::size_t parts = rod.empty() ? 3 : 1;  // lead, trail, total; a rod: total only
  const std::size_t ncol = 1 + 2 * parts * types;
  std::vector<double> alphas;
  if (!rod.empty()) {
    alphas.push_back(std::nan(""));
  } else {
    const auto it = keys.find("alphas_deg");
    require(it != keys.end(), scene_path + ": missing key 'alphas_deg'");
    std::istringstream in(it->second);
    std::string w;
    while (in >> w) {
      double a = 0;
      require(parse_double(w, a) && a >= 0 && a <= 180, scene_path + ": bad angle '" + w + "' in alphas_deg");
      alphas.push_back(a);
    }
  }
  std::vector<LammpsAngle> out;
  for (double a : alphas) {
    const std::string ad = dir + "/" + (rod.empty() ? angle_dir(a) : "rod_" + rod), fpath = ad + "/" + kForcesFile;
    if (!exists(fpath)) {
      if (missing) missing->push_back(a);
      continue;
    }
    LammpsAngle la;
    la.alpha_deg = a;
    la.rod = rod;
    DragResult& r = la.result;
    r.intruder = rod.empty() ? "plate" : rod;
    const double scale = length / ly;
    const std::string about = std::string("step, then x and z per grain size for ") +
                              (rod.empty() ? "lead, trail, total" : "all contacts");
    for (const std::vector<double>& v : engine::read_rows(fpath, ncol, about)) {
      // Columns hold the force on the grains; the plate feels minus it.
      double f[6] = {0, 0, 0, 0, 0, 0};  // lead x z, trail x z, total x z
      for (std::size_t part = 0; part < parts; ++part)
        for (std::size_t k = 0; k < types; ++k) {
          f[2 * part] -= v[1 + part * 2 * types + 2 * k];
          f[2 * part + 1] -= v[2 + part * 2 * types + 2 * k];
        }
      if (!rod.empty()) {  // a rod: every contact counts as leading (as in grft's drag)
        f[4] = f[0];
        f[5] = f[1];
      }
      r.travel.push_back(speed * v[0] * dt);
      r.lead_fx.push_back(f[0] * scale);
      r.lead_fz.push_back(f[1] * scale);
      r.trail_fx.push_back(f[2] * scale);
      r.trail_fz.push_back(f[3] * scale);
      r.edge_fx.push_back((f[4] - f[0] - f[2]) * scale);
      r.edge_fz.push_back((f[5] - f[1] - f[3]) * scale);
    }
    require(r.travel.size() >= 20, fpath + ": " + std::to_string(r.travel.size()) +
                                       " samples; at least 20 are needed (did the LAMMPS run finish?)");
    r.steps = std::lround(r.travel.back() / (speed * dt));
    if (keys.count("rod_press")) {
      // Depth of the centre at each sample's middle; the fit over the wholly submerged samples.
      const double z0 = key_number(keys, "rod_start_z_m", scene_path),
                   surface = key_number(keys, "surface_z_m", scene_path);
      const double half = 0.5 * key_number(keys, "rod_size_m", scene_path);
      std::vector<double> dep, fx, fz;
      for (std::size_t k = 0; k < r.travel.size(); ++k) {
        const double d = surface - z0 + r.travel[k] - 0.5 * speed * (per_sample - 1.0) * dt;  // as intrude()
        la.depth.push_back(d);
        if (d - half > 0.0) {
          dep.push_back(d);
          fx.push_back(r.lead_fx[k] + r.trail_fx[k] + r.edge_fx[k]);
          fz.push_back(r.lead_fz[k] + r.trail_fz[k] + r.edge_fz[k]);
        }
      }
      require(dep.size() >= 20, fpath + ": fewer than 20 samples with the rod submerged; no force-depth fit");
      la.fit_x = block_line_fit(dep, fx, 0, dep.size());
      la.fit_z = block_line_fit(dep, fz, 0, dep.size());
    }
    summarise_series(r);
    if (rod.empty()) la.stress = plate_stress(r, a * kPi / 180.0, width, length);
    else la.stress = {std::nan(""), std::nan(""), std::nan(""), std::nan("")};
    read_log(ad + "/log.lammps", la, nullptr);
    out.push_back(std::move(la));
  }
  return out;
}

PlateTable lammps_table(const std::string& dir, const std::vector<LammpsAngle>& angles) {
  const std::string scene_path = dir + "/" + kSceneFile;
  const std::string text = read_file(scene_path);
  const auto keys = parse_keys(text);
  std::vector<SweepRow> rows;
  for (const auto& a : angles) {
    SweepRow row{};
    row.alpha_deg = a.alpha_deg;
    row.stress = a.stress;
    row.drift = a.result.drift;
    row.steady_travel = a.result.travel[a.result.steady_from];
    row.window = a.result.travel.size() - a.result.steady_from;
    rows.push_back(row);
  }
  require(angles.empty() || angles.front().rod.empty(), dir + ": a rod scene has no plate table");
  require(!rows.empty() && rows.front().alpha_deg == 0.0 && rows.back().alpha_deg == 180.0,
          dir + ": the imported angles must span 0 to 180 degrees for a plate table (run the missing angles)");
  BedReport bed;
  bed.grains = static_cast<std::size_t>(key_number(keys, "bed_grains", scene_path));
  bed.bulk_fraction = key_number(keys, "bulk_fraction", scene_path);
  bed.surface_z = key_number(keys, "surface_z_m", scene_path);
  // The identity lines are the scene file's, minus the import-only keys.
  std::string identity;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') identity += line + "\n";
  PlateTable t = sweep_table(identity, key_number(keys, "depth_m", scene_path), rows, bed);
  TableMetadata m = t.metadata();
  m.set("medium", "bidisperse glass spheres (LAMMPS pair_style granular run of a grft DEM scene, Ding, Gravish & "
                  "Goldman PRL 2011 contact law; docs/lammps.md)");
  LammpsAngle probe;
  std::string version;
  read_log(dir + "/" + angle_dir(angles.front().alpha_deg) + "/log.lammps", probe, &version);
  if (!version.empty()) m.set("lammps_version", version);
  return PlateTable(t.rows(), m);
}

}  // namespace grft::dem
