#include "grft/dem/generic_sweep.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "grft/dem/checkpoint.hpp"
#include "grft/error.hpp"
#include "grft/io.hpp"
#include "grft/plane/section.hpp"
#include "grft_git_commit.h"
#include "grft/angles.hpp"

namespace grft::dem {

namespace {
using grft::kPi;  // grft/angles.hpp
std::string fmt(double x) { return format_double(x); }

// The plate at attack angle beta: CrossSection::plate takes tangent angles in [0, pi], and a
// thin plate at beta + 180 deg is the same plate.
CrossSection generic_plate(const GenericSweepConfig& c, double beta_deg) {
  const double b = beta_deg * kPi / 180.0;
  return CrossSection::plate(c.plate_width, c.plate_thickness, b < 0.0 ? b + kPi : b);
}

Eigen::Vector2d direction(double gamma_deg) {
  const double g = gamma_deg * kPi / 180.0;
  return {std::cos(g), -std::sin(g)};
}

std::string part_path(const std::string& dir, double b, double g, const char* kind = "node") {
  std::ostringstream s;
  s << dir << "/" << kind << "_b" << std::fixed << std::setprecision(3) << b << "_g" << g << ".csv";
  return s.str();
}

const char* kPartHeader =
    "beta_deg,gamma_deg,ax,az,ax_err,az_err,lead_ax,lead_az,lead_ax_err,lead_az_err,slope_ax,slope_az,slope_ax_err,"
    "slope_az_err,depth_from_m,depth_to_m,drift,max_overlap,wall_s,particle_steps_per_s,grains,removed,samples";

std::vector<double*> fields(GenericPoint& p) {
  return {&p.beta_deg,    &p.gamma_deg,    &p.ax,           &p.az,          &p.ax_err,       &p.az_err,
          &p.lead_ax,     &p.lead_az,      &p.lead_ax_err,  &p.lead_az_err, &p.slope_ax,     &p.slope_az,
          &p.slope_ax_err, &p.slope_az_err, &p.depth_from,  &p.depth_to,    &p.drift,        &p.max_overlap,
          &p.wall_seconds, &p.rate};
}

std::string part_line(GenericPoint p) {
  std::ostringstream s;
  s << std::setprecision(17);
  for (double* f : fields(p)) s << *f << ',';
  s << p.grains << ',' << p.removed << ',' << p.samples;
  return s.str();
}

GenericPoint parse_part(const std::string& path) {
  GenericPoint p;
  const auto f = fields(p);
  const std::vector<double> v = read_part_values(path, kPartHeader, f.size() + 3, "a generic-sweep node file");
  for (std::size_t i = 0; i < f.size(); ++i) *f[i] = v[i];
  p.grains = static_cast<std::size_t>(v[f.size()]);
  p.removed = static_cast<std::size_t>(v[f.size() + 1]);
  p.samples = static_cast<std::size_t>(v[f.size() + 2]);
  return p;
}

// A node's result depends on the bed and the scene, not on the grid it belongs to: the work
// directory's identity leaves the grid out, so a refined grid (or a probe) reuses every node
// already run in the same bed. Work directories written before this stored the grid lines;
// they are dropped here, once, so such a directory resumes.
std::string open_generic_workdir_identity(const std::string& dir, const GenericSweepConfig& c) {
  const std::string path = dir + "/parameters.txt";
  if (std::ifstream(path).good()) {
    const std::string text = read_file(path);
    std::string kept;
    for (std::size_t i = 0; i < text.size();) {
      const std::size_t e = std::min(text.find('\n', i), text.size());
      const std::string line = text.substr(i, e - i);
      if (line.rfind("beta_deg:", 0) != 0 && line.rfind("gamma_deg:", 0) != 0) kept += text.substr(i, e + 1 - i);
      i = e + 1;
    }
    if (kept != text) write_file_atomic(path, [&](std::ostream& o) { o << kept; });
  }
  return generic_identity(c, false);
}

// The finished run of node (b, g) in dir: a sweep node or a probe (the same scene in the same
// bed), or "" if neither exists.
std::string finished_part(const std::string& dir, double b, double g) {
  for (const char* kind : {"node", "probe"}) {
    const std::string p = part_path(dir, b, g, kind);
    if (std::ifstream(p).good()) return p;
  }
  return {};
}

// The mean of a measured pair related by a symmetry, with its error; `note` collects their
// difference in units of the combined error.
void average_pair(double& a, double& ea, double& b, double& eb, double sign_b, std::ostringstream* note) {
  const double m = 0.5 * (a + sign_b * b), e = 0.5 * std::hypot(ea, eb);
  if (note) {
    const double comb = std::hypot(ea, eb);
    *note << (note->tellp() > 0 ? " " : "") << fmt(comb > 0 ? (a - sign_b * b) / comb : 0.0);
  }
  a = m;
  ea = e;
  b = sign_b * m;
  eb = e;
}
}  // namespace

void GenericSweepConfig::validate() const {
  bed.validate();
  // The grid: GenericTable's own checks on a table of zeros (holes cannot occur: it is a product).
  std::vector<GenericRow> rows;
  for (double g : gamma_deg)
    for (double b : beta_deg) rows.push_back({b, g, 0.0, 0.0, std::nan(""), std::nan("")});
  TableMetadata m;
  m.set("source", "dem");
  try {
    GenericTable(std::move(rows), std::move(m));
  } catch (const InputError& e) {
    throw InputError(std::string("generic sweep: the grid of beta and gamma is not a generic table's (") + e.what() +
                     ")");
  }
  require_positive(depth, "generic sweep depth");
  require_positive(speed, "generic sweep speed");
  require(speed <= 2.0, "generic sweep: the speed must be at most 2 m/s");
  require_positive(settle_travel, "generic sweep settle_travel");
  require_positive(window_travel, "generic sweep window_travel");
  require_positive(plate_width, "generic sweep plate_width");
  require_positive(plate_thickness, "generic sweep plate_thickness");
  require_positive(length, "generic sweep length");
  // Straight down is the shallowest start: the plate must begin wholly below the surface.
  const double d = bed.grains.mean_diameter();
  const double shallowest = depth - (settle_travel + 0.5 * window_travel) - 0.5 * plate_width;
  require(shallowest >= d,
          "generic sweep: moving straight down, the plate would start " + fmt(shallowest / d) +
              " grain diameters below the surface (at least 1 needed): deepen the reference depth to " +
              fmt((settle_travel + 0.5 * window_travel + 0.5 * plate_width + d) / kPD) + " PD or shorten the travels");
}

IntrusionConfig generic_motion(const GenericSweepConfig& c, double beta_deg, double gamma_deg) {
  const Eigen::Vector2d u = direction(gamma_deg);
  IntrusionConfig ic;
  ic.motion = {{c.speed * u, 0.0, c.settle_travel / c.speed}, {c.speed * u, 0.0, c.window_travel / c.speed}};
  // The window's middle at the reference depth: depth grows by -u_z per unit travel.
  ic.depth = c.depth + (c.settle_travel + 0.5 * c.window_travel) * u.y();
  ic.length = c.length;
  // The leading face: the one whose outward normal has n . v >= 0 (edge-on motion: either).
  const double b = beta_deg * kPi / 180.0;
  const Eigen::Vector2d n(std::sin(b), -std::cos(b));
  ic.leading_normal = n.dot(u) >= 0.0 ? n : Eigen::Vector2d(-n);
  return ic;
}

std::string size_generic_bed(GenericSweepConfig& c) {
  double lx = 0.0, fill = 0.0;
  std::string widest;
  for (double g : c.gamma_deg)
    for (double b : c.beta_deg) {
      const SceneSize s = size_scene(generic_plate(c, b), generic_motion(c, b, g), c.bed.grains);
      if (s.lx > lx) widest = "beta " + fmt(b) + ", gamma " + fmt(g) + " deg: " + s.report;
      lx = std::max(lx, s.lx);
      fill = std::max(fill, s.fill_depth);
    }
  c.bed.lx = lx;
  c.bed.depth = fill;
  std::ostringstream r;
  r.precision(4);
  r << "generic sweep bed: " << lx / kPD << " x " << c.bed.ly / kPD << " PD, fill " << fill / kPD
    << " PD (the longest scene, " << widest << ")";
  return r.str();
}

std::string generic_identity(const GenericSweepConfig& c, bool with_grid) {
  std::ostringstream s;
  s << std::setprecision(17) << bed_identity(c.bed) << "\nbed_file: " << c.bed_file << "\nscene: generic plate"
    << "\nspeed_m_s: " << c.speed << "\ndepth_m: " << c.depth << "\nsettle_travel_m: " << c.settle_travel
    << "\nwindow_travel_m: " << c.window_travel << "\nplate_length_m: " << c.length
    << "\nplate_width_m: " << c.plate_width << "\nplate_thickness_m: " << c.plate_thickness;
  if (with_grid) {
    s << "\nbeta_deg:";
    for (double b : c.beta_deg) s << ' ' << b;
    s << "\ngamma_deg:";
    for (double g : c.gamma_deg) s << ' ' << g;
  }
  s << '\n' << c.medium;
  return s.str();
}

GenericPoint generic_point(const World& bed, double surface_z, const GenericSweepConfig& c, double beta_deg,
                           double gamma_deg, const Progress& progress) {
  const IntrusionConfig ic = generic_motion(c, beta_deg, gamma_deg);
  const IntrusionResult r = intrude(bed, surface_z, generic_plate(c, beta_deg), ic, progress);
  const SegmentSummary& w = r.segments.at(1);
  require(w.end > w.first + 20, "generic sweep: fewer than 20 samples in the window; lengthen window_travel");
  const double area = c.plate_width * c.length;
  std::vector<double> ax, az, lx, lz, mag;
  double dmin = 1e300, dmax = -1e300, top = 1e300;
  for (std::size_t s = w.first; s < w.end; ++s) {
    const double z = r.depth[s];
    ax.push_back(-r.fx_at(s) / (area * z));
    az.push_back(r.fz_at(s) / (area * z));
    lx.push_back(-r.lead_fx[s] / (area * z));
    lz.push_back(r.lead_fz[s] / (area * z));
    mag.push_back(std::hypot(ax.back(), az.back()));
    dmin = std::min(dmin, z);
    dmax = std::max(dmax, z);
    top = std::min(top, r.top_depth[s]);
  }
  if (!(top > 0.0))
    throw SimulationError("generic sweep: at beta " + fmt(beta_deg) + ", gamma " + fmt(gamma_deg) +
                          " deg the plate broke the surface in the window; deepen the reference depth");
  GenericPoint p;
  p.beta_deg = beta_deg;
  p.gamma_deg = gamma_deg;
  const BlockMean bx = block_mean(ax), bz = block_mean(az), blx = block_mean(lx), blz = block_mean(lz);
  p.ax = bx.mean, p.ax_err = bx.stderr_, p.az = bz.mean, p.az_err = bz.stderr_;
  p.lead_ax = blx.mean, p.lead_ax_err = blx.stderr_, p.lead_az = blz.mean, p.lead_az_err = blz.stderr_;
  p.depth_from = dmin;
  p.depth_to = dmax;
  p.drift = relative_drift(mag);
  const double nan = std::nan("");
  p.slope_ax = p.slope_az = p.slope_ax_err = p.slope_az_err = nan;
  if (dmax - dmin >= kDepthFitGrains * bed.spec().mean_diameter()) {
    std::vector<double> Fx(r.time.size()), Fz(r.time.size());
    for (std::size_t s = 0; s < Fx.size(); ++s) {
      Fx[s] = -r.fx_at(s) / area;
      Fz[s] = r.fz_at(s) / area;
    }
    const LineFit sx = block_line_fit(r.depth, Fx, w.first, w.end), sz = block_line_fit(r.depth, Fz, w.first, w.end);
    p.slope_ax = sx.slope, p.slope_ax_err = sx.slope_err, p.slope_az = sz.slope, p.slope_az_err = sz.slope_err;
  }
  p.max_overlap = r.max_overlap;
  p.wall_seconds = r.wall_seconds;
  p.rate = r.particle_steps_per_second;
  p.grains = r.grains;
  p.removed = r.removed;
  p.samples = w.end - w.first;
  return p;
}

std::string generic_table_csv(const GenericSweepConfig& c, const std::vector<GenericPoint>& in, const BedReport& bed) {
  const std::size_t nb = c.beta_deg.size(), ng = c.gamma_deg.size();
  require(in.size() == nb * ng, "generic sweep: " + std::to_string(in.size()) + " nodes for a grid of " +
                                    std::to_string(nb * ng));
  std::vector<GenericPoint> p = in;
  const auto at = [&](std::size_t i, std::size_t j) -> GenericPoint& { return p[j * nb + i]; };
  // The mirror pairs of the rows gamma = +-90: (beta, -beta), alpha_z equal, alpha_x opposite.
  std::ostringstream mz, mx;
  for (const std::size_t j : {std::size_t(0), ng - 1})
    for (std::size_t i = 0; i <= (nb - 1) / 2; ++i) {
      GenericPoint &a = at(i, j), &m = at(nb - 1 - i, j);
      if (i == nb - 1 - i) {  // beta = 0, its own mirror: alpha_x = 0 within its error
        mx << (mx.tellp() > 0 ? " " : "") << fmt(a.ax_err > 0 ? a.ax / a.ax_err : 0.0);
        a.ax = 0.0;
        a.lead_ax = 0.0;
        if (std::isfinite(a.slope_ax)) a.slope_ax = 0.0;
        continue;
      }
      if (i == 0) continue;  // beta = -90 is the beta = 90 plate: copied below
      average_pair(a.az, a.az_err, m.az, m.az_err, 1.0, &mz);
      average_pair(a.ax, a.ax_err, m.ax, m.ax_err, -1.0, &mx);
      average_pair(a.lead_az, a.lead_az_err, m.lead_az, m.lead_az_err, 1.0, nullptr);
      average_pair(a.lead_ax, a.lead_ax_err, m.lead_ax, m.lead_ax_err, -1.0, nullptr);
      if (std::isfinite(a.slope_az) && std::isfinite(m.slope_az)) {
        average_pair(a.slope_az, a.slope_az_err, m.slope_az, m.slope_az_err, 1.0, nullptr);
        average_pair(a.slope_ax, a.slope_ax_err, m.slope_ax, m.slope_ax_err, -1.0, nullptr);
      }
    }
  // beta = -90 and 90 are one plate; at gamma = +-90 it is its own mirror too: alpha_x = 0.
  for (std::size_t j = 0; j < ng; ++j) {
    GenericPoint& hi = at(nb - 1, j);
    if (j == 0 || j == ng - 1) {
      mx << (mx.tellp() > 0 ? " " : "") << fmt(hi.ax_err > 0 ? hi.ax / hi.ax_err : 0.0);
      hi.ax = hi.lead_ax = 0.0;
      if (std::isfinite(hi.slope_ax)) hi.slope_ax = 0.0;
    }
    GenericPoint& lo = at(0, j);
    const double b = lo.beta_deg;
    lo = hi;
    lo.beta_deg = b;
  }
  std::ostringstream s;
  s << "# source: dem\n# model: generic plate stresses per unit depth (Li, Zhang & Goldman 2013 frame), grft DEM\n"
    << "# depth_m: " << fmt(c.depth) << "\n# columns: whole plate (both faces and edges; what Li 2013 measured), "
    << "lead_ the leading face (n . v >= 0); OUT.runs.csv has d(F / area)/d(depth) where the depth varied\n"
    << "# errors: one standard error from 10 block means over the window; rows gamma = +-90 averaged with their "
       "mirror (beta -> -beta)\n";
  if (mz.tellp() > 0)
    s << "# mirror_check_alpha_z_sigmas: " << mz.str() << "\n";
  s << "# mirror_check_alpha_x_sigmas: " << mx.str() << "\n";
  std::istringstream id(generic_identity(c));
  std::string line;
  while (std::getline(id, line)) {
    const auto k = line.find(": ");
    if (k == std::string::npos || k + 2 >= line.size()) continue;
    const std::string key = line.substr(0, k);
    if (key == "depth_m" || key == "source") continue;
    s << "# " << key << ": " << line.substr(k + 2) << '\n';
  }
  s << "# grains: " << bed.grains << "\n# bed_bulk_fraction: " << fmt(bed.bulk_fraction)
    << "\n# bed_surface_z_m: " << fmt(bed.surface_z) << "\n# code: grft " << GRFT_VERSION << " (" << GRFT_GIT_COMMIT
    << ")\n";
  s << "beta_deg,gamma_deg,alpha_x_N_m3,alpha_z_N_m3,alpha_x_err_N_m3,alpha_z_err_N_m3,lead_alpha_x_N_m3,"
       "lead_alpha_z_N_m3,lead_alpha_x_err_N_m3,lead_alpha_z_err_N_m3";
  s << '\n';
  // The slopes exist only where the depth varied (not at gamma = 0): they are in OUT.runs.csv.
  for (const auto& q : p)
    s << fmt(q.beta_deg) << ',' << fmt(q.gamma_deg) << ',' << fmt(q.ax) << ',' << fmt(q.az) << ',' << fmt(q.ax_err)
      << ',' << fmt(q.az_err) << ',' << fmt(q.lead_ax) << ',' << fmt(q.lead_az) << ',' << fmt(q.lead_ax_err) << ','
      << fmt(q.lead_az_err) << '\n';
  return s.str();
}

std::vector<GenericPoint> generic_sweep(const GenericSweepConfig& cfg, const std::string& out,
                                        const Progress& progress) {
  cfg.validate();
  BedReport rep;
  BedInfo info;
  const std::string dir = out + ".parts";
  World bed = open_sweep_workdir(dir, open_generic_workdir_identity(dir, cfg), cfg.bed, cfg.bed_file, progress, rep,
                                 info);
  std::vector<std::pair<double, double>> todo;  // (beta, gamma) in the table's order
  for (double g : cfg.gamma_deg)
    for (double b : cfg.beta_deg) todo.emplace_back(b, g);
  // The grid spans beta in [-90, 90] (validate): the nodes at -90 are the beta = 90 plate.
  std::size_t runs = 0, done_runs = 0;
  for (const auto& [b, g] : todo) runs += b != -90.0;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<GenericPoint> pts;
  for (const auto& [b, g] : todo) {
    if (b == -90.0) {
      GenericPoint p;  // the beta = 90 plate: filled below
      p.beta_deg = b;
      p.gamma_deg = g;
      pts.push_back(p);
      continue;
    }
    if (const std::string pp = finished_part(dir, b, g); !pp.empty()) {
      pts.push_back(parse_part(pp));
      ++done_runs;
      if (progress)
        progress(double(done_runs) / double(runs), "beta " + fmt(b) + ", gamma " + fmt(g) + " deg: kept from " + pp);
      continue;
    }
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const GenericPoint p = generic_point(bed, info.surface_z, cfg, b, g, [&](double f, const std::string& s) {
      if (!progress) return;
      std::ostringstream m;
      m << "node " << done_runs + 1 << "/" << runs << " (beta " << fmt(b) << ", gamma " << fmt(g) << " deg): " << s;
      progress((double(done_runs) + f) / double(runs), m.str());
    });
    write_file_atomic(part_path(dir, b, g), [&](std::ostream& o) { o << kPartHeader << '\n' << part_line(p) << '\n'; });
    pts.push_back(p);
    ++done_runs;
    if (progress) {
      std::ostringstream m;
      m.precision(3);
      m << "node " << done_runs << "/" << runs << " (beta " << fmt(b) << ", gamma " << fmt(g)
        << " deg): alpha = (" << p.ax << " +- " << p.ax_err << ", " << p.az << " +- " << p.az_err << ") N/m^3 in "
        << p.wall_seconds << " s; this invocation " << el + p.wall_seconds << " s";
      progress(double(done_runs) / double(runs), m.str());
    }
  }
  // The beta = -90 nodes are the beta = 90 plate: the caller gets them filled, not as zeros.
  const std::size_t nb = cfg.beta_deg.size();
  for (std::size_t k = 0; k < pts.size(); k += nb) {
    pts[k] = pts[k + nb - 1];
    pts[k].beta_deg = -90.0;
  }
  const std::string text = generic_table_csv(cfg, pts, rep);
  (void)GenericTable::parse_csv(text, out);  // what is written reads back as a table
  write_file_atomic(out, [&](std::ostream& o) { o << text; });
  write_file_atomic(out + ".runs.csv", [&](std::ostream& o) {
    o << "# grft DEM generic sweep: per node (as run, before the fold lines are symmetrised), the window's depth "
         "range, the slope of F / area against depth (N/m^3, Li's frame; nan where the depth varied by less than "
         "2 grain diameters), drift, overlap and cost\n";
    o << "beta_deg,gamma_deg,depth_from_m,depth_to_m,slope_alpha_x_N_m3,slope_alpha_x_err_N_m3,slope_alpha_z_N_m3,"
         "slope_alpha_z_err_N_m3,drift,max_overlap,grains,removed,samples,wall_s,particle_steps_per_s\n";
    for (const auto& q : pts)
      if (q.beta_deg != -90.0)
        o << fmt(q.beta_deg) << ',' << fmt(q.gamma_deg) << ',' << fmt(q.depth_from) << ',' << fmt(q.depth_to) << ','
          << fmt(q.slope_ax) << ',' << fmt(q.slope_ax_err) << ',' << fmt(q.slope_az) << ',' << fmt(q.slope_az_err)
          << ',' << fmt(q.drift) << ',' << fmt(q.max_overlap) << ',' << q.grains << ',' << q.removed << ','
          << q.samples << ',' << fmt(q.wall_seconds) << ',' << fmt(q.rate) << '\n';
  });
  return pts;
}

std::vector<GenericProbe> probe_generic(const GenericSweepConfig& cfg, const std::string& out,
                                        const std::vector<std::pair<double, double>>& probes,
                                        const Progress& progress) {
  cfg.validate();
  const GenericTable table = GenericTable::read_csv(out, GenericFace::whole);  // the nodes measure the whole plate
  BedReport rep;
  BedInfo info;
  const std::string dir = out + ".parts";
  require(std::ifstream(dir + "/parameters.txt").good(), dir + " does not exist: run the sweep before probing it");
  World bed = open_sweep_workdir(dir, open_generic_workdir_identity(dir, cfg), cfg.bed, cfg.bed_file, progress, rep,
                                 info);
  std::vector<GenericProbe> res;
  for (std::size_t k = 0; k < probes.size(); ++k) {
    const auto [b, g] = probes[k];
    require(std::isfinite(b) && std::isfinite(g) && std::abs(b) <= 90.0 && std::abs(g) <= 90.0,
            "probe " + fmt(b) + "," + fmt(g) + ": beta and gamma must be in [-90, 90] degrees");
    GenericProbe q;
    if (const std::string pp = finished_part(dir, b, g); !pp.empty()) {
      q.node = parse_part(pp);  // a probe that is a node of the grid is its own interpolant: 0 sigmas
    } else {
      const std::string made = part_path(dir, b, g, "probe");
      q.node = generic_point(bed, info.surface_z, cfg, b, g, [&](double f, const std::string& s) {
        if (progress) progress((double(k) + f) / double(probes.size()), "probe " + fmt(b) + ", " + fmt(g) + ": " + s);
      });
      write_file_atomic(made, [&](std::ostream& o) { o << kPartHeader << '\n' << part_line(q.node) << '\n'; });
    }
    const auto a = table.alpha(b * kPi / 180.0, g * kPi / 180.0);
    q.table_ax = a[0];
    q.table_az = a[1];
    q.sigmas_x = q.node.ax_err > 0 ? (a[0] - q.node.ax) / q.node.ax_err : 0.0;
    q.sigmas_z = q.node.az_err > 0 ? (a[1] - q.node.az) / q.node.az_err : 0.0;
    res.push_back(q);
  }
  write_file_atomic(out + ".probes.csv", [&](std::ostream& o) {
    o << "# grft DEM generic sweep: nodes off the grid against the table's interpolation (N/m^3; sigmas: table "
         "minus measured over the node's standard error)\n"
      << "beta_deg,gamma_deg,alpha_x_N_m3,alpha_x_err_N_m3,alpha_z_N_m3,alpha_z_err_N_m3,table_alpha_x_N_m3,"
         "table_alpha_z_N_m3,sigmas_x,sigmas_z,wall_s\n";
    for (const auto& q : res)
      o << fmt(q.node.beta_deg) << ',' << fmt(q.node.gamma_deg) << ',' << fmt(q.node.ax) << ',' << fmt(q.node.ax_err)
        << ',' << fmt(q.node.az) << ',' << fmt(q.node.az_err) << ',' << fmt(q.table_ax) << ',' << fmt(q.table_az)
        << ',' << fmt(q.sigmas_x) << ',' << fmt(q.sigmas_z) << ',' << fmt(q.node.wall_seconds) << '\n';
  });
  return res;
}

Calibration calibrate_zeta(GenericSweepConfig c, const Progress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  c.beta_deg = {-90, 0, 90};
  c.gamma_deg = {-90, 0, 90};
  c.validate();  // the path straight down, the lengths
  Calibration out;
  BedInfo info;
  World bed = [&] {
    if (!c.bed_file.empty()) {
      World w = read_checkpoint(c.bed_file, info, c.bed.numerics.threads);
      require_bed_matches(w, c.bed, c.bed_file);
      return w;
    }
    const SceneSize s = size_scene(generic_plate(c, 0.0), generic_motion(c, 0.0, 90.0), c.bed.grains);
    c.bed.lx = s.lx;
    c.bed.depth = s.fill_depth;
    out.bed_report = s.report;
    if (progress) progress(0.0, s.report);
    BedReport rep;
    World w = prepare_bed(c.bed, rep, progress);
    info = {rep.surface_z, rep.bulk_fraction, c.bed.seed};
    return w;
  }();
  bed.set_sleep(c.bed.sleep);
  out.bed_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.grains = bed.grains().size();
  out.node = generic_point(bed, info.surface_z, c, 0.0, 90.0, progress);
  out.zeta = out.node.az;
  out.zeta_err = out.node.az_err;
  out.total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace grft::dem
