#include "grft/dem/scene.hpp"

#include "grft/dem/intrusion.hpp"

#include <algorithm>
#include <chrono>
#include <iomanip>
#include <ostream>
#include <cmath>
#include <random>
#include <sstream>

#include "grft/io.hpp"
#include "grft/plane/section.hpp"
#include "grft/angles.hpp"

namespace grft::dem {

namespace {
using grft::kPi;  // grft/angles.hpp

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double rms_speed(const Grains& g) {
  double s = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) s += g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i] + g.vz[i] * g.vz[i];
  return g.size() ? std::sqrt(s / static_cast<double>(g.size())) : 0.0;
}

// Volume of a sphere of radius r below the plane at signed height s from its centre.
double cap_below(double r, double s) {
  if (s <= -r) return 0.0;
  if (s >= r) return 4.0 / 3.0 * kPi * r * r * r;
  const double h = s + r;
  return kPi * h * h * (3.0 * r - h) / 3.0;
}

// Iterated push-apart: every overlapping pair is separated along its normal by 1.2 times its
// overlap, shared equally, Gauss-Seidel style (positions updated at once); grains are then
// put back inside the walls and above the floor (the top is free). Returns the iterations
// used, -1 if not converged.
int remove_overlaps(Grains& g, const Box& box, double ceiling, double tol, double& residual) {
  const bool py = box.periodic_y;
  const std::size_t n = g.size();
  const double dmax = *std::max_element(g.r.begin(), g.r.end()) * 2.0;
  const int nx = std::max(1, static_cast<int>(box.lx / dmax));
  const int ny = std::max(3, static_cast<int>(box.ly / dmax));
  std::vector<int> head, next(n);
  for (int it = 1; it <= 20000; ++it) {
    // No ceiling: the top of the packing may rise while overlaps are removed (walls and the
    // floor near jamming would otherwise stall the last few per mille).
    double ztop = ceiling;
    for (std::size_t i = 0; i < n; ++i) ztop = std::max(ztop, g.z[i] + g.r[i]);
    const int nz = std::max(1, static_cast<int>(ztop / dmax));
    head.assign(static_cast<std::size_t>(nx) * ny * nz, -1);
    auto cell = [&](std::size_t i, int& ix, int& iy, int& iz) {
      ix = std::clamp(static_cast<int>(g.x[i] / box.lx * nx), 0, nx - 1);
      iy = std::clamp(static_cast<int>(g.y[i] / box.ly * ny), 0, ny - 1);
      iz = std::clamp(static_cast<int>(g.z[i] / ztop * nz), 0, nz - 1);
    };
    for (std::size_t i = 0; i < n; ++i) {
      int ix, iy, iz;
      cell(i, ix, iy, iz);
      const std::size_t c = (static_cast<std::size_t>(iz) * ny + iy) * nx + ix;
      next[i] = head[c];
      head[c] = static_cast<int>(i);
    }
    double worst = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      int ix, iy, iz;
      cell(i, ix, iy, iz);
      for (int oz = -1; oz <= 1; ++oz)
        for (int oy = -1; oy <= 1; ++oy)
          for (int ox = -1; ox <= 1; ++ox) {
            const int jx = ix + ox, jz = iz + oz;
            if (jx < 0 || jx >= nx || jz < 0 || jz >= nz) continue;
            if (!py && (iy + oy < 0 || iy + oy >= ny)) continue;
            const int jy = (iy + oy + ny) % ny;
            for (int j = head[(static_cast<std::size_t>(jz) * ny + jy) * nx + jx]; j >= 0; j = next[j]) {
              if (static_cast<std::size_t>(j) <= i) continue;
              double dx = g.x[j] - g.x[i], dy = g.y[j] - g.y[i], dz = g.z[j] - g.z[i];
              if (py) dy -= box.ly * std::round(dy / box.ly);
              const double rs = g.r[i] + g.r[j];
              const double d2 = dx * dx + dy * dy + dz * dz;
              if (d2 >= rs * rs) continue;
              double d = std::sqrt(d2);
              if (d < 1e-12 * rs) { dx = rs; dy = 0; dz = 0; d = rs; }  // coincident: any direction
              const double ov = rs - d;
              worst = std::max(worst, ov);
              // Gauss-Seidel: move both at once, slightly over-relaxed.
              const double s = 0.5 * 1.2 * ov / d;
              g.x[i] -= s * dx; g.y[i] -= s * dy; g.z[i] -= s * dz;
              g.x[j] += s * dx; g.y[j] += s * dy; g.z[j] += s * dz;
            }
          }
    }
    for (std::size_t i = 0; i < n; ++i) {
      const double r = g.r[i];
      if (g.x[i] < r) { worst = std::max(worst, r - g.x[i]); g.x[i] = r; }
      if (g.x[i] > box.lx - r) { worst = std::max(worst, g.x[i] - box.lx + r); g.x[i] = box.lx - r; }
      if (g.z[i] < r) { worst = std::max(worst, r - g.z[i]); g.z[i] = r; }
      if (py) {
        g.y[i] -= box.ly * std::floor(g.y[i] / box.ly);
        if (g.y[i] >= box.ly) g.y[i] -= box.ly;
      } else {
        if (g.y[i] < r) { worst = std::max(worst, r - g.y[i]); g.y[i] = r; }
        if (g.y[i] > box.ly - r) { worst = std::max(worst, g.y[i] - box.ly + r); g.y[i] = box.ly - r; }
      }
    }
    residual = worst;
    if (worst < tol) return it;
  }
  return -1;
}
}  // namespace

