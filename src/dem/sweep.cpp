#include "grft/dem/sweep.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "grft/dem/checkpoint.hpp"
#include "grft/io.hpp"
#include "grft/plane/section.hpp"
#include "grft_git_commit.h"
#include "grft/angles.hpp"

namespace grft::dem {

namespace {
using grft::kPi;  // grft/angles.hpp

bool exists(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0;
}

}  // namespace

std::vector<double> read_part_values(const std::string& path, const std::string& header, std::size_t count,
                                     const std::string& what) {
  const std::string text = read_file(path);
  std::istringstream in(text);
  std::string head, line;
  std::getline(in, head);
  std::getline(in, line);
  require(trim(head) == header, path + ": not " + what + " (header differs); delete it to recompute");
  std::vector<double> v;
  std::stringstream ls(line);
  std::string cell;
  while (std::getline(ls, cell, ',')) {
    double x = 0;
    require(parse_double(trim(cell), x), path + ": '" + cell + "' is not a number; delete the file to recompute");
    v.push_back(x);
  }
  require(v.size() == count, path + ": expected " + std::to_string(count) + " values, got " + std::to_string(v.size()) +
                                 "; delete it to recompute");
  return v;
}

std::string grain_classes(const GrainSpec& g) {
  std::string s;
  for (std::size_t k = 0; k < g.class_diameters.size(); ++k)
    s += (k ? " " : "") + format_double(g.class_diameters[k]) + ":" + format_double(g.class_fractions[k]);
  return s;
}

std::string bed_identity(const BedConfig& b) {
  std::ostringstream s;
  s << std::setprecision(17);
  s << "grain_d_small_m: " << b.grains.d_small << "\ngrain_d_large_m: " << b.grains.d_large
    << "\ngrain_density_kg_m3: " << b.grains.density << "\ngrain_fraction_small: " << b.grains.fraction_small
    << (b.grains.uniform ? "\ngrain_sizes: uniform between d_small and d_large" : "")
    << (b.grains.classes() ? "\ngrain_classes: " + grain_classes(b.grains) : std::string())
    << (b.gravity != 9.81 ? "\ngravity_m_s2: " + format_double(b.gravity) : std::string())
    << (b.law.material() ? "\ncontact_youngs_modulus_Pa: " + format_double(b.law.youngs_modulus) +
                               "\ncontact_poisson_ratio: " + format_double(b.law.poisson_ratio)
                         : std::string())
    << (b.law.history ? "\ncontact_tangential: history spring, ratio " + format_double(b.law.tangential_ratio)
                      : std::string())
    << (b.law.hooke ? "\ncontact_normal: hooke" : "")
    << "\ncontact_k: " << b.law.k << "\ncontact_gn: " << b.law.gn << "\nmu_pp: " << b.law.mu_pp
    << "\nmu_pi: " << b.law.mu_pi << "\nslip_speed_m_s: " << b.law.slip_speed
    << (b.law.mu_roll > 0.0 ? "\nmu_roll: " + format_double(b.law.mu_roll) : std::string())
    << (b.law.grain_rotation ? "" : "\ngrain_rotation: off")
    << "\nimpact_speed_m_s: " << b.numerics.impact_speed << "\ndt_safety: " << b.numerics.dt_safety
    << "\nskin: " << b.numerics.skin << "\nmax_overlap: " << b.numerics.max_overlap
    << "\nbed_lx_m: " << b.lx << "\nbed_ly_m: " << b.ly << "\nbed_fill_depth_m: " << b.depth
    << "\ntarget_fraction: " << b.target_fraction << "\nseed: " << b.seed << "\nsettle_speed_m_s: " << b.settle_speed;
  if (b.sleep.on())
    s << "\nsleep_speed_m_s: " << b.sleep.speed << "\nsleep_force_weights: " << b.sleep.force
      << "\nsleep_check_steps: " << b.sleep.check_steps;
  return s.str();
}

std::string sweep_identity(const SweepConfig& c) {
  std::ostringstream s;
  s << std::setprecision(17) << bed_identity(c.bed)
    << "\nbed_file: " << c.bed_file << "\nspeed_m_s: " << c.drag.speed << "\ndepth_m: " << c.drag.depth
    << "\ntravel_m: " << c.drag.travel << "\nstart_gap_m: " << c.drag.start_gap
    << "\nsample_travel_m: " << c.drag.sample_travel << "\nplate_length_m: " << c.drag.length
    << "\nplate_width_m: " << c.plate_width << "\nplate_thickness_m: " << c.plate_thickness << "\n" << c.medium;
  return s.str();
}

namespace {

std::string part_path(const std::string& dir, double a) {
  std::ostringstream s;
  s << dir << "/alpha_" << std::fixed << std::setprecision(3) << a << ".csv";
  return s.str();
}

const char* kPartHeader =
    "alpha_deg,sigma_Pa,sigma_err_Pa,tau_Pa,tau_err_Pa,W_N,psi_rad,area_m2,drift,steady_from_m,max_overlap,"
    "wall_s,particle_steps_per_s,grains,removed,window_samples";

std::string part_line(const SweepRow& r) {
  std::ostringstream s;
  s << std::setprecision(17) << r.alpha_deg << ',' << r.stress.sigma << ',' << r.stress.sigma_err << ','
    << r.stress.tau << ',' << r.stress.tau_err << ',' << r.weight << ',' << r.psi << ',' << r.area << ','
    << r.drift << ',' << r.steady_travel << ',' << r.max_overlap << ',' << r.wall_seconds << ',' << r.rate << ','
    << r.grains << ',' << r.removed << ',' << r.window;
  return s.str();
}

SweepRow parse_part(const std::string& path) {
  const std::vector<double> v = read_part_values(path, kPartHeader, 16, "a sweep part file");
  SweepRow r{};
  r.alpha_deg = v[0];
  r.stress = {v[1], v[2], v[3], v[4]};
  r.weight = v[5]; r.psi = v[6]; r.area = v[7]; r.drift = v[8]; r.steady_travel = v[9]; r.max_overlap = v[10];
  r.wall_seconds = v[11]; r.rate = v[12];
  r.grains = static_cast<std::size_t>(v[13]);
  r.removed = static_cast<std::size_t>(v[14]);
  r.window = static_cast<std::size_t>(v[15]);
  return r;
}

std::string fmt(double x) { return format_double(x); }
}  // namespace

void require_bed_matches(World& bed, const BedConfig& c, const std::string& name) {
  // The rolling resistance, the grains' rotation and the overlap bound are the run's (see the
  // header): not compared, adopted.
  bed.set_rolling_resistance(c.law.mu_roll);
  bed.set_grain_rotation(c.law.grain_rotation);
  bed.set_max_overlap(c.numerics.max_overlap);
  std::string diff;
  auto cmp = [&](const char* what, double file, double asked) {
    if (file != asked)
      diff +=
          std::string(diff.empty() ? "" : "; ") + what + " is " + fmt(file) + " in the bed, " + fmt(asked) + " asked";
  };
  cmp("d_small", bed.spec().d_small, c.grains.d_small);
  cmp("d_large", bed.spec().d_large, c.grains.d_large);
  cmp("density", bed.spec().density, c.grains.density);
  cmp("uniform size range (1: yes)", bed.spec().uniform, c.grains.uniform);
  if (!c.grains.uniform && !c.grains.classes())
    cmp("fraction_small", bed.spec().fraction_small, c.grains.fraction_small);
  if (grain_classes(bed.spec()) != grain_classes(c.grains))
    diff += std::string(diff.empty() ? "" : "; ") + "grain classes (d:fraction) are '" + grain_classes(bed.spec()) +
            "' in the bed, '" + grain_classes(c.grains) + "' asked";
  cmp("gravity", bed.gravity(), c.gravity);
  cmp("periodic in y (1: yes; 0: walls)", bed.box().periodic_y, c.periodic_y);
  cmp("k", bed.law().k, c.law.k);
  cmp("Young's modulus", bed.law().youngs_modulus, c.law.youngs_modulus);
  cmp("Poisson's ratio", bed.law().poisson_ratio, c.law.poisson_ratio);
  cmp("history spring (1: yes)", bed.law().history, c.law.history);
  cmp("Hookean normal law (1: yes)", bed.law().hooke, c.law.hooke);
  if (c.law.history) cmp("tangential_ratio", bed.law().tangential_ratio, c.law.tangential_ratio);
  cmp("G_n", bed.law().gn, c.law.gn);
  cmp("mu_pp", bed.law().mu_pp, c.law.mu_pp);
  cmp("mu_pi", bed.law().mu_pi, c.law.mu_pi);
  cmp("slip_speed", bed.law().slip_speed, c.law.slip_speed);
  cmp("impact_speed", bed.numerics().impact_speed, c.numerics.impact_speed);
  cmp("dt_safety", bed.numerics().dt_safety, c.numerics.dt_safety);
  cmp("skin", bed.numerics().skin, c.numerics.skin);
  cmp("lx", bed.box().lx, c.lx);
  cmp("ly", bed.box().ly, c.ly);
  require(diff.empty(), name + " was prepared with other parameters than the options ask for: " + diff +
                            ". Leave those options at the bed's values or prepare a new bed.");
}

void SweepConfig::validate() const {
  bed.validate();
  drag.validate();
  require(alpha_deg.size() >= 3, "sweep: need at least 3 angles");
  for (std::size_t i = 0; i < alpha_deg.size(); ++i) {
    require(std::isfinite(alpha_deg[i]) && alpha_deg[i] >= 0 && alpha_deg[i] <= 180,
            "sweep: angles must be in [0, 180] degrees");
    if (i) require(alpha_deg[i] > alpha_deg[i - 1], "sweep: angles must increase");
  }
  require(alpha_deg.front() == 0.0 && alpha_deg.back() == 180.0,
          "sweep: the angles must start at 0 and end at 180 degrees (a plate table spans [0, 180])");
  require_positive(plate_width, "sweep plate_width");
  require_positive(plate_thickness, "sweep plate_thickness");
}

PlateTable sweep_table(const SweepConfig& cfg, const std::vector<SweepRow>& rows, const BedReport& bed) {
  return sweep_table(sweep_identity(cfg), cfg.drag.depth, rows, bed);
}

PlateTable sweep_table(const std::string& identity, double depth, const std::vector<SweepRow>& rows,
                       const BedReport& bed) {
  // A plate table holds sigma >= 0. A DEM mean below zero within two standard errors (an
  // edge-on plate at 0 or 180 degrees) is set to 0 and listed in the metadata; one further
  // below is a failed measurement and stops the run.
  std::vector<PlateRow> pr;
  std::string clamped;
  for (const auto& r : rows) {
    double sg = r.stress.sigma;
    if (sg < 0.0) {
      if (sg + 2.0 * r.stress.sigma_err < 0.0)
        throw SimulationError("sweep: sigma at alpha = " + fmt(r.alpha_deg) + " deg is " + fmt(sg) + " +- " +
                              fmt(r.stress.sigma_err) + " Pa, negative beyond two standard errors; the leading side "
                              "is pulled, which a plate table cannot hold: check the plate's orientation and travel");
      clamped += (clamped.empty() ? "" : " ") + fmt(r.alpha_deg) + ":" + fmt(sg);
      sg = 0.0;
    }
    pr.push_back({r.alpha_deg, sg, r.stress.tau, r.stress.sigma_err, r.stress.tau_err});
  }
  TableMetadata m;
  if (!clamped.empty()) m.set("sigma_set_to_zero_alpha_deg_was_Pa", clamped);
  m.set("source", "dem");
  m.set("depth_m", fmt(depth));
  m.set("medium", "bidisperse glass spheres (grft reduced DEM, Ding, Gravish & Goldman PRL 2011 contact law)");
  std::istringstream d(identity);
  std::string line;
  while (std::getline(d, line)) {
    const auto c = line.find(": ");
    if (c == std::string::npos || c + 2 >= line.size()) continue;
    m.set(line.substr(0, c), line.substr(c + 2));
  }
  m.set("grains", std::to_string(bed.grains));
  m.set("bed_bulk_fraction", fmt(bed.bulk_fraction));
  m.set("bed_surface_z_m", fmt(bed.surface_z));
  m.set("errors", "one standard error from 10 block means over the steady window (MSER-5 start)");
  std::ostringstream w;
  for (const auto& r : rows) w << (w.tellp() > 0 ? " " : "") << fmt(r.alpha_deg) << ":" << fmt(r.steady_travel);
  m.set("steady_from_m_by_alpha", w.str());
  m.set("code", std::string("grft ") + GRFT_VERSION + " (" + GRFT_GIT_COMMIT + ")");
  return PlateTable(pr, m);
}

World open_sweep_workdir(const std::string& dir, const std::string& ident, const BedConfig& bed_cfg,
                         const std::string& bed_file, const Progress& progress, BedReport& rep, BedInfo& info) {
  if (!exists(dir)) require(::mkdir(dir.c_str(), 0755) == 0, "cannot create the work directory " + dir);
  const std::string ident_path = dir + "/parameters.txt";
  if (exists(ident_path)) {
    require(
        read_file(ident_path) == ident,
        dir + " holds a sweep with other parameters (see its parameters.txt); remove it or repeat the same options");
  } else {
    write_file_atomic(ident_path, [&](std::ostream& o) { o << ident; });
  }
  // The bed: given, cached, or prepared now.
  const std::string bed_path = bed_file.empty() ? dir + "/bed.grftdem" : bed_file;
  World bed = [&] {
    if (exists(bed_path)) {
      if (progress) progress(0.0, "bed: reading " + bed_path);
      World w = read_checkpoint(bed_path, info, bed_cfg.numerics.threads);
      require_bed_matches(w, bed_cfg, bed_path);
      return w;
    }
    require(bed_file.empty(), "bed file " + bed_file + " does not exist");
    World w = prepare_bed(bed_cfg, rep, progress);
    info = {rep.surface_z, rep.bulk_fraction, bed_cfg.seed};
    write_checkpoint(bed_path, w, info);
    return w;
  }();
  if (progress) {
    std::ostringstream s;
    s << "bed: " << bed.grains().size() << " grains, bulk fraction " << info.bulk_fraction << ", surface z = "
      << info.surface_z << " m; time step " << bed.dt() << " s = Hertz collision time " << bed.collision_time()
      << " s (lightest pair at " << bed.numerics().impact_speed << " m/s) / " << bed.numerics().dt_safety;
    progress(0.0, s.str());
  }
  bed.set_sleep(bed_cfg.sleep);
  rep.grains = bed.grains().size();
  rep.surface_z = info.surface_z;
  rep.bulk_fraction = info.bulk_fraction;
  return bed;
}

std::vector<SweepRow> plate_sweep(const SweepConfig& cfg, const std::string& out, const Progress& progress) {
  cfg.validate();
  BedReport rep;
  BedInfo info;
  World bed = open_sweep_workdir(out + ".parts", sweep_identity(cfg), cfg.bed, cfg.bed_file, progress, rep, info);
  const std::string dir = out + ".parts";
  std::vector<SweepRow> rows;
  for (std::size_t k = 0; k < cfg.alpha_deg.size(); ++k) {
    const double a = cfg.alpha_deg[k];
    const std::string pp = part_path(dir, a);
    if (exists(pp)) {
      rows.push_back(parse_part(pp));
      if (progress) progress(double(k + 1) / double(cfg.alpha_deg.size()), "alpha " + fmt(a) + " deg: kept from " + pp);
      continue;
    }
    const double alpha = a * kPi / 180.0;
    const CrossSection plate = CrossSection::plate(cfg.plate_width, cfg.plate_thickness, alpha);
    const Eigen::Vector2d n(std::sin(alpha), -std::cos(alpha));
    const DragResult r = drag(bed, info.surface_z, plate, n, cfg.drag, [&](double f, const std::string& s) {
      if (progress) progress((double(k) + f) / double(cfg.alpha_deg.size()), "alpha " + fmt(a) + " deg: " + s);
    });
    SweepRow row{};
    row.alpha_deg = a;
    row.stress = plate_stress(r, alpha, cfg.plate_width, cfg.drag.length);
    row.weight = r.flow.weight;
    row.psi = r.flow.psi;
    row.area = r.flow.area;
    row.drift = r.drift;
    row.steady_travel = r.travel.empty() ? 0.0 : r.travel[r.steady_from];
    row.max_overlap = r.max_overlap;
    row.wall_seconds = r.wall_seconds;
    row.rate = r.particle_steps_per_second;
    row.grains = r.grains;
    row.removed = r.removed;
    row.window = r.travel.size() - r.steady_from;
    write_file_atomic(pp, [&](std::ostream& o) { o << kPartHeader << '\n' << part_line(row) << '\n'; });
    rows.push_back(row);
  }
  sweep_table(cfg, rows, rep).write_csv(out);
  write_file_atomic(out + ".flow.csv", [&](std::ostream& o) {
    o << "# grft DEM sweep: up-flow region per angle (paper footnote 2); W for the plate length l\n";
    o << "alpha_deg,W_N,psi_deg,area_m2,drift,steady_from_m,max_overlap,grains,wall_s,particle_steps_per_s\n";
    for (const auto& r : rows)
      o << fmt(r.alpha_deg) << ',' << fmt(r.weight) << ',' << fmt(r.psi * 180.0 / kPi) << ',' << fmt(r.area) << ','
        << fmt(r.drift) << ',' << fmt(r.steady_travel) << ',' << fmt(r.max_overlap) << ',' << r.grains << ','
        << fmt(r.wall_seconds) << ',' << fmt(r.rate) << '\n';
  });
  return rows;
}

}  // namespace grft::dem