void BedConfig::validate() const {
  grains.validate();
  law.validate();
  numerics.validate();
  sleep.validate();
  require_positive(lx, "bed lx");
  require_positive(ly, "bed ly");
  require_positive(depth, "bed depth");
  require(std::isfinite(target_fraction) && target_fraction > 0.05 && target_fraction <= 0.64,
          "bed target_fraction must be in (0.05, 0.64]: above about 0.64 (random close packing) the "
          "overlaps of a random placement cannot be removed");
  require(lx >= 4 * grains.d_large && depth >= 4 * grains.d_large, "bed lx and depth must be >= 4 grain diameters");
  require_positive(settle_speed, "bed settle_speed");
  require(std::isfinite(gravity) && gravity > 0.0 && gravity <= 100.0,
          "bed gravity must be in (0, 100] m/s^2 (Earth 9.81, Moon 1.62, Mars 3.71); a bed needs gravity to settle");
  require_non_negative(settle_min_time, "bed settle_min_time");
  require(std::isfinite(settle_max_time) && settle_max_time >= settle_min_time,
          "bed settle_max_time must be >= settle_min_time");
}

World prepare_bed(const BedConfig& cfg, BedReport& rep, const Progress& progress) {
  cfg.validate();
  const auto t0 = std::chrono::steady_clock::now();
  rep = BedReport{};
  const Box box{cfg.lx, cfg.ly, cfg.periodic_y};
  const double volume = cfg.lx * cfg.ly * cfg.depth;
  const auto n = static_cast<std::size_t>(std::llround(cfg.target_fraction * volume / cfg.grains.mean_volume()));
  require(n >= 2 && n <= 20000000, "bed: " + std::to_string(n) + " grains is outside [2, 2e7]; check the sizes");
  std::mt19937_64 rng(cfg.seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Grains g;
  g.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double d = cfg.grains.diameter_of(i, n);
    const double r = 0.5 * d;
    g.x[i] = r + U(rng) * (cfg.lx - d);
    g.y[i] = cfg.periodic_y ? U(rng) * cfg.ly : r + U(rng) * (cfg.ly - d);
    g.z[i] = r + U(rng) * (cfg.depth - d);
    g.r[i] = r;
    g.m[i] = cfg.grains.mass(d);
    g.id[i] = static_cast<std::int32_t>(i);
  }
  if (progress) progress(0.0, "bed: " + std::to_string(n) + " grains placed at random, removing overlaps");
  // Overlaps are removed down to kOverlapTolerance of d_small (the last few 1e-3 take tens of
  // thousands of sweeps this close to jamming); the DEM settles the rest: at 2% the Hertz
  // energy of a pair would give a grain at most about 1 m/s, which the damping removes.
  constexpr double kOverlapTolerance = 0.02;
  const double tol = kOverlapTolerance * cfg.grains.d_small;
  rep.overlap_iterations = remove_overlaps(g, box, cfg.depth, tol, rep.overlap_residual);
  rep.overlap_residual /= cfg.grains.d_small;
  if (rep.overlap_iterations < 0) {
    std::ostringstream s;
    s << "bed: overlap removal did not converge in 20000 iterations (largest overlap " << rep.overlap_residual
      << " of d_small); lower target_fraction (" << cfg.target_fraction << ")";
    throw SimulationError(s.str());
  }
  // Settle with the overlap bound relaxed to cover the residual; the bed returned has the
  // configured numerics.
  Numerics relaxed = cfg.numerics;
  relaxed.max_overlap = std::max(relaxed.max_overlap, 2.5 * kOverlapTolerance);
  World w(box, cfg.grains, cfg.law, relaxed, std::move(g));
  w.set_gravity(cfg.gravity);
  const long chunk = std::max(1L, std::lround(0.005 / w.dt()));
  double speed = 0.0;
  while (true) {
    w.step(chunk);
    speed = rms_speed(w.grains());
    if (progress) {
      std::ostringstream s;
      s << "bed: settling, t = " << w.time() << " s, rms speed " << speed << " m/s (target " << cfg.settle_speed << ")";
      progress(std::min(1.0, w.time() / cfg.settle_max_time), s.str());
    }
    if (w.time() >= cfg.settle_min_time && speed < cfg.settle_speed) break;
    if (w.time() >= cfg.settle_max_time) {
      std::ostringstream s;
      s << "bed: not settled after " << w.time() << " s (rms speed " << speed << " m/s, target " << cfg.settle_speed
        << "); raise settle_max_time or settle_speed";
      throw SimulationError(s.str());
    }
  }
  World settled(box, cfg.grains, cfg.law, cfg.numerics, w.grains());
  settled.set_time(w.time());
  settled.set_gravity(cfg.gravity);
  w = std::move(settled);
  rep.grains = n;
  rep.settle_time = w.time();
  rep.rms_speed = speed;
  rep.surface_z = free_surface(w, rep.bulk_fraction);
  rep.wall_seconds = seconds_since(t0);
  return w;
}

std::vector<double> fraction_profile(const World& w, double dz, double zmax) {
  require_positive(dz, "profile dz");
  const auto ns = static_cast<std::size_t>(std::ceil(zmax / dz));
  std::vector<double> vol(ns, 0.0);
  const Grains& g = w.grains();
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double r = g.r[i];
    const long k0 = std::max(0L, static_cast<long>(std::floor((g.z[i] - r) / dz)));
    const long k1 = std::min(static_cast<long>(ns) - 1, static_cast<long>(std::floor((g.z[i] + r) / dz)));
    for (long k = k0; k <= k1; ++k) {
      const double a = static_cast<double>(k) * dz - g.z[i], b = static_cast<double>(k + 1) * dz - g.z[i];
      vol[k] += cap_below(r, b) - cap_below(r, a);
    }
  }
  const double area = w.box().lx * w.box().ly;
  for (double& v : vol) v /= area * dz;
  return vol;
}

double free_surface(const World& w, double& bulk) {
  const Grains& g = w.grains();
  require(g.size() > 0, "free_surface: no grains");
  double ztop = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) ztop = std::max(ztop, g.z[i] + g.r[i]);
  const double dz = 0.25 * w.spec().d_small;
  const auto prof = fraction_profile(w, dz, ztop + dz);
  // First guess of the surface: equivalent height at fraction 0.6; bulk between 3 PD above
  // the floor and 3 PD below that; then the half-bulk crossing from the top.
  double vol = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) vol += 4.0 / 3.0 * kPi * g.r[i] * g.r[i] * g.r[i];
  const double h0 = vol / (0.6 * w.box().lx * w.box().ly);
  const double lo = 3 * kPD, hi = h0 - 3 * kPD;
  double s = 0.0;
  int c = 0;
  for (std::size_t k = 0; k < prof.size(); ++k) {
    const double zc = (static_cast<double>(k) + 0.5) * dz;
    if (zc >= lo && zc <= hi) { s += prof[k]; ++c; }
  }
  require(c > 0, "free_surface: the bed is too shallow (< 6 PD) to measure a bulk fraction");
  bulk = s / c;
  for (std::size_t k = prof.size(); k-- > 1;) {
    if (prof[k - 1] >= 0.5 * bulk && prof[k] < 0.5 * bulk) {
      const double z0 = (static_cast<double>(k) - 0.5) * dz, z1 = (static_cast<double>(k) + 0.5) * dz;
      return z0 + (prof[k - 1] - 0.5 * bulk) / (prof[k - 1] - prof[k]) * (z1 - z0);
    }
  }
  throw SimulationError("free_surface: the fraction profile never falls to half the bulk value");
}

void DragConfig::validate() const {
  require_positive(speed, "drag speed");
  require(speed <= 2.0, "drag speed must be <= 2 m/s (the quasi-static regime of the paper is <= 0.4 m/s)");
  // A drag needs depth > 0 (plan_drag checks it); a pressed rod's start may be above the surface.
  require(std::isfinite(depth), "drag depth must be finite");
  require_positive(travel, "drag travel");
  require_non_negative(start_gap, "drag start_gap");
  require_positive(sample_travel, "drag sample_travel");
  require(travel >= 20 * sample_travel, "drag travel must cover at least 20 samples (sample_travel)");
  require_positive(length, "drag length");
  require_positive(flow_cell, "drag flow_cell");
  require(flow_snapshots >= 1 && flow_snapshots <= 100, "drag flow_snapshots must be in [1, 100]");
  require_non_negative(flow_spacing, "drag flow_spacing");
  require_positive(effective_density, "drag effective_density");
  require(surface_bins >= 0 && surface_bins <= 360, "drag surface_bins must be in [0, 360]");
}

void write_grains_vtk(const std::string& path, const World& w) {
  const Grains& g = w.grains();
  write_file_atomic(path, [&](std::ostream& o) {
    o << std::setprecision(9);
    o << "# vtk DataFile Version 3.0\ngrft DEM grains at t = " << w.time() << " s\nASCII\nDATASET POLYDATA\n";
    if (w.intruder())
      o << "FIELD FieldData 1\nintruder_xz 2 1 double\n" << w.intruder()->position.x() << ' '
        << w.intruder()->position.y() << '\n';
    o << "POINTS " << g.size() << " double\n";
    for (std::size_t i = 0; i < g.size(); ++i) o << g.x[i] << ' ' << g.y[i] << ' ' << g.z[i] << '\n';
    o << "VERTICES " << g.size() << ' ' << 2 * g.size() << '\n';
    for (std::size_t i = 0; i < g.size(); ++i) o << "1 " << i << '\n';
    o << "POINT_DATA " << g.size() << "\nSCALARS radius double 1\nLOOKUP_TABLE default\n";
    for (std::size_t i = 0; i < g.size(); ++i) o << g.r[i] << '\n';
    o << "SCALARS id int 1\nLOOKUP_TABLE default\n";
    for (std::size_t i = 0; i < g.size(); ++i) o << g.id[i] << '\n';
    o << "VECTORS velocity double\n";
    for (std::size_t i = 0; i < g.size(); ++i) o << g.vx[i] << ' ' << g.vy[i] << ' ' << g.vz[i] << '\n';
    o << "VECTORS angular_velocity double\n";
    for (std::size_t i = 0; i < g.size(); ++i) o << g.wx[i] << ' ' << g.wy[i] << ' ' << g.wz[i] << '\n';
  });
}

World copy_world(const World& w) {
  World c(w.box(), w.spec(), w.law(), w.numerics(), w.grains());
  c.set_gravity(w.gravity());
  c.set_sleep(w.sleep());
  return c;
}

namespace {
void accumulate_flow(const World& w, const Intruder& in, FlowField& f) {
  const Grains& g = w.grains();
  for (std::size_t i = 0; i < g.size(); ++i) {
    const int ix = static_cast<int>(std::floor((g.x[i] - in.position.x() - f.x0) / f.cell));
    const int iz = static_cast<int>(std::floor((g.z[i] - in.position.y() - f.z0) / f.cell));
    if (ix < 0 || ix >= f.nx || iz < 0 || iz >= f.nz) continue;
    const std::size_t c = static_cast<std::size_t>(iz) * f.nx + ix;
    f.vx[c] += g.vx[i];
    f.vz[c] += g.vz[i];
    ++f.count[c];
  }
}
}  // namespace

std::size_t remove_overlapping(Grains& g, const Intruder& in) {
  std::vector<char> rm(g.size(), 0);
  std::size_t removed = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    Eigen::Vector2d nrm;
    const Eigen::Vector2d p = in.to_body(Eigen::Vector2d(g.x[i], g.z[i]));
    if (in.contains(p) || in.distance(p, nrm) < g.r[i]) {
      rm[i] = 1;
      ++removed;
    }
  }
  g.erase_if(rm);
  return removed;
}

DragPlan plan_drag(const World& bed, double surface_z, const Intruder& in, const DragConfig& cfg) {
  cfg.validate();
  require_positive(cfg.depth, "drag depth");
  DragPlan p;
  p.start = Eigen::Vector2d(cfg.start_gap - in.lo().x(), surface_z - cfg.depth);
  require(p.start.y() + in.lo().y() > 2 * bed.spec().d_large,
          "drag: the intruder's bottom would be less than 2 grain diameters above the floor; deepen the bed");
  require(p.start.x() + in.hi().x() + cfg.travel < bed.box().lx - 2 * bed.spec().d_large,
          "drag: start_gap + intruder width + travel exceeds the bed length; lengthen the bed or shorten the travel");
  p.per_sample = std::max(1L, std::lround(cfg.sample_travel / cfg.speed / bed.dt()));
  p.samples = static_cast<std::size_t>(
      std::floor(cfg.travel / (static_cast<double>(p.per_sample) * bed.dt() * cfg.speed)));
  return p;
}

void summarise_series(DragResult& res) {
  const std::size_t n = res.travel.size();
  require(n >= 20 && res.lead_fx.size() == n && res.lead_fz.size() == n && res.trail_fx.size() == n &&
              res.trail_fz.size() == n && res.edge_fx.size() == n && res.edge_fz.size() == n,
          "drag series: need at least 20 samples and equally long force columns");
  std::vector<double> fx(n), fz(n);
  for (std::size_t s = 0; s < n; ++s) {
    fx[s] = res.lead_fx[s] + res.trail_fx[s] + res.edge_fx[s];
    fz[s] = res.lead_fz[s] + res.trail_fz[s] + res.edge_fz[s];
  }
  res.steady_from = mser_truncation(fx, 5);
  res.fx = block_mean(fx, res.steady_from);
  res.fz = block_mean(fz, res.steady_from);
  res.lead_x = block_mean(res.lead_fx, res.steady_from);
  res.lead_z = block_mean(res.lead_fz, res.steady_from);
  // Drift of the drag magnitude -F_x: > 0 when the drag grows across the window.
  std::vector<double> drag_mag(n);
  for (std::size_t k = 0; k < n; ++k) drag_mag[k] = -fx[k];
  res.drift = relative_drift(drag_mag, res.steady_from);
}

DragResult drag(const World& bed, double surface_z, const CrossSection& section,
                const Eigen::Vector2d& leading_normal, const DragConfig& cfg, const Progress& progress) {
  cfg.validate();
  const auto t0 = std::chrono::steady_clock::now();
  const Intruder probe(section);
  const DragPlan plan = plan_drag(bed, surface_z, probe, cfg);
  const double ly = bed.box().ly;
  // One segment along +x of whole samples, started where plan_drag says.
  IntrusionConfig ic;
  ic.motion = {MotionSegment{{cfg.speed, 0.0}, 0.0,
                             static_cast<double>(plan.samples) * static_cast<double>(plan.per_sample) * bed.dt()}};
  ic.depth = cfg.depth;
  ic.start_x = plan.start.x();
  ic.wall_margin = 0.0;  // plan_drag has checked the floor and the far wall
  ic.sample_steps = plan.per_sample;
  ic.length = cfg.length;
  ic.leading_normal = leading_normal;
  ic.snapshot_vtk = cfg.snapshot_vtk;
  const int nb = cfg.surface_bins;
  ic.record_contacts = nb > 0;
  DragResult res;
  res.intruder = section.name();
  // Flow field grid: from one width behind to three widths ahead of the intruder, up to the surface.
  FlowField& f = res.flow;
  if (cfg.flow_field) {
    f.cell = cfg.flow_cell;
    const double wdt = probe.hi().x() - probe.lo().x(), hgt = probe.hi().y() - probe.lo().y();
    const double span = std::max(wdt, hgt);
    f.x0 = probe.lo().x() - span;
    f.z0 = probe.lo().y() - span;
    f.nx = static_cast<int>(std::ceil((probe.hi().x() + cfg.depth * 2.5 + span - f.x0) / f.cell));
    f.nz = static_cast<int>(std::ceil((cfg.depth + 2 * kPD - f.z0) / f.cell));
    f.vx.assign(static_cast<std::size_t>(f.nx) * f.nz, 0.0);
    f.vz.assign(f.vx.size(), 0.0);
    f.count.assign(f.vx.size(), 0);
  }
  const long spacing = std::max(1L, std::lround(cfg.flow_spacing / cfg.speed / bed.dt()));
  const long total_steps = plan.per_sample * static_cast<long>(plan.samples);
  const long first_snap = total_steps - spacing * (cfg.flow_snapshots - 1) - 1;
  int snaps = 0;
  // Local surface stress: the leading surface's area per alpha bin, from a fine outline.
  std::vector<double> bin_area(static_cast<std::size_t>(std::max(nb, 0)), 0.0);
  std::vector<std::vector<double>> bin_sigma(bin_area.size()), bin_tau(bin_area.size());
  std::vector<double> acc_s(bin_area.size()), acc_t(bin_area.size());
  auto bin_of = [&](const Eigen::Vector2d& n) {
    // n = (sin a, -cos a) on the leading side: a = atan2(n_x, -n_z) in [0, pi] when n_x >= 0.
    if (n.x() < 0.0) return -1;
    const double a = std::atan2(n.x(), -n.y());
    return std::clamp(static_cast<int>(a / kPi * nb), 0, nb - 1);
  };
  if (nb > 0) {
    // 4608 = 36 * 128 segments per turn: every 10-degree (and 5-, 20-degree) bin of an arc gets
    // a whole number of segments.
    const auto& v = section.discretise(4608).vertices;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const Eigen::Vector2d e = v[(i + 1) % v.size()] - v[i];
      const double len = e.norm();
      if (len == 0.0) continue;
      const int b = bin_of(Eigen::Vector2d(e.y(), -e.x()) / len);  // outward normal of a CCW outline
      if (b >= 0) bin_area[b] += len * ly;
    }
  }
  IntrusionHooks hooks;
  hooks.step = [&](const World& w, long done) {
    if (nb > 0) {
      const double zc = w.intruder()->position.y();
      for (const auto& c : w.contacts()) {
        const int b = bin_of(c.normal);
        const double depth = surface_z - (zc + c.point.y());
        if (b < 0 || depth <= 0.0) continue;
        const double corr = cfg.depth / depth;
        const Eigen::Vector2d t(-c.normal.y(), c.normal.x());  // (cos a, sin a)
        acc_s[b] += -c.force.dot(c.normal) * corr;
        acc_t[b] += c.force.dot(t) * corr;
      }
    }
    if (cfg.flow_field && snaps < cfg.flow_snapshots && done >= first_snap && (done - first_snap) % spacing == 0) {
      accumulate_flow(w, *w.intruder(), f);
      ++snaps;
    }
  };
  hooks.sample = [&](std::size_t) {
    for (int b = 0; b < nb; ++b) {
      const double a = bin_area[b] * static_cast<double>(plan.per_sample);
      bin_sigma[b].push_back(a > 0 ? acc_s[b] / a : 0.0);
      bin_tau[b].push_back(a > 0 ? acc_t[b] / a : 0.0);
      acc_s[b] = acc_t[b] = 0.0;
    }
  };
  const IntrusionResult run = intrude(bed, surface_z, section, ic, progress, hooks);
  for (const double x : run.x) res.travel.push_back(x - plan.start.x());
  res.lead_fx = run.lead_fx;
  res.lead_fz = run.lead_fz;
  res.trail_fx = run.trail_fx;
  res.trail_fz = run.trail_fz;
  res.edge_fx = run.edge_fx;
  res.edge_fz = run.edge_fz;
  res.removed = run.removed;
  res.grains = run.grains;
  res.steps = run.steps;
  res.max_overlap = run.max_overlap;
  summarise_series(res);
  for (int b = 0; b < nb; ++b) {
    SurfaceStress& ss = res.surface;
    ss.alpha_deg.push_back((b + 0.5) * 180.0 / nb);
    ss.area.push_back(bin_area[b]);
    if (bin_area[b] > 0.0) {
      const BlockMean ms = block_mean(bin_sigma[b], res.steady_from), mt = block_mean(bin_tau[b], res.steady_from);
      ss.sigma.push_back(ms.mean); ss.sigma_err.push_back(ms.stderr_);
      ss.tau.push_back(mt.mean); ss.tau_err.push_back(mt.stderr_);
    } else {
      for (auto* v : {&ss.sigma, &ss.sigma_err, &ss.tau, &ss.tau_err}) v->push_back(std::nan(""));
    }
  }
  if (cfg.flow_field && snaps > 0) {
    double psi_sum = 0.0;
    int cells = 0;
    for (std::size_t c = 0; c < f.vx.size(); ++c) {
      if (f.count[c] == 0) {
        f.vx[c] = f.vz[c] = std::nan("");
        continue;
      }
      f.vx[c] /= f.count[c];
      f.vz[c] /= f.count[c];
      if (f.vx[c] > 0.1 * cfg.speed && f.vz[c] > 0.0) {
        ++cells;
        psi_sum += std::atan2(f.vz[c], f.vx[c]);
      }
    }
    f.area = cells * f.cell * f.cell;
    f.weight = cfg.effective_density * bed.gravity() * cfg.length * f.area;
    f.psi = cells ? psi_sum / cells : std::nan("");
  }
  res.wall_seconds = seconds_since(t0);
  res.particle_steps_per_second = double(res.steps) * double(res.grains) / res.wall_seconds;
  res.sleep = run.sleep;
  return res;
}

PlateStress plate_stress(const DragResult& r, double alpha, double width, double length) {
  const double sa = std::sin(alpha), ca = std::cos(alpha);
  std::vector<double> sg(r.lead_fx.size()), ta(r.lead_fx.size());
  for (std::size_t s = 0; s < sg.size(); ++s) {
    const double fx = r.lead_fx[s] / (width * length), fz = r.lead_fz[s] / (width * length);
    sg[s] = -(fx * sa - fz * ca);  // n = (sin a, -cos a)
    ta[s] = fx * ca + fz * sa;     // t = (cos a, sin a)
  }
  const BlockMean bs = block_mean(sg, r.steady_from), bt = block_mean(ta, r.steady_from);
  return {bs.mean, bs.stderr_, bt.mean, bt.stderr_};
}

}  // namespace grft::dem
