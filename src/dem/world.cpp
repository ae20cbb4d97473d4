#include "grft/dem/world.hpp"

#include <Eigen/Geometry>
#if defined(__AVX512F__)
#include <immintrin.h>
#endif
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "grft/plane/section.hpp"
#include "team.hpp"
#include "grft/angles.hpp"

namespace grft::dem {

namespace {
using grft::kPi;  // grft/angles.hpp
// Largest neighbour grid (cells): 2e7 cells take 80 MB of counters; the paper's full bed needs 2.4e5.
constexpr double kMaxCells = 2e7;

std::string pct(double x) {
  std::ostringstream s;
  s.precision(3);
  s << 100.0 * x << "%";
  return s.str();
}
}  // namespace

// ------------------------------------------------------------------ small types

void GrainSpec::validate() const {
  require_positive(d_small, "grain d_small");
  require_positive(d_large, "grain d_large");
  require(d_large >= d_small, "grain d_large must be >= d_small");
  require_positive(density, "grain density");
  require(std::isfinite(fraction_small) && fraction_small >= 0.0 && fraction_small <= 1.0,
          "grain fraction_small must be in [0, 1]");
  if (classes()) {
    require(class_diameters.size() == class_fractions.size() && class_diameters.size() >= 2,
            "grain classes: give at least two diameters, each with its number fraction");
    require(!uniform, "grain classes and a uniform range exclude each other");
    double sum = 0.0;
    for (std::size_t k = 0; k < class_diameters.size(); ++k) {
      require(std::isfinite(class_diameters[k]) && class_diameters[k] > 0.0 &&
                  (k == 0 || class_diameters[k] > class_diameters[k - 1]),
              "grain classes: the diameters must be > 0 m and strictly ascending");
      require(std::isfinite(class_fractions[k]) && class_fractions[k] >= 0.0,
              "grain classes: the number fractions must be >= 0");
      sum += class_fractions[k];
    }
    require(std::abs(sum - 1.0) <= 1e-9, "grain classes: the number fractions must sum to 1");
    require(d_small == class_diameters.front() && d_large == class_diameters.back(),
            "grain classes: d_small and d_large must be the smallest and the largest class diameter");
  }
}

double GrainSpec::mean_volume() const {
  if (classes()) {
    double v = 0.0;
    for (std::size_t k = 0; k < class_diameters.size(); ++k)
      v += class_fractions[k] * kPi / 6.0 * class_diameters[k] * class_diameters[k] * class_diameters[k];
    return v;
  }
  if (uniform && d_large > d_small)  // the mean of d^3 over [d_small, d_large]
    return kPi / 6.0 * (std::pow(d_large, 4) - std::pow(d_small, 4)) / (4.0 * (d_large - d_small));
  const double vs = kPi / 6.0 * d_small * d_small * d_small;
  const double vl = kPi / 6.0 * d_large * d_large * d_large;
  return fraction_small * vs + (1.0 - fraction_small) * vl;
}

double GrainSpec::mean_diameter() const {
  if (classes()) {
    double d = 0.0;
    for (std::size_t k = 0; k < class_diameters.size(); ++k) d += class_fractions[k] * class_diameters[k];
    return d;
  }
  return uniform ? 0.5 * (d_small + d_large) : fraction_small * d_small + (1.0 - fraction_small) * d_large;
}

double GrainSpec::diameter_of(std::size_t i, std::size_t n) const {
  if (classes()) {
    double cum = 0.0;
    for (std::size_t k = 0; k + 1 < class_diameters.size(); ++k) {
      cum += class_fractions[k];
      if (i < static_cast<std::size_t>(std::llround(cum * static_cast<double>(n)))) return class_diameters[k];
    }
    return class_diameters.back();
  }
  if (uniform) return d_small + (static_cast<double>(i) + 0.5) / static_cast<double>(n) * (d_large - d_small);
  const auto n_small = static_cast<std::size_t>(std::llround(fraction_small * static_cast<double>(n)));
  return i < n_small ? d_small : d_large;
}

double GrainSpec::mass(double d) const { return density * kPi / 6.0 * d * d * d; }

void Numerics::validate() const {
  require_positive(impact_speed, "numerics impact_speed");
  require(std::isfinite(dt_safety) && dt_safety >= 5.0,
          "numerics dt_safety must be >= 5 (steps per collision time); typical 20-50");
  require(std::isfinite(skin) && skin > 0.0 && skin <= 1.0, "numerics skin must be in (0, 1] small diameters");
  require(std::isfinite(max_overlap) && max_overlap > 0.0 && max_overlap < 0.5,
          "numerics max_overlap must be in (0, 0.5) of the small diameter");
  require(threads >= 1 && threads <= 256, "numerics threads must be in [1, 256]");
}

void SleepRule::validate() const {
  require(std::isfinite(speed) && speed >= 0.0, "sleep speed must be >= 0 m/s (0: no sleeping)");
  require(std::isfinite(force) && force > 0.0, "sleep force must be > 0 grain weights (the default: 30)");
  require(check_steps >= 10 && check_steps <= 100000000, "sleep check_steps must be in [10, 1e8]");
  require(std::isfinite(time) && time >= 0.0, "sleep time must be >= 0 s");
  require(std::isfinite(margin) && margin >= 0.0, "sleep margin must be >= 0 grain diameters");
}

void Grains::resize(std::size_t n) {
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &r, &m}) v->resize(n, 0.0);
  id.resize(n, 0);
}

void Grains::add(double px, double py, double pz, double radius, double mass) {
  const std::size_t n = size();
  resize(n + 1);
  x[n] = px; y[n] = py; z[n] = pz; r[n] = radius; m[n] = mass;
  id[n] = static_cast<std::int32_t>(n);
}

void Grains::erase_if(const std::vector<char>& remove) {
  require(remove.size() == size(), "Grains::erase_if: mask size differs from grain count");
  std::size_t k = 0;
  for (std::size_t i = 0; i < size(); ++i) {
    if (remove[i]) continue;
    for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &r, &m}) (*v)[k] = (*v)[i];
    id[k] = id[i];
    ++k;
  }
  resize(k);
}

// ------------------------------------------------------------------ the world

struct World::Impl {
  explicit Impl(int threads) : team(threads), nthreads(threads), tiles(threads) {}
  detail::Team team;
  int nthreads;
  // Forces and torques at the current positions (used by the next half kick).
  std::vector<double> fx, fy, fz, tx, ty, tz;
  std::vector<double> fx_old, fy_old, fz_old, tx_old, ty_old, tz_old;  // of the previous step
  // Per-thread accumulation buffers: 6 arrays of n each.
  std::vector<std::vector<double>> buf;
  std::vector<double> thread_max_overlap;
  std::vector<double> thread_wall_fx, thread_wall_fy, thread_wall_fz;  // walls' force on the grains (momentum balance)
  std::vector<double> thread_max_disp, thread_sum;
  // Verlet list (half, CSR) and the periodic image of j: dy = y[j] - y[i] + shift * ly.
  std::vector<std::int32_t> nb_start, nb_i, nb_j;  // nb_i: the i of each entry (the tiled loop's)
  std::vector<std::int8_t> nb_shift;
  // Per-thread scratch of the tiled pair loop: per entry, the force on i and n x F_t.
  // The list ends with kLanes padding entries (i = j = 0, never read back) so that a tile's
  // last vector may run past its end.
  static constexpr std::int32_t kTile = 512, kLanes = 8;
  struct Tile {
    static constexpr std::int32_t kCap = kTile + kLanes;
    alignas(64) double fx[kCap], fy[kCap], fz[kCap], cx[kCap], cy[kCap], cz[kCap], jx[kCap], jy[kCap], jz[kCap];
    alignas(64) double hx[kCap], hy[kCap], hz[kCap];  // the history law's springs of the tile's entries
    // The entries in contact (pass 1 of the tiled loop), in list order: i, j, the entry's index
    // in the list, and the separation from i to j with its square.
    alignas(64) std::int32_t ci[kCap], cj[kCap], cq[kCap];
    alignas(64) double gx[kCap], gy[kCap], gz[kCap], g2[kCap];
    // ... and the radii and i's velocity and spin (read in pass 1 from consecutive grains).
    alignas(64) double ri[kCap], rj[kCap], vx[kCap], vy[kCap], vz[kCap], wx[kCap], wy[kCap], wz[kCap];
    alignas(64) double mx[kCap], my[kCap], mz[kCap];  // the rolling torque on i (kRolling)
  };
  std::vector<Tile> tiles;
  std::vector<std::int32_t> ranges;  // thread t handles i in [ranges[t], ranges[t+1])
  // Thread t's pair loop writes its buffer at [ranges[t], written_hi[t]) only (j > i, and the
  // cell order keeps j within about one layer of cells above i): only that is zeroed and reduced.
  std::vector<std::int32_t> written_hi;
  std::vector<double> x0, y0, z0;    // positions at the last build
  std::vector<double> inv_m, inv_i;  // 1/m and 1/I (solid spheres: I = 2/5 m r^2), set at each build
  std::vector<double> kwall;         // each grain's Hertz stiffness on a wall or the intruder (pair_k(r, 0))
  // The history law: each list entry's tangential spring xi (i relative to j), and, at a build,
  // the touching pairs' springs by (smaller id, larger id) to carry them into the new list.
  std::vector<double> hx, hy, hz;
  bool advance_springs = false;  // store the advanced springs: only a step's evaluation does
  std::vector<std::pair<std::uint64_t, std::int32_t>> hkeys;  // key, index into hsave
  std::vector<double> hsave;
  // The history law on the intruder's contacts: each contact's spring with the grain's id and
  // the contact's world normal, at the last step (sorted by id, then by insertion) and this one.
  // A contact continues the spring of its grain whose normal is nearest, within kMergeAngle (a
  // grain sliding across the flat internal edges of a face grid keeps its spring).
  struct BodySpring {
    std::int32_t id, order;
    double nx, ny, nz, hx, hy, hz;
  };
  std::vector<BodySpring> bsp_prev, bsp_cur;
  Eigen::Vector2d intruder0{0.0, 0.0};
  double intruder_angle0 = 0.0;
  // Sleeping grains (SleepRule), per grain in the current order: asleep flags (a wake clears
  // them), the finish pass's mask (1 awake, 0 asleep), a sleeping grain's force from its frozen
  // pairs (pairs of two grains asleep at the build: out of the Verlet list), and the buffer the
  // finish pass adds (6 n: that force, plus the forces and torques of the extra pairs).
  std::vector<std::uint8_t> asleep;
  std::vector<double> aw, sx, sy, sz, xb;
  // A sleeping grain's net force and torque at its first evaluation asleep (NaN until then):
  // the wake test measures the change from it.
  std::vector<double> f0x, f0y, f0z, t0x, t0y, t0z;
  std::vector<double> quiet_since;  // the time since which each grain has been quiet (awake) or its wake
  // The frozen pairs, both directions, CSR by grain: partner, image shift, force on the grain.
  std::vector<std::int32_t> fz_start, fz_j;
  std::vector<std::int8_t> fz_shift;
  std::vector<double> fz_f;
  std::vector<std::int32_t> fp_i, fp_j;  // scratch of the build: the frozen pairs, i < j
  // The build's pair search, per thread over a range of grains (in the new order): its list
  // entries and frozen pairs, and each grain's entry count, concatenated in grain order after
  // (the same list as one thread's search, so the run does not depend on the thread count).
  struct BuildPart {
    std::vector<std::int32_t> nb_i, nb_j, fp_i, fp_j, count;
    std::vector<std::int8_t> nb_shift, fp_shift;
  };
  std::vector<BuildPart> parts;
  std::size_t most_pairs = 0;            // the most pairs (listed and frozen) a build has found
  std::vector<std::int8_t> fp_shift;
  // Extra pairs: each woken grain's pairs with the grains asleep at its wake, one segment per
  // woken grain (its index, entries [seg_start[s], seg_start[s + 1]) of ex_j, ex_shift), and the
  // grains whose xb entries they write (reset to the frozen force before each evaluation).
  std::vector<std::int32_t> seg_i, seg_start, ex_j, touched;
  std::vector<std::int8_t> ex_shift;
  std::vector<long> thread_wakes;
  double extra_max_overlap = 0.0;
  double t_build = 0.0;
  long build_step = 0;
  Eigen::Vector3d mesh0 = Eigen::Vector3d::Zero();            // the mesh intruder at the last build
  Eigen::Matrix3d mesh_rot0 = Eigen::Matrix3d::Identity();
  std::vector<std::int32_t> candidates;  // grains near the intruder
  // Scratch for the build.
  std::vector<std::int32_t> cell_of, cell_start, order;
  std::vector<double> tmp;
  std::vector<std::int32_t> tmp_i;  // ids during a permutation (swapped with Grains::id)
  std::vector<std::int32_t> fill;   // counting-sort cursors, one per cell
  bool valid = false;

  template <class F>
  void for_threads(F&& f) {
    team.run(f);
  }
};

World::World(Box box, GrainSpec spec, ContactLaw law, Numerics num, Grains grains)
    : box_(box), spec_(spec), law_(law), num_(num), g_(std::move(grains)),
      ceiling_(std::numeric_limits<double>::quiet_NaN()) {
  spec_.validate();
  law_.validate();
  num_.validate();
  require_positive(box_.lx, "box lx");
  require_positive(box_.ly, "box ly");
  const double cell = spec_.d_large + num_.skin * spec_.d_small;
  require(box_.lx >= spec_.d_large, "box lx must be at least one large grain diameter");
  require(box_.lx / cell * (box_.ly / cell) <= 2e6,
          "box lx * ly is too large for the neighbour grid (more than 2e6 cells in a layer)");
  require(!box_.periodic_y || box_.ly >= 3.0 * cell,
          "box ly = " + std::to_string(box_.ly) + " m is too thin: the periodic axis needs at least 3 cells of "
          "(d_large + skin) = " + std::to_string(3.0 * cell) + " m");
  for (std::size_t i = 0; i < g_.size(); ++i) {
    const bool ok = std::isfinite(g_.x[i]) && std::isfinite(g_.y[i]) && std::isfinite(g_.z[i]) &&
                    std::isfinite(g_.vx[i]) && std::isfinite(g_.vy[i]) && std::isfinite(g_.vz[i]) &&
                    std::isfinite(g_.wx[i]) && std::isfinite(g_.wy[i]) && std::isfinite(g_.wz[i]) &&
                    g_.r[i] > 0.0 && g_.m[i] > 0.0 && std::isfinite(g_.r[i]) && std::isfinite(g_.m[i]);
    require(ok, "grain " + std::to_string(i) + ": non-finite state or non-positive radius or mass");
    require(2.0 * g_.r[i] <= spec_.d_large * (1.0 + 1e-9) && 2.0 * g_.r[i] >= spec_.d_small * (1.0 - 1e-9),
            "grain " + std::to_string(i) + ": diameter outside [d_small, d_large] of the grain spec");
  }
  // The lightest pair: two small grains, m_eff = m_s / 2.
  const double m_eff = 0.5 * spec_.mass(spec_.d_small);
  t_collision_ = undamped_collision(law_, law_.pair_k(0.5 * spec_.d_small, 0.5 * spec_.d_small), m_eff, num_.impact_speed).duration;
  dt_ = t_collision_ / num_.dt_safety;
  impl_ = std::make_unique<Impl>(num_.threads);
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

Grains& World::grains_mut() {
  impl_->valid = false;
  impl_->asleep.clear();  // the grains may have changed: all awake, quiet from the next build
  impl_->f0x.clear();
  return g_;
}

void World::set_rolling_resistance(double mu_roll) {
  ContactLaw l = law_;
  l.mu_roll = mu_roll;
  l.validate();
  law_ = l;
}

void World::set_grain_rotation(bool on) {
  law_.grain_rotation = on;
  impl_->valid = false;  // the next build sets the inverse inertias (and zeroes the spins)
}

void World::set_max_overlap(double bound) {
  Numerics n = num_;
  n.max_overlap = bound;
  n.validate();
  num_ = n;
}

void World::set_sleep(const SleepRule& rule) {
  rule.validate();
  require(!rule.on() || !law_.history,
          "sleeping grains are not supported with the tangential history law (a sleeping pair's spring is not "
          "kept): set the sleep speed to 0 or use the regularised Coulomb law");
  sleep_ = rule;
  impl_->valid = false;
  if (!rule.on()) impl_->asleep.clear();
}

std::size_t World::asleep_count() const {
  const auto& a = impl_->asleep;
  return a.size() == g_.size() ? static_cast<std::size_t>(std::count(a.begin(), a.end(), std::uint8_t{1})) : 0;
}

SleepReport World::sleep_report() const {
  SleepReport r;
  r.on = sleep_.on();
  r.speed = sleep_.speed;
  r.force = sleep_.force;
  r.time = sleep_.time;
  r.margin = sleep_.margin;
  r.asleep_fraction = g_.size() ? static_cast<double>(asleep_count()) / static_cast<double>(g_.size()) : 0.0;
  r.wakes = wakes_;
  return r;
}

bool World::asleep(std::size_t i) const {
  require(i < g_.size(), "World::asleep: grain index out of range");
  return impl_->asleep.size() == g_.size() && impl_->asleep[i] != 0;
}

void World::set_intruder(std::unique_ptr<Intruder> intr) {
  intruder_ = std::move(intr);
  if (intruder_) mesh_.reset();
  impl_->valid = false;
}

void World::set_mesh_intruder(std::unique_ptr<MeshIntruder> intr) {
  mesh_ = std::move(intr);
  if (mesh_) intruder_.reset();
  impl_->valid = false;
}

void World::rebuild(bool in_step) {
  Impl& w = *impl_;
  const std::size_t n = g_.size();
  const double ly = box_.ly;
  const double skin = num_.skin * spec_.d_small;
  // Sleeping grains: who falls asleep at this build (SleepRule; in the old order, before y is
  // wrapped, against the positions of the last build).
  const bool sleeping = sleep_.on();
  if (!sleeping || w.asleep.size() != n) w.asleep.assign(n, 0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (sleeping && w.f0x.size() != n) {
    for (auto* v : {&w.f0x, &w.f0y, &w.f0z, &w.t0x, &w.t0y, &w.t0z}) v->assign(n, nan);
    w.quiet_since.assign(n, time_);
  }
  if (sleeping && in_step && w.x0.size() == n) {
    const double vs2 = sleep_.speed * sleep_.speed;
    const double reach = sleep_.speed * (time_ - w.t_build), reach2 = reach * reach;
    // A grain falling from rest passes `speed` after speed / g: quiet for twice that, it is not falling.
    const double quiet_time = std::max(sleep_.time, 2.0 * sleep_.speed / std::max(std::abs(gravity_), 1e-300));
    for (std::size_t i = 0; i < n; ++i) {
      if (w.asleep[i]) continue;
      const double v2 = g_.vx[i] * g_.vx[i] + g_.vy[i] * g_.vy[i] + g_.vz[i] * g_.vz[i];
      const double s2 = g_.r[i] * g_.r[i] * (g_.wx[i] * g_.wx[i] + g_.wy[i] * g_.wy[i] + g_.wz[i] * g_.wz[i]);
      const double ex = g_.x[i] - w.x0[i], ey = g_.y[i] - w.y0[i], ez = g_.z[i] - w.z0[i];
      // Quiet over this build interval; asleep once quiet for the rule's time.
      const bool quiet = v2 < vs2 && s2 < vs2 && ex * ex + ey * ey + ez * ez < reach2;
      if (!quiet) w.quiet_since[i] = time_;
      w.asleep[i] = quiet && time_ - w.quiet_since[i] >= quiet_time;
      if (w.asleep[i]) w.f0x[i] = w.f0y[i] = w.f0z[i] = w.t0x[i] = w.t0y[i] = w.t0z[i] = nan;  // set at the next pass
    }
  }
  // The history law: keep the touching pairs' springs by their grains' ids (the build renumbers
  // the grains and the entries), oriented from the smaller id to the larger.
  w.hkeys.clear();
  w.hsave.clear();
  if (law_.history && w.hx.size() == w.nb_j.size() && !w.nb_j.empty()) {
    const std::size_t entries = w.nb_j.size() - Impl::kLanes;
    for (std::size_t q = 0; q < entries; ++q) {
      if (w.hx[q] == 0.0 && w.hy[q] == 0.0 && w.hz[q] == 0.0) continue;
      const std::int32_t a = g_.id[w.nb_i[q]], b = g_.id[w.nb_j[q]];
      const double sign = a < b ? 1.0 : -1.0;
      const auto lo = static_cast<std::uint64_t>(std::min(a, b)), hi = static_cast<std::uint64_t>(std::max(a, b));
      w.hkeys.emplace_back((lo << 32) | hi, static_cast<std::int32_t>(w.hsave.size()));
      w.hsave.insert(w.hsave.end(), {sign * w.hx[q], sign * w.hy[q], sign * w.hz[q]});
    }
    std::sort(w.hkeys.begin(), w.hkeys.end());
  }
  // Wrap y (only here: between builds the stored images stay consistent).
  for (std::size_t i = 0; i < n && box_.periodic_y; ++i) {
    double y = g_.y[i] - ly * std::floor(g_.y[i] / ly);
    if (y >= ly) y -= ly;
    g_.y[i] = y;
  }
  double zmin = 0.0, zmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    zmin = std::min(zmin, g_.z[i]);
    zmax = std::max(zmax, g_.z[i]);
  }
  const double cell = spec_.d_large + skin;
  const int nx = std::max(1, static_cast<int>(box_.lx / cell));  // bounded by the constructor
  const int ny = std::max(box_.periodic_y ? 3 : 1, static_cast<int>(ly / cell));
  const double nzd = std::floor((zmax - zmin) / cell) + 1.0;
  if (!(nzd * nx * ny <= kMaxCells)) {
    std::ostringstream m;
    m << "DEM check failed at step " << steps_ << " (t = " << time_ << " s): the grains span " << zmax - zmin
      << " m in z, more than a neighbour grid of " << kMaxCells << " cells can hold; a grain has escaped the bed: "
         "lower the speeds or raise dt_safety";
    throw SimulationError(m.str());
  }
  const int nz = static_cast<int>(nzd);
  const double sx = nx / box_.lx, sy = ny / ly, sz = 1.0 / cell;
  // Clamped in double before the conversion: any finite coordinate maps to a valid cell.
  auto cx = [&](double x) { return static_cast<int>(std::clamp(x * sx, 0.0, nx - 1.0)); };
  auto cy = [&](double y) { return static_cast<int>(std::clamp(y * sy, 0.0, ny - 1.0)); };
  auto cz = [&](double z) { return static_cast<int>(std::clamp((z - zmin) * sz, 0.0, nz - 1.0)); };
  const std::size_t ncell = static_cast<std::size_t>(nx) * ny * nz;
  w.cell_of.resize(n);
  w.cell_start.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const int c = (cz(g_.z[i]) * ny + cy(g_.y[i])) * nx + cx(g_.x[i]);
    w.cell_of[i] = c;
    ++w.cell_start[c + 1];
  }
  std::partial_sum(w.cell_start.begin(), w.cell_start.end(), w.cell_start.begin());
  // Counting sort: order[k] = old index of the grain placed at k.
  w.order.resize(n);
  {
    std::vector<std::int32_t>& fill = w.fill;
    fill.assign(w.cell_start.begin(), w.cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) w.order[fill[w.cell_of[i]]++] = static_cast<std::int32_t>(i);
  }
  // Permute grain arrays and the current forces.
  auto permute = [&](std::vector<double>& v) {
    w.tmp.resize(n);
    for (std::size_t k = 0; k < n; ++k) w.tmp[k] = v[w.order[k]];
    v.swap(w.tmp);
  };
  for (auto* v : {&g_.x, &g_.y, &g_.z, &g_.vx, &g_.vy, &g_.vz, &g_.wx, &g_.wy, &g_.wz, &g_.r, &g_.m})
    permute(*v);
  if (w.fx.size() == n)
    for (auto* v : {&w.fx, &w.fy, &w.fz, &w.tx, &w.ty, &w.tz}) permute(*v);
  if (w.fx_old.size() == n)
    for (auto* v : {&w.fx_old, &w.fy_old, &w.fz_old, &w.tx_old, &w.ty_old, &w.tz_old}) permute(*v);
  if (sleeping)
    for (auto* v : {&w.f0x, &w.f0y, &w.f0z, &w.t0x, &w.t0y, &w.t0z, &w.quiet_since}) permute(*v);
  w.tmp_i.resize(n);
  for (std::size_t k = 0; k < n; ++k) w.tmp_i[k] = g_.id[w.order[k]];
  g_.id.swap(w.tmp_i);
  for (std::size_t k = 0; k < n; ++k) w.tmp_i[k] = w.asleep[w.order[k]];
  for (std::size_t k = 0; k < n; ++k) w.asleep[k] = static_cast<std::uint8_t>(w.tmp_i[k]);
  // Cells in the new order.
  for (std::size_t i = 0; i < n; ++i) w.cell_of[i] = (cz(g_.z[i]) * ny + cy(g_.y[i])) * nx + cx(g_.x[i]);
  // Intruder candidates; while grains sleep, the grains near the intruder are woken.
  const double wake_margin = sleep_.margin * spec_.mean_diameter();
  auto wake_near = [&](std::size_t i) {
    wakes_ += w.asleep[i];
    if (w.asleep[i]) w.quiet_since[i] = time_;
    w.asleep[i] = 0;
  };
  w.candidates.clear();
  if (intruder_) {
    // The outline's world box at this build, grown by a grain radius and the skin; a turning
    // intruder by its bounding circle (it may turn until the next build).
    const double margin = 0.5 * spec_.d_large + skin;
    Eigen::Vector2d lo, hi;
    intruder_->world_bounds(lo, hi);
    if (intruder_->omega != 0.0) {
      lo = intruder_->position - Eigen::Vector2d::Constant(intruder_->bounding_radius());
      hi = intruder_->position + Eigen::Vector2d::Constant(intruder_->bounding_radius());
    }
    lo -= Eigen::Vector2d::Constant(margin);
    hi += Eigen::Vector2d::Constant(margin);
    for (std::size_t i = 0; i < n; ++i)
      if (g_.x[i] >= lo.x() && g_.x[i] <= hi.x() && g_.z[i] >= lo.y() && g_.z[i] <= hi.y())
        w.candidates.push_back(static_cast<std::int32_t>(i));
    // Sleeping: the grains within the sleep margin of the candidates' box stay awake.
    lo -= Eigen::Vector2d::Constant(wake_margin);
    hi += Eigen::Vector2d::Constant(wake_margin);
    for (std::size_t i = 0; i < n && sleeping; ++i)
      if (g_.x[i] >= lo.x() && g_.x[i] <= hi.x() && g_.z[i] >= lo.y() && g_.z[i] <= hi.y()) wake_near(i);
    w.intruder0 = intruder_->position;
    w.intruder_angle0 = intruder_->angle;
    check_outside_intruder();
  }
  if (mesh_) {  // the bounding sphere, grown by a grain radius and the skin
    const double reach = mesh_->bounding_radius() + 0.5 * spec_.d_large + skin;
    const Eigen::Vector3d c = mesh_->position;
    for (std::size_t i = 0; i < n; ++i) {
      const double dx = g_.x[i] - c.x(), dy = g_.y[i] - c.y(), dz = g_.z[i] - c.z();
      if (std::abs(dx) <= reach && std::abs(dy) <= reach && std::abs(dz) <= reach)
        w.candidates.push_back(static_cast<std::int32_t>(i));
      const double far = reach + wake_margin;
      if (sleeping && std::abs(dx) <= far && std::abs(dy) <= far && std::abs(dz) <= far) wake_near(i);
    }
    w.mesh0 = mesh_->position;
    w.mesh_rot0 = mesh_->rotation;
    check_outside_intruder();
  }
  // Sleeping grains are at rest.
  for (std::size_t i = 0; i < n; ++i)
    if (w.asleep[i]) g_.vx[i] = g_.vy[i] = g_.vz[i] = g_.wx[i] = g_.wy[i] = g_.wz[i] = 0.0;
  // Half Verlet list; the pairs of two sleeping grains are kept apart (frozen pairs). Each
  // thread searches a range of grains into its part; the parts are then joined in order.
  const std::uint8_t* A = w.asleep.data();
  const int T = w.nthreads;
  w.parts.resize(static_cast<std::size_t>(T));
  w.for_threads([&](int t) {
    Impl::BuildPart& P = w.parts[static_cast<std::size_t>(t)];
    const std::size_t i0 = n * static_cast<std::size_t>(t) / static_cast<std::size_t>(T);
    const std::size_t i1 = n * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(T);
    P.nb_i.clear(); P.nb_j.clear(); P.nb_shift.clear();
    P.fp_i.clear(); P.fp_j.clear(); P.fp_shift.clear();
    // Each part can hold all the pairs of the busiest build so far: a part grows (allocates)
    // only when the total does, however the grains (and, sleeping, the split) move between parts.
    for (auto* v : {&P.nb_i, &P.nb_j}) v->reserve(w.most_pairs);
    P.nb_shift.reserve(w.most_pairs);
    if (sleeping) {
      for (auto* v : {&P.fp_i, &P.fp_j}) v->reserve(w.most_pairs);
      P.fp_shift.reserve(w.most_pairs);
    }
    P.count.assign(i1 - i0, 0);
    for (std::size_t i = i0; i < i1; ++i) {
      const int c = w.cell_of[i];
      const int ix = c % nx, iy = (c / nx) % ny, iz = c / (nx * ny);
      const double xi = g_.x[i], yi = g_.y[i], zi = g_.z[i], ri = g_.r[i];
      const std::size_t before = P.nb_j.size();
      for (int oz = -1; oz <= 1; ++oz) {
        const int jz = iz + oz;
        if (jz < 0 || jz >= nz) continue;
        for (int oy = -1; oy <= 1; ++oy) {
          int jy = iy + oy;
          std::int8_t shift = 0;
          if (!box_.periodic_y && (jy < 0 || jy >= ny)) continue;
          if (jy < 0) { jy += ny; shift = -1; }
          if (jy >= ny) { jy -= ny; shift = 1; }
          for (int ox = -1; ox <= 1; ++ox) {
            const int jx = ix + ox;
            if (jx < 0 || jx >= nx) continue;
            const int cj = (jz * ny + jy) * nx + jx;
            for (int k = w.cell_start[cj]; k < w.cell_start[cj + 1]; ++k) {
              if (static_cast<std::size_t>(k) <= i) continue;
              const double dx = g_.x[k] - xi, dy = g_.y[k] + shift * ly - yi, dz = g_.z[k] - zi;
              const double rc = ri + g_.r[k] + skin;
              if (dx * dx + dy * dy + dz * dz < rc * rc) {
                if (A[i] & A[k]) {
                  P.fp_i.push_back(static_cast<std::int32_t>(i));
                  P.fp_j.push_back(k);
                  P.fp_shift.push_back(shift);
                  continue;
                }
                P.nb_i.push_back(static_cast<std::int32_t>(i));
                P.nb_j.push_back(k);
                P.nb_shift.push_back(shift);
              }
            }
          }
        }
      }
      P.count[i - i0] = static_cast<std::int32_t>(P.nb_j.size() - before);
    }
  });
  // Join: sizes first (the vectors keep their capacity, so a build allocates only when the pair
  // count reaches a new high), then each part's entries at its offset, in parallel.
  std::size_t listed = 0, frozen = 0;
  for (const auto& P : w.parts) {
    listed += P.nb_j.size();
    frozen += P.fp_j.size();
  }
  w.most_pairs = std::max(w.most_pairs, listed + frozen + Impl::kLanes);
  for (auto* v : {&w.nb_i, &w.nb_j}) {
    v->reserve(w.most_pairs);
    v->resize(listed + Impl::kLanes);
  }
  w.nb_shift.reserve(w.most_pairs);
  w.nb_shift.resize(listed + Impl::kLanes);
  if (sleeping) {
    for (auto* v : {&w.fp_i, &w.fp_j}) v->reserve(w.most_pairs);
    w.fp_shift.reserve(w.most_pairs);
  }
  w.fp_i.resize(frozen);
  w.fp_j.resize(frozen);
  w.fp_shift.resize(frozen);
  w.nb_start.resize(n + 1);
  w.nb_start[0] = 0;
  {
    std::size_t i = 0;
    for (const auto& P : w.parts)
      for (const std::int32_t c : P.count) {
        w.nb_start[i + 1] = w.nb_start[i] + c;
        ++i;
      }
  }
  w.for_threads([&](int t) {
    std::size_t at = 0, fat = 0;
    for (int u = 0; u < t; ++u) {
      at += w.parts[static_cast<std::size_t>(u)].nb_j.size();
      fat += w.parts[static_cast<std::size_t>(u)].fp_j.size();
    }
    const Impl::BuildPart& P = w.parts[static_cast<std::size_t>(t)];
    std::copy(P.nb_i.begin(), P.nb_i.end(), w.nb_i.begin() + static_cast<std::ptrdiff_t>(at));
    std::copy(P.nb_j.begin(), P.nb_j.end(), w.nb_j.begin() + static_cast<std::ptrdiff_t>(at));
    std::copy(P.nb_shift.begin(), P.nb_shift.end(), w.nb_shift.begin() + static_cast<std::ptrdiff_t>(at));
    std::copy(P.fp_i.begin(), P.fp_i.end(), w.fp_i.begin() + static_cast<std::ptrdiff_t>(fat));
    std::copy(P.fp_j.begin(), P.fp_j.end(), w.fp_j.begin() + static_cast<std::ptrdiff_t>(fat));
    std::copy(P.fp_shift.begin(), P.fp_shift.end(), w.fp_shift.begin() + static_cast<std::ptrdiff_t>(fat));
  });
  // The padding entries (i = j = 0, never read back).
  std::fill(w.nb_i.end() - Impl::kLanes, w.nb_i.end(), 0);
  std::fill(w.nb_j.end() - Impl::kLanes, w.nb_j.end(), 0);
  std::fill(w.nb_shift.end() - Impl::kLanes, w.nb_shift.end(), std::int8_t{0});
  if (law_.history) {  // the kept springs into the new list (binary search by the pair's ids)
    w.hx.assign(w.nb_j.size(), 0.0);
    w.hy.assign(w.nb_j.size(), 0.0);
    w.hz.assign(w.nb_j.size(), 0.0);
    const std::size_t entries = w.nb_j.size() - Impl::kLanes;
    for (std::size_t q = 0; q < entries && !w.hkeys.empty(); ++q) {
      const std::int32_t a = g_.id[w.nb_i[q]], b = g_.id[w.nb_j[q]];
      const auto lo = static_cast<std::uint64_t>(std::min(a, b)), hi = static_cast<std::uint64_t>(std::max(a, b));
      const std::uint64_t key = (lo << 32) | hi;
      const auto it = std::lower_bound(w.hkeys.begin(), w.hkeys.end(), std::make_pair(key, std::int32_t{0}));
      if (it == w.hkeys.end() || it->first != key) continue;
      const double sign = a < b ? 1.0 : -1.0;
      const double* h = &w.hsave[static_cast<std::size_t>(it->second)];
      w.hx[q] = sign * h[0];
      w.hy[q] = sign * h[1];
      w.hz[q] = sign * h[2];
    }
  }
  // Balance the pair loop: thread t gets about 1/T of the pairs (plus a share per grain).
  w.ranges.assign(T + 1, static_cast<std::int32_t>(n));
  w.ranges[0] = 0;
  {
    const double total = static_cast<double>(w.nb_start[n]) + 2.0 * static_cast<double>(n);
    int t = 1;
    for (std::size_t i = 0; i < n && t < T; ++i) {
      const double done = static_cast<double>(w.nb_start[i]) + 2.0 * static_cast<double>(i);
      if (done >= total * t / T) w.ranges[t++] = static_cast<std::int32_t>(i);
    }
  }
  w.inv_m.resize(n);
  w.inv_i.resize(n);
  w.kwall.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    w.inv_m[i] = 1.0 / g_.m[i];
    w.inv_i[i] = law_.grain_rotation ? 2.5 * w.inv_m[i] / (g_.r[i] * g_.r[i]) : 0.0;
    w.kwall[i] = law_.pair_k(g_.r[i], 0.0);
  }
  if (!law_.grain_rotation)  // grains that do not turn (ContactLaw::grain_rotation): no spin, ever
    for (std::size_t i = 0; i < n; ++i) g_.wx[i] = g_.wy[i] = g_.wz[i] = 0.0;
  w.x0 = g_.x;
  w.y0 = g_.y;
  w.z0 = g_.z;
  if (sleeping) freeze_pairs();
  w.t_build = time_;
  w.build_step = steps_;
  w.written_hi.assign(T, 0);
  for (int t = 0; t < T; ++t) {
    std::int32_t hi = w.ranges[t + 1];
    for (std::int32_t q = w.nb_start[w.ranges[t]]; q < w.nb_start[w.ranges[t + 1]]; ++q) hi = std::max(hi, w.nb_j[q] + 1);
    w.written_hi[t] = hi;
  }
  w.buf.resize(T);
  for (auto& b : w.buf) b.assign(6 * n, 0.0);
  w.thread_max_overlap.assign(T, 0.0);
  w.thread_wall_fx.assign(T, 0.0);
  w.thread_wall_fy.assign(T, 0.0);
  w.thread_wall_fz.assign(T, 0.0);
  w.thread_max_disp.assign(T, 0.0);
  w.thread_sum.assign(T, 0.0);
  w.thread_wakes.assign(T, 0);
  w.valid = true;
  ++rebuilds_;
}

// The frozen pairs of this build (both grains asleep; fp_*): their forces, which stay as they
// are while both sleep (at rest the paper's law has no damping and no friction: the elastic
// normal force alone), summed into each sleeping grain's frozen force (sx, sy, sz) and kept per
// pair, both directions, for the wake of either (wake_grains).
void World::freeze_pairs() {
  Impl& w = *impl_;
  const std::size_t n = g_.size(), np = w.fp_i.size();
  const double ly = box_.ly;
  w.sx.assign(n, 0.0);
  w.sy.assign(n, 0.0);
  w.sz.assign(n, 0.0);
  w.fz_start.assign(n + 1, 0);
  for (std::size_t p = 0; p < np; ++p) {
    ++w.fz_start[w.fp_i[p] + 1];
    ++w.fz_start[w.fp_j[p] + 1];
  }
  std::partial_sum(w.fz_start.begin(), w.fz_start.end(), w.fz_start.begin());
  w.fill.assign(w.fz_start.begin(), w.fz_start.end() - 1);
  w.fz_j.reserve(2 * w.most_pairs);  // as the lists: capacity for every pair frozen
  w.fz_shift.reserve(2 * w.most_pairs);
  w.fz_f.reserve(6 * w.most_pairs);
  w.fz_j.resize(2 * np);
  w.fz_shift.resize(2 * np);
  w.fz_f.resize(6 * np);
  for (std::size_t p = 0; p < np; ++p) {
    const std::int32_t i = w.fp_i[p], j = w.fp_j[p];
    const std::int8_t sh = w.fp_shift[p];
    const double dx = g_.x[j] - g_.x[i], dy = g_.y[j] + sh * ly - g_.y[i], dz = g_.z[j] - g_.z[i];
    const double d = std::sqrt(dx * dx + dy * dy + dz * dz), delta = g_.r[i] + g_.r[j] - d;
    const double fn = delta > 0.0 ? normal_force(law_.pair_k(g_.r[i], g_.r[j]), law_.gn, delta, 0.0, law_.hooke) / d : 0.0;
    const double fx = -fn * dx, fy = -fn * dy, fz = -fn * dz;  // on i (the normal from i to j is d / |d|)
    w.sx[i] += fx; w.sy[i] += fy; w.sz[i] += fz;
    w.sx[j] -= fx; w.sy[j] -= fy; w.sz[j] -= fz;
    const std::int32_t qi = w.fill[i]++, qj = w.fill[j]++;
    w.fz_j[qi] = j; w.fz_shift[qi] = sh;
    w.fz_j[qj] = i; w.fz_shift[qj] = static_cast<std::int8_t>(-sh);
    w.fz_f[3 * qi] = fx; w.fz_f[3 * qi + 1] = fy; w.fz_f[3 * qi + 2] = fz;
    w.fz_f[3 * qj] = -fx; w.fz_f[3 * qj + 1] = -fy; w.fz_f[3 * qj + 2] = -fz;
  }
  w.aw.resize(n);
  for (std::size_t i = 0; i < n; ++i) w.aw[i] = w.asleep[i] ? 0.0 : 1.0;
  w.xb.assign(6 * n, 0.0);
  std::copy(w.sx.begin(), w.sx.end(), w.xb.begin());
  std::copy(w.sy.begin(), w.sy.end(), w.xb.begin() + n);
  std::copy(w.sz.begin(), w.sz.end(), w.xb.begin() + 2 * n);
  w.seg_i.clear();
  w.seg_start.assign(1, 0);
  w.ex_j.clear();
  w.ex_shift.clear();
  w.touched.clear();
  // The extras' bounds (every grain wakes, every frozen pair becomes extra): wake_grains, within
  // a step, never allocates.
  w.seg_i.reserve(n);
  w.seg_start.reserve(n + 1);
  w.ex_j.reserve(2 * np);
  w.ex_shift.reserve(2 * np);
  w.touched.reserve(n + 2 * np);
}

// The grains the last finish pass woke (mask 1, still flagged asleep): each one's frozen pairs
// with grains still asleep become its segment of extra pairs, computed every step from now on,
// and leave the partners' frozen forces; its own frozen force is now all in its pairs.
void World::wake_grains() {
  Impl& w = *impl_;
  const std::size_t n = g_.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!w.asleep[i] || w.aw[i] == 0.0) continue;
    w.asleep[i] = 0;
    w.quiet_since[i] = time_;
    ++wakes_;
    w.seg_i.push_back(static_cast<std::int32_t>(i));
    for (std::int32_t q = w.fz_start[i]; q < w.fz_start[i + 1]; ++q) {
      const std::int32_t k = w.fz_j[q];
      if (!w.asleep[k]) continue;  // awake: the pair is in the list, or was added at k's wake
      w.ex_j.push_back(k);
      w.ex_shift.push_back(w.fz_shift[q]);
      w.sx[k] += w.fz_f[3 * q];  // the entry holds the force on i; k's is the opposite
      w.sy[k] += w.fz_f[3 * q + 1];
      w.sz[k] += w.fz_f[3 * q + 2];
      w.touched.push_back(k);
    }
    w.seg_start.push_back(static_cast<std::int32_t>(w.ex_j.size()));
    w.sx[i] = w.sy[i] = w.sz[i] = 0.0;
    w.touched.push_back(static_cast<std::int32_t>(i));
  }
}

// The extra pairs' forces into xb (serial: few pairs), after resetting the entries they write
// to the grains' frozen forces.
void World::extra_forces(double& dmax) {
  Impl& w = *impl_;
  const std::size_t n = g_.size();
  double* xb = w.xb.data();
  for (const std::int32_t i : w.touched) {
    xb[i] = w.sx[i]; xb[n + i] = w.sy[i]; xb[2 * n + i] = w.sz[i];
    xb[3 * n + i] = xb[4 * n + i] = xb[5 * n + i] = 0.0;
  }
  if (w.seg_i.empty()) return;
  pair_forces(-1, false);
  dmax = std::max(dmax, w.extra_max_overlap);
}

namespace {
// The history spring of one contact (contact.hpp): turn xi onto the tangent plane (normal n),
// advance it by the slip velocity v_t over dt, F_t = -(kt xi + gt v_t), capped at `cap` = mu F_n
// (then xi is reset to give exactly the capped force). Branch-free, for the vector loop.
inline __attribute__((always_inline)) void history_spring(double& hx, double& hy, double& hz, double nx, double ny,
                                                          double nz, double vx, double vy, double vz, double kt,
                                                          double gt, double cap, double dt, double& fx, double& fy,
                                                          double& fz) {
  const double hn = hx * nx + hy * ny + hz * nz;
  hx = hx - hn * nx + vx * dt;
  hy = hy - hn * ny + vy * dt;
  hz = hz - hn * nz + vz * dt;
  fx = -(kt * hx + gt * vx);
  fy = -(kt * hy + gt * vy);
  fz = -(kt * hz + gt * vz);
  const double f2 = fx * fx + fy * fy + fz * fz;
  const bool slip = f2 > cap * cap;
  const double scale = slip ? cap / std::sqrt(f2 > 0.0 ? f2 : 1.0) : 1.0;
  fx *= scale;
  fy *= scale;
  fz *= scale;
  const double ikt = kt > 0.0 ? 1.0 / kt : 0.0;
  hx = slip ? -(fx + gt * vx) * ikt : hx;
  hy = slip ? -(fy + gt * vy) * ikt : hy;
  hz = slip ? -(fz + gt * vz) * ikt : hz;
}
}  // namespace

// The tangential force on grain i (id `id`) at an intruder contact under the history law:
// the spring its grain had at the last step with the nearest normal (within kMergeAngle; else a
// new spring), advanced by the slip (vx, vy, vz) over the step and capped at `cap`, stored for
// the next step when the springs advance.
Eigen::Vector3d World::body_spring(std::int32_t id, double nx, double ny, double nz, double vx, double vy, double vz,
                                   double kt, double gt, double cap) {
  Impl& w = *impl_;
  const auto first = std::lower_bound(w.bsp_prev.begin(), w.bsp_prev.end(), id,
                                      [](const Impl::BodySpring& b, std::int32_t v) { return b.id < v; });
  double hx = 0.0, hy = 0.0, hz = 0.0, best = std::cos(kMergeAngle);
  for (auto it = first; it != w.bsp_prev.end() && it->id == id; ++it) {
    const double c = it->nx * nx + it->ny * ny + it->nz * nz;
    if (c > best) {
      best = c;
      hx = it->hx; hy = it->hy; hz = it->hz;
    }
  }
  double fx, fy, fz;
  history_spring(hx, hy, hz, nx, ny, nz, vx, vy, vz, kt, gt, cap, dt_, fx, fy, fz);
  if (w.advance_springs)
    w.bsp_cur.push_back({id, static_cast<std::int32_t>(w.bsp_cur.size()), nx, ny, nz, hx, hy, hz});
  return {fx, fy, fz};
}

// At the end of a step's intruder contacts: this step's springs become the last step's.
void World::advance_body_springs() {
  Impl& w = *impl_;
  if (!w.advance_springs) return;
  std::sort(w.bsp_cur.begin(), w.bsp_cur.end(), [](const Impl::BodySpring& a, const Impl::BodySpring& b) {
    return a.id != b.id ? a.id < b.id : a.order < b.order;
  });
  w.bsp_prev.swap(w.bsp_cur);
  w.bsp_cur.clear();
}

// The pair loop, two ways. Both walk the half Verlet list of thread t's grains in the same
// order and give the same forces to rounding (tests/dem/test_world.cpp compares them).
//   reference: one pair at a time, skipping the entries not in contact.
//   tiled (what step() runs): the entries of a run of grains (at most kTile of them) go
//     through a vectorised pass that computes every entry's force on i and its torque factor
//     n x F_t, branch-free (an entry not in contact gets zeros), into the thread's tile; a
//     scalar pass then adds them to i (in registers) and to j (in the thread's buffer).
//     The pass's square roots and division run 8 wide (AVX-512) or 4 wide (AVX2).
void World::pair_forces(int t, bool reference) {
  const bool material = law_.material(), rolling = law_.mu_roll > 0.0;
  if (law_.history) {
    if (rolling) material ? pair_forces_law<true, true, true>(t, reference) : pair_forces_law<false, true, true>(t, reference);
    else material ? pair_forces_law<true, true, false>(t, reference) : pair_forces_law<false, true, false>(t, reference);
  } else {
    if (rolling) material ? pair_forces_law<true, false, true>(t, reference) : pair_forces_law<false, false, true>(t, reference);
    else material ? pair_forces_law<true, false, false>(t, reference) : pair_forces_law<false, false, false>(t, reference);
  }
}

namespace {
// Rolling resistance of a grain of radius r on the intruder (contact.hpp: R* = r), relative
// angular velocity o (grain minus body), contact normal n, elastic normal force fe: the torque
// on the grain (the body gets its opposite).
inline Eigen::Vector3d rolling_on_body(double mu_roll, double vreg, double r, double fe, const Eigen::Vector3d& o,
                                       const Eigen::Vector3d& n) {
  const Eigen::Vector3d wt = o - o.dot(n) * n;
  return -(mu_roll * r * fe / std::max(wt.norm(), vreg / r)) * wt;
}
}  // namespace

// kMaterial: each pair's Hertz stiffness (4/3) E* sqrt(R*) (contact.hpp); else the paper's k.
// kHistory: the tangential history spring with its Coulomb cap; else the paper's regularised
// Coulomb. kRolling: rolling resistance between grains (contact.hpp, ContactLaw::mu_roll), a
// torque -mu_r R*^2 F_e w_t / max(R* |w_t|, v_reg) on i (w_t the relative spin w_i - w_j off
// the normal, F_e the elastic normal force), its opposite on j. The paper's law (false, false,
// false) has none of their terms.
template <bool kMaterial, bool kHistory, bool kRolling>
void World::pair_forces_law(int t, bool reference) {
  Impl& w = *impl_;
  const std::size_t n = g_.size();
  const double ly = box_.ly;
  const double k = law_.k, gn = law_.gn, mu = law_.mu_pp, vreg = law_.slip_speed;
  const double kE = law_.e_star_43(false);
  const double ktr = law_.tangent_factor() * law_.tangential_ratio, dt = dt_, mr = law_.mu_roll;
  // The Hookean law has no delta^{1/2} under its normal law (contact.hpp): s = sqrt(delta) sa + sb,
  // exactly sqrt(delta) for Hertz (sa = 1, sb = 0) and 1 for Hooke, arithmetic that keeps the
  // loops below vectorised (a select on the law does not).
  const double sa = law_.hooke ? 0.0 : 1.0, sb = 1.0 - sa;
  double* HX = w.hx.data(); double* HY = w.hy.data(); double* HZ = w.hz.data();
  const bool adv = w.advance_springs;
  const double* X = g_.x.data(); const double* Y = g_.y.data(); const double* Z = g_.z.data();
  const double* VX = g_.vx.data(); const double* VY = g_.vy.data(); const double* VZ = g_.vz.data();
  const double* WX = g_.wx.data(); const double* WY = g_.wy.data(); const double* WZ = g_.wz.data();
  const double* R = g_.r.data();
  const bool extra = t < 0;  // the extra pairs of woken grains, into xb (extra_forces)
  const std::int32_t* start = w.nb_start.data();
  const std::int32_t* NI = w.nb_i.data();
  const std::int32_t* NJ = extra ? w.ex_j.data() : w.nb_j.data();
  const std::int8_t* SH = extra ? w.ex_shift.data() : w.nb_shift.data();
  double* b = extra ? w.xb.data() : w.buf[t].data();
  if (!extra)
    for (int c = 0; c < 6; ++c) std::fill(b + c * n + w.ranges[t], b + c * n + w.written_hi[t], 0.0);
  double* bfx = b; double* bfy = b + n; double* bfz = b + 2 * n;
  double* btx = b + 3 * n; double* bty = b + 4 * n; double* btz = b + 5 * n;
  double dmax = 0.0;
  // One grain's entries [qa, qb), one pair at a time (the reference loop; also the tiled loop's
  // path for a grain with more entries than a tile holds, as a large grain among small ones may
  // have, and the extra pairs' loop).
  auto scalar_grain = [&](std::int32_t i, std::int32_t qa, std::int32_t qb) {
    const double xi = X[i], yi = Y[i], zi = Z[i], ri = R[i];
    const double vxi = VX[i], vyi = VY[i], vzi = VZ[i];
    const double wxi = WX[i], wyi = WY[i], wzi = WZ[i];
    double fxi = 0, fyi = 0, fzi = 0, txi = 0, tyi = 0, tzi = 0;
    for (std::int32_t q = qa; q < qb; ++q) {
      const std::int32_t j = NJ[q];
      const double dx = X[j] - xi, dy = Y[j] + SH[q] * ly - yi, dz = Z[j] - zi;
      const double rs = ri + R[j];
      const double d2 = dx * dx + dy * dy + dz * dz;
      if (d2 >= rs * rs) {
        if constexpr (kHistory) if (adv) HX[q] = HY[q] = HZ[q] = 0.0;  // out of contact: the spring is gone
        continue;
      }
      const double d = std::sqrt(d2);
      const double delta = rs - d;
      const double inv = 1.0 / d;
      const double nx = dx * inv, ny = dy * inv, nz = dz * inv;  // from i to j
      // Relative velocity of i's surface w.r.t. j's at the contact: v_i - v_j + (r_i w_i + r_j w_j) x n.
      const double ax = ri * wxi + R[j] * WX[j], ay = ri * wyi + R[j] * WY[j], az = ri * wzi + R[j] * WZ[j];
      const double ux = vxi - VX[j] + (ay * nz - az * ny);
      const double uy = vyi - VY[j] + (az * nx - ax * nz);
      const double uz = vzi - VZ[j] + (ax * ny - ay * nx);
      const double ddot = ux * nx + uy * ny + uz * nz;  // overlap rate
      const double s = std::sqrt(delta) * sa + sb;
      const double kij = kMaterial ? kE * std::sqrt(ri * R[j] / rs) : k;
      double fn = (kij * delta + gn * ddot) * s;
      fn = fn > 0.0 ? fn : 0.0;
      const double tx_ = ux - ddot * nx, ty_ = uy - ddot * ny, tz_ = uz - ddot * nz;
      double ftx, fty, ftz;  // tangential force on i
      if constexpr (kHistory) {
        double hx = HX[q], hy = HY[q], hz = HZ[q];
        history_spring(hx, hy, hz, nx, ny, nz, tx_, ty_, tz_, ktr * kij * s, gn * s, mu * fn, dt, ftx, fty, ftz);
        if (adv) {
          HX[q] = hx; HY[q] = hy; HZ[q] = hz;
        }
      } else {
        const double vt = std::sqrt(tx_ * tx_ + ty_ * ty_ + tz_ * tz_);
        const double c = mu * fn / (vt > vreg ? vt : vreg);
        ftx = -c * tx_; fty = -c * ty_; ftz = -c * tz_;
      }
      const double Fx = -fn * nx + ftx, Fy = -fn * ny + fty, Fz = -fn * nz + ftz;
      fxi += Fx; fyi += Fy; fzi += Fz;
      bfx[j] -= Fx; bfy[j] -= Fy; bfz[j] -= Fz;
      // Torque n x F_t, times r_i on i and r_j on j.
      const double cx = ny * ftz - nz * fty, cy = nz * ftx - nx * ftz, cz = nx * fty - ny * ftx;
      txi += ri * cx; tyi += ri * cy; tzi += ri * cz;
      btx[j] += R[j] * cx; bty[j] += R[j] * cy; btz[j] += R[j] * cz;
      if constexpr (kRolling) {
        const double rstar = ri * R[j] / rs, fe = kij * delta * s;
        const double ox = wxi - WX[j], oy = wyi - WY[j], oz = wzi - WZ[j];
        const double on = ox * nx + oy * ny + oz * nz;
        const double wtx = ox - on * nx, wty = oy - on * ny, wtz = oz - on * nz;
        const double wt = std::sqrt(wtx * wtx + wty * wty + wtz * wtz) * rstar;  // the rolling speed
        const double c = mr * rstar * rstar * fe / (wt > vreg ? wt : vreg);
        txi -= c * wtx; tyi -= c * wty; tzi -= c * wtz;
        btx[j] += c * wtx; bty[j] += c * wty; btz[j] += c * wtz;
      }
      dmax = delta > dmax ? delta : dmax;
    }
    bfx[i] += fxi; bfy[i] += fyi; bfz[i] += fzi;
    btx[i] += txi; bty[i] += tyi; btz[i] += tzi;
  };
  if (extra) {
    for (std::size_t s = 0; s < w.seg_i.size(); ++s) scalar_grain(w.seg_i[s], w.seg_start[s], w.seg_start[s + 1]);
    w.extra_max_overlap = dmax;
    return;
  }
  const std::int32_t r0 = w.ranges[t], r1 = w.ranges[t + 1];
  if (reference) {
    for (std::int32_t i = r0; i < r1; ++i) scalar_grain(i, start[i], start[i + 1]);
    w.thread_max_overlap[t] = dmax;
    return;
  }
  Impl::Tile& tile = w.tiles[t];
  // Pass 1 of a run of entries [qa, qb): the entries whose grains touch, packed in list order
  // into the tile (i, j, entry, separation and its square, both radii, i's velocity and spin);
  // returns their count. A third of a dense bed's entries are within the skin but not in
  // contact: the law's arithmetic skips them. Lanes past qb (the list's padding or the next
  // grains' entries) are masked: they read no grain and are never packed.
  auto touching_entries = [&](std::int32_t qa, std::int32_t qb, Impl::Tile& tl) __attribute__((always_inline)) -> std::int32_t {
    std::int32_t m = 0;
#if defined(__AVX512F__) && defined(__AVX512VL__) && defined(__AVX512DQ__)
    const __m512d vly = _mm512_set1_pd(ly);
    const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    const std::int32_t nn = static_cast<std::int32_t>(n);
    // (masked, from zeros: GCC 12 warns of the unmasked form's undefined source)
    auto gather = [](__mmask8 km, __m256i idx, const double* base) __attribute__((always_inline)) {
      return _mm512_mask_i32gather_pd(_mm512_setzero_pd(), km, idx, base, 8);
    };
    auto store = [](double* to, __mmask8 km, __m512d v) __attribute__((always_inline)) {
      _mm512_storeu_pd(to, _mm512_maskz_compress_pd(km, v));
    };
    for (std::int32_t q = qa; q < qb; q += Impl::kLanes) {
      const std::int32_t nlive = std::min(Impl::kLanes, qb - q);
      const __mmask8 live = __mmask8((1u << nlive) - 1u);
      const __m256i vi = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(NI + q));
      const __m256i vj = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(NJ + q));
      // The i of a vector's entries are a few consecutive grains (the list is grouped by i): two
      // aligned-free loads and a permute read them, instead of a gather, when they span fewer
      // than 16 grains (masked past the last grain); else a gather.
      const std::int32_t i0 = NI[q], span = NI[q + nlive - 1] - i0;
      const __m512i rel = _mm512_maskz_cvtepi32_epi64(0xFF, _mm256_sub_epi32(vi, _mm256_set1_epi32(i0)));
      const __mmask8 lo_k = nn - i0 >= 8 ? __mmask8(0xFF) : __mmask8((1u << (nn - i0)) - 1u);
      const __mmask8 hi_k = nn - i0 >= 16 ? __mmask8(0xFF) : nn - i0 <= 8 ? __mmask8(0) : __mmask8((1u << (nn - i0 - 8)) - 1u);
      const bool near = span < 16;
      auto at_i = [&](const double* A) __attribute__((always_inline)) {
        return near ? _mm512_permutex2var_pd(_mm512_maskz_loadu_pd(lo_k, A + i0), rel, _mm512_maskz_loadu_pd(hi_k, A + i0 + 8))
                    : gather(live, vi, A);
      };
      const __m512d sh = _mm512_cvtepi64_pd(_mm512_maskz_cvtepi8_epi64(0xFF, _mm_loadl_epi64(reinterpret_cast<const __m128i*>(SH + q))));
      const __m512d dx = _mm512_sub_pd(gather(live, vj, X), at_i(X));
      const __m512d dy = _mm512_sub_pd(_mm512_add_pd(gather(live, vj, Y), _mm512_mul_pd(sh, vly)), at_i(Y));
      const __m512d dz = _mm512_sub_pd(gather(live, vj, Z), at_i(Z));
      const __m512d ri = at_i(R), rj = gather(live, vj, R);
      const __m512d rs = _mm512_add_pd(ri, rj);
      const __m512d d2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
      const __mmask8 touch = _mm512_mask_cmp_pd_mask(live, d2, _mm512_mul_pd(rs, rs), _CMP_LT_OQ);
      if (touch == 0) continue;
      store(tl.gx + m, touch, dx); store(tl.gy + m, touch, dy); store(tl.gz + m, touch, dz); store(tl.g2 + m, touch, d2);
      store(tl.ri + m, touch, ri); store(tl.rj + m, touch, rj);
      store(tl.vx + m, touch, at_i(VX)); store(tl.vy + m, touch, at_i(VY)); store(tl.vz + m, touch, at_i(VZ));
      store(tl.wx + m, touch, at_i(WX)); store(tl.wy + m, touch, at_i(WY)); store(tl.wz + m, touch, at_i(WZ));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(tl.ci + m), _mm256_maskz_compress_epi32(touch, vi));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(tl.cj + m), _mm256_maskz_compress_epi32(touch, vj));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(tl.cq + m),
                          _mm256_maskz_compress_epi32(touch, _mm256_add_epi32(_mm256_set1_epi32(q), lane)));
      m += static_cast<std::int32_t>(__builtin_popcount(touch));
    }
#else
    for (std::int32_t q = qa; q < qb; ++q) {  // branch-free: every entry is written, kept if it touches
      const std::int32_t i = NI[q], j = NJ[q];
      const double dx = X[j] - X[i], dy = (Y[j] + SH[q] * ly) - Y[i], dz = Z[j] - Z[i];
      const double rs = R[i] + R[j], d2 = (dx * dx + dy * dy) + dz * dz;
      tl.ci[m] = i; tl.cj[m] = j; tl.cq[m] = q;
      tl.gx[m] = dx; tl.gy[m] = dy; tl.gz[m] = dz; tl.g2[m] = d2;
      tl.ri[m] = R[i]; tl.rj[m] = R[j];
      tl.vx[m] = VX[i]; tl.vy[m] = VY[i]; tl.vz[m] = VZ[i];
      tl.wx[m] = WX[i]; tl.wy[m] = WY[i]; tl.wz[m] = WZ[i];
      m += d2 < rs * rs ? 1 : 0;
    }
#endif
    return m;
  };
  double* TFX = tile.fx; double* TFY = tile.fy; double* TFZ = tile.fz;
  double* TCX = tile.cx; double* TCY = tile.cy; double* TCZ = tile.cz;
  double* TJX = tile.jx; double* TJY = tile.jy; double* TJZ = tile.jz;
  double* TH[3] = {tile.hx, tile.hy, tile.hz};
  double* TMX = tile.mx; double* TMY = tile.my; double* TMZ = tile.mz;
  std::int32_t* CI = tile.ci; std::int32_t* CJ = tile.cj; std::int32_t* CQ = tile.cq;
  double* GX = tile.gx; double* GY = tile.gy; double* GZ = tile.gz; double* G2 = tile.g2;
  for (std::int32_t ia = r0; ia < r1;) {
    if (start[ia + 1] - start[ia] > Impl::kTile) {  // more entries than a tile: one at a time
      scalar_grain(ia, start[ia], start[ia + 1]);
      ++ia;
      continue;
    }
    // The run [ia, ib) of grains whose entries fit in a tile.
    const std::int32_t qa = start[ia];
    std::int32_t ib = ia + 1;
    while (ib < r1 && start[ib + 1] - qa <= Impl::kTile) ++ib;
    const std::int32_t qb = start[ib];
    // Pass 1: the entries in contact, in list order, with their separation (touching_entries).
    const std::int32_t m = touching_entries(qa, qb, tile);
    // Whole vectors only: the lanes past m are padded with a harmless entry (computed, ignored).
    const std::int32_t me = (m + Impl::kLanes - 1) / Impl::kLanes * Impl::kLanes;
    for (std::int32_t u = m; u < me; ++u) {
      CI[u] = CI[0]; CJ[u] = CJ[0]; CQ[u] = qa;
      GX[u] = 1.0; GY[u] = 0.0; GZ[u] = 0.0; G2[u] = 1.0;
      tile.ri[u] = tile.rj[u] = 0.25; tile.vx[u] = tile.vy[u] = tile.vz[u] = tile.wx[u] = tile.wy[u] = tile.wz[u] = 0.0;
    }
    // Pass 2: the law on the touching entries, vectorised; entry u's force on i and n x F_t.
#pragma omp simd reduction(max : dmax)
    for (std::int32_t u = 0; u < me; ++u) {
      const std::int32_t j = CJ[u];
      const double ri = tile.ri[u], rj = tile.rj[u];
      const double dx = GX[u], dy = GY[u], dz = GZ[u];
      const double rs = ri + rj;
      const double d = std::sqrt(G2[u]);
      const double delta = rs - d;
      const double inv = 1.0 / d;
      const double nx = dx * inv, ny = dy * inv, nz = dz * inv;
      const double ax = ri * tile.wx[u] + rj * WX[j], ay = ri * tile.wy[u] + rj * WY[j], az = ri * tile.wz[u] + rj * WZ[j];
      const double ux = tile.vx[u] - VX[j] + (ay * nz - az * ny);
      const double uy = tile.vy[u] - VY[j] + (az * nx - ax * nz);
      const double uz = tile.vz[u] - VZ[j] + (ax * ny - ay * nx);
      const double ddot = ux * nx + uy * ny + uz * nz;
      const double s = std::sqrt(delta > 0.0 ? delta : 0.0) * sa + sb;
      const double kij = kMaterial ? kE * std::sqrt(ri * rj / rs) : k;
      double fn = (kij * delta + gn * ddot) * s;
      fn = fn > 0.0 ? fn : 0.0;
      const double tx_ = ux - ddot * nx, ty_ = uy - ddot * ny, tz_ = uz - ddot * nz;
      double ftx, fty, ftz;
      if constexpr (kHistory) {
        const std::int32_t qh = CQ[u];
        double hx = HX[qh], hy = HY[qh], hz = HZ[qh];
        history_spring(hx, hy, hz, nx, ny, nz, tx_, ty_, tz_, ktr * kij * s, gn * s, mu * fn, dt, ftx, fty, ftz);
        TH[0][u] = hx; TH[1][u] = hy; TH[2][u] = hz;
      } else {
        const double vt = std::sqrt(tx_ * tx_ + ty_ * ty_ + tz_ * tz_);
        const double c = mu * fn / (vt > vreg ? vt : vreg);
        ftx = -c * tx_; fty = -c * ty_; ftz = -c * tz_;
      }
      TFX[u] = -fn * nx + ftx; TFY[u] = -fn * ny + fty; TFZ[u] = -fn * nz + ftz;
      const double cx = ny * ftz - nz * fty, cy = nz * ftx - nx * ftz, cz = nx * fty - ny * ftx;
      TCX[u] = cx; TCY[u] = cy; TCZ[u] = cz;
      TJX[u] = rj * cx; TJY[u] = rj * cy; TJZ[u] = rj * cz;
      if constexpr (kRolling) {
        const double rstar = ri * rj / rs, fe = kij * delta * s;
        const double ox = tile.wx[u] - WX[j], oy = tile.wy[u] - WY[j], oz = tile.wz[u] - WZ[j];
        const double on = ox * nx + oy * ny + oz * nz;
        const double wtx = ox - on * nx, wty = oy - on * ny, wtz = oz - on * nz;
        const double wt = std::sqrt(wtx * wtx + wty * wty + wtz * wtz) * rstar;
        const double c = mr * rstar * rstar * fe / (wt > vreg ? wt : vreg);
        TMX[u] = -c * wtx; TMY[u] = -c * wty; TMZ[u] = -c * wtz;
      }
      const double dl = u < m ? delta : 0.0;
      dmax = dl > dmax ? dl : dmax;
    }
    // Pass 3: add them to i (in registers) and j, in list order (an entry not in contact adds
    // nothing, so skipping it changes no sum). The history law's springs of the entries out of
    // contact are gone.
    if constexpr (kHistory) {
      if (adv) {
        for (std::int32_t q = qa; q < qb; ++q) HX[q] = HY[q] = HZ[q] = 0.0;
        for (std::int32_t u = 0; u < m; ++u) {
          const std::int32_t q = CQ[u];
          HX[q] = TH[0][u]; HY[q] = TH[1][u]; HZ[q] = TH[2][u];
        }
      }
    }
    std::int32_t u = 0;
    for (std::int32_t i = ia; i < ib && u < m; ++i) {
      if (CI[u] != i) continue;
      const double ri = R[i];
      double fxi = 0, fyi = 0, fzi = 0, txi = 0, tyi = 0, tzi = 0;
      for (; u < m && CI[u] == i; ++u) {
        const std::int32_t j = CJ[u];
        const double Fx = TFX[u], Fy = TFY[u], Fz = TFZ[u];
        fxi += Fx; fyi += Fy; fzi += Fz;
        bfx[j] -= Fx; bfy[j] -= Fy; bfz[j] -= Fz;
        txi += ri * TCX[u]; tyi += ri * TCY[u]; tzi += ri * TCZ[u];
        btx[j] += TJX[u]; bty[j] += TJY[u]; btz[j] += TJZ[u];
        if constexpr (kRolling) {
          txi += TMX[u]; tyi += TMY[u]; tzi += TMZ[u];
          btx[j] -= TMX[u]; bty[j] -= TMY[u]; btz[j] -= TMZ[u];
        }
      }
      bfx[i] += fxi; bfy[i] += fyi; bfz[i] += fzi;
      btx[i] += txi; bty[i] += tyi; btz[i] += tzi;
    }
    ia = ib;
  }
  w.thread_max_overlap[t] = dmax;
}

void World::compute_forces(bool reference, Kick kick) {
  Impl& w = *impl_;
  const std::size_t n = g_.size();
  const double* X = g_.x.data(); const double* Z = g_.z.data();
  const double* VX = g_.vx.data(); const double* VY = g_.vy.data(); const double* VZ = g_.vz.data();
  const double* WX = g_.wx.data(); const double* WY = g_.wy.data(); const double* WZ = g_.wz.data();
  const double* R = g_.r.data();
  const double vreg = law_.slip_speed;
  // The history springs advance by a step of slip only in a step's own evaluation; the one that
  // (re)starts a run after a build and forces_now() read them without storing.
  w.advance_springs = kick != Kick::kNone;
  w.for_threads([&](int t) { pair_forces(t, reference); });
  double dmax = 0.0;
  for (int t = 0; t < w.nthreads; ++t) dmax = std::max(dmax, w.thread_max_overlap[t]);
  const bool sleeping = sleep_.on() && w.aw.size() == n;
  if (sleeping) extra_forces(dmax);
  double dbody = 0.0;  // the intruder's largest overlap, apart from the pairs' and the walls' (the check's message)

  // The intruder (serial: a few hundred candidates), into the buffer of the thread whose
  // range holds the grain (candidates are in increasing order).
  load_ = IntruderLoad{};
  contacts_.clear();
  mesh_contacts_.clear();
  if (intruder_) {
    const Intruder& in = *intruder_;
    const double mui = law_.mu_pi, ktr = law_.tangent_factor() * law_.tangential_ratio;
    const bool convex = in.convex();
    const bool plate = in.leading_normal.squaredNorm() != 0.0;
    OutlineContact oc[kMaxGrainContacts];
    int owner = 0;
    for (const std::int32_t i : w.candidates) {
      while (i >= w.ranges[owner + 1]) ++owner;
      double* b = w.buf[owner].data();
      double* bfx = b; double* bfy = b + n; double* bfz = b + 2 * n;
      double* btx = b + 3 * n; double* bty = b + 4 * n; double* btz = b + 5 * n;
      const Eigen::Vector2d p = in.to_body(Eigen::Vector2d(X[i], Z[i]));
      const double ri = R[i];
      int nc;
      if (convex) {  // one contact, at the closest point (intruder.hpp)
        Eigen::Vector2d n2;
        const double d = in.distance(p, n2);
        if (d >= ri) continue;
        oc[0] = {p - d * n2, n2, d};
        nc = 1;
      } else {
        nc = in.contacts(p, ri, oc);
      }
      for (int c = 0; c < nc; ++c) {
        const double delta = ri - oc[c].distance;
        dbody = std::max(dbody, delta);
        const Eigen::Vector2d nw = in.to_world_dir(oc[c].normal);  // from the surface to the grain centre
        const Eigen::Vector2d arm = in.to_world_dir(oc[c].point);   // contact point from the body origin
        const double nx = nw.x(), nz = nw.y();
        // Grain surface velocity at the contact minus the intruder's there (V + w x arm):
        // v - V + w_g x (-r n) - w x arm.
        const double vix = in.velocity.x() + in.omega * arm.y(), viz = in.velocity.y() - in.omega * arm.x();
        const double ux = VX[i] - vix - ri * (WY[i] * nz);
        const double uy = VY[i] - ri * (WZ[i] * nx - WX[i] * nz);
        const double uz = VZ[i] - viz + ri * (WY[i] * nx);
        const double un = ux * nx + uz * nz;
        const double fn = normal_force(w.kwall[i], law_.gn, delta, -un, law_.hooke);
        const double tx_ = ux - un * nx, ty_ = uy, tz_ = uz - un * nz;
        double ftx, fty, ftz;  // the tangential force on the grain
        if (law_.history) {
          const double sd = law_.overlap_factor(delta);
          const Eigen::Vector3d ft = body_spring(g_.id[i], nx, 0.0, nz, tx_, ty_, tz_, ktr * w.kwall[i] * sd,
                                                 law_.gn * sd, mui * fn);
          ftx = ft.x(); fty = ft.y(); ftz = ft.z();
        } else {
          const double vt = std::sqrt(tx_ * tx_ + ty_ * ty_ + tz_ * tz_);
          const double cf = mui * fn / std::max(vt, vreg);
          ftx = -cf * tx_; fty = -cf * ty_; ftz = -cf * tz_;
        }
        const double Fx = fn * nx + ftx, Fy = fty, Fz = fn * nz + ftz;  // on the grain
        bfx[i] += Fx; bfy[i] += Fy; bfz[i] += Fz;
        // Torque on the grain: (-r n) x F_t.
        btx[i] += -ri * (0.0 * ftz - nz * fty);
        bty[i] += -ri * (nz * ftx - nx * ftz);
        btz[i] += -ri * (nx * fty - 0.0 * ftx);
        if (law_.mu_roll > 0.0) {  // rolling resistance: a torque on the grain, its opposite on the body
          const Eigen::Vector3d m = rolling_on_body(law_.mu_roll, vreg, ri, w.kwall[i] * delta * law_.overlap_factor(delta),
                                                    {WX[i], WY[i] - in.omega, WZ[i]}, {nx, 0.0, nz});
          btx[i] += m.x(); bty[i] += m.y(); btz[i] += m.z();
          load_.torque -= m.y();
        }
        // On the intruder: minus that, and its moment about the body origin.
        const Eigen::Vector2d f(-Fx, -Fz);
        if (!plate) {
          load_.lead += f;
        } else {
          const double cn = oc[c].normal.dot(in.leading_normal);
          (cn > 1.0 - 1e-9 ? load_.lead : cn < -1.0 + 1e-9 ? load_.trail : load_.edge) += f;
        }
        load_.torque += arm.y() * f.x() - arm.x() * f.y();
        load_.force3 -= Eigen::Vector3d(Fx, Fy, Fz);
        if (record_) contacts_.push_back({arm, nw, f});
      }
    }
    load_.torque3 = Eigen::Vector3d(0.0, load_.torque, 0.0);
  }
  if (mesh_) mesh_forces(dbody);
  if (law_.history && (intruder_ || mesh_)) advance_body_springs();

  // One pass over the grains: reduce the buffers, add walls (frictionless: normal force only)
  // and gravity; then, as `kick` asks, the step's closing half kick
  //   v = v_half + (dt/2) a_new = v_pred + (dt/2) (a_new - a_old)
  // and the next step's opening half kick and drift (open_step). Vectorised: the buffers of
  // threads 1.. are first added into thread 0's, and the walls are branch-free.
  w.fx.resize(n); w.fy.resize(n); w.fz.resize(n); w.tx.resize(n); w.ty.resize(n); w.tz.resize(n);
  const int T = w.nthreads;
  w.for_threads([&](int t) {
    const std::size_t i0 = w.ranges[t], i1 = w.ranges[t + 1];
    const bool wy = !box_.periodic_y;
    auto run = [&](auto k) {
      constexpr Kick K = decltype(k)::value;
      if (wy) sleeping ? finish_pass<K, true, true>(t, i0, i1) : finish_pass<K, true, false>(t, i0, i1);
      else sleeping ? finish_pass<K, false, true>(t, i0, i1) : finish_pass<K, false, false>(t, i0, i1);
    };
    switch (kick) {
      case Kick::kNone: run(std::integral_constant<Kick, Kick::kNone>{}); break;
      case Kick::kClose: run(std::integral_constant<Kick, Kick::kClose>{}); break;
      case Kick::kCloseAndOpen: run(std::integral_constant<Kick, Kick::kCloseAndOpen>{}); break;
    }
  });
  wall_force_ = Eigen::Vector3d::Zero();
  double dwall = 0.0;
  for (int t = 0; t < T; ++t) {
    dwall = std::max(dwall, w.thread_max_overlap[t]);
    wall_force_ += Eigen::Vector3d(w.thread_wall_fx[t], w.thread_wall_fy[t], w.thread_wall_fz[t]);
  }
  overlap_at_ = dbody > dmax && dbody >= dwall ? "between a grain and the intruder"
                : dwall > dmax                 ? "between a grain and a wall"
                                               : "between two grains";
  max_overlap_ = std::max({dmax, dbody, dwall}) / spec_.d_small;
  if (sleeping) {
    long woke = 0;
    for (int t = 0; t < T; ++t) woke += w.thread_wakes[t];
    if (woke > 0) wake_grains();
  }
}

// The mesh intruder's contacts (serial, like the section's): the same law in 3D, each contact
// at the surface point the resolution gives (mesh_intruder.hpp), into the buffer of the thread
// whose range holds the grain.
void World::mesh_forces(double& dmax) {
  Impl& w = *impl_;
  const std::size_t n = g_.size();
  const MeshIntruder& in = *mesh_;
  const double mui = law_.mu_pi, vreg = law_.slip_speed, ktr = law_.tangent_factor() * law_.tangential_ratio;
  MeshContact mc[kMaxGrainContacts];
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
  int owner = 0;
  for (const std::int32_t i : w.candidates) {
    while (i >= w.ranges[owner + 1]) ++owner;
    double* b = w.buf[owner].data();
    const Eigen::Vector3d pw(g_.x[i], g_.y[i], g_.z[i]);
    const double ri = g_.r[i];
    const int nc = in.contacts(in.to_body(pw), ri, mc);
    for (int c = 0; c < nc; ++c) {
      const double delta = ri - mc[c].distance;
      dmax = std::max(dmax, delta);
      const Eigen::Vector3d nw = in.to_world_dir(mc[c].normal);  // from the surface to the grain centre
      const Eigen::Vector3d arm = in.to_world_dir(mc[c].point);  // contact point from the body origin
      const Eigen::Vector3d vg(g_.vx[i], g_.vy[i], g_.vz[i]), wg(g_.wx[i], g_.wy[i], g_.wz[i]);
      // Grain surface velocity at the contact minus the body's there.
      const Eigen::Vector3d u = vg + wg.cross(-ri * nw) - (in.velocity + in.omega.cross(arm));
      const double un = u.dot(nw);
      const double fn = normal_force(w.kwall[i], law_.gn, delta, -un, law_.hooke);
      const Eigen::Vector3d ut = u - un * nw;
      Eigen::Vector3d ft;
      if (law_.history) {
        const double sd = law_.overlap_factor(delta);
        ft = body_spring(g_.id[i], nw.x(), nw.y(), nw.z(), ut.x(), ut.y(), ut.z(), ktr * w.kwall[i] * sd, law_.gn * sd,
                         mui * fn);
      } else {
        ft = -(mui * fn / std::max(ut.norm(), vreg)) * ut;
      }
      const Eigen::Vector3d f = fn * nw + ft;  // on the grain
      Eigen::Vector3d tg = (-ri * nw).cross(ft);
      if (law_.mu_roll > 0.0) {  // rolling resistance: a torque on the grain, its opposite on the body
        const Eigen::Vector3d m = rolling_on_body(law_.mu_roll, vreg, ri, w.kwall[i] * delta * law_.overlap_factor(delta),
                                                  wg - in.omega, nw);
        tg += m;
        torque -= m;
      }
      b[i] += f.x(); b[n + i] += f.y(); b[2 * n + i] += f.z();
      b[3 * n + i] += tg.x(); b[4 * n + i] += tg.y(); b[5 * n + i] += tg.z();
      force -= f;
      torque -= arm.cross(f);
      if (record_) mesh_contacts_.push_back({arm, nw, -f});
    }
  }
  load_.force3 = force;
  load_.torque3 = torque;
  load_.lead = Eigen::Vector2d(force.x(), force.z());
  load_.torque = torque.y();
}

void World::check_outside_intruder() const {
  if (mesh_) {
    for (const std::int32_t i : impl_->candidates) {
      if (!mesh_->inside_near_surface(mesh_->to_body(Eigen::Vector3d(g_.x[i], g_.y[i], g_.z[i])), g_.r[i])) continue;
      std::ostringstream s;
      s << "DEM check failed at step " << steps_ << " (t = " << time_ << " s): grain " << g_.id[i] << " at (" << g_.x[i]
        << ", " << g_.y[i] << ", " << g_.z[i] << ") m has its centre inside the intruder '" << mesh_->name()
        << "'. A contact that deep means the time step is too long for the intruder's speed or a part of the mesh "
           "is thinner than a grain radius can resolve: raise dt_safety or impact_speed, or thicken the body.";
      throw SimulationError(s.str());
    }
    return;
  }
  const Intruder& in = *intruder_;
  for (const std::int32_t i : impl_->candidates) {
    if (!in.contains(in.to_body(Eigen::Vector2d(g_.x[i], g_.z[i])))) continue;
    std::ostringstream s;
    s << "DEM check failed at step " << steps_ << " (t = " << time_ << " s): grain " << g_.id[i] << " at (" << g_.x[i]
      << ", " << g_.z[i] << ") m has its centre inside the intruder '" << in.name()
      << "'. A contact that deep means the time step is too long for the intruder's speed or the "
         "outline is thinner than a grain radius can resolve: raise dt_safety or impact_speed, or thicken the body.";
    throw SimulationError(s.str());
  }
}

void World::check_state() const {
  if (max_overlap_ > num_.max_overlap) {
    std::ostringstream s;
    s << "DEM check failed at step " << steps_ << " (t = " << time_ << " s): the largest overlap is "
      << pct(max_overlap_) << " of the small diameter, " << overlap_at_ << ", above the bound " << pct(num_.max_overlap)
      << " (numerics max_overlap). The contacts are too soft for this load or the grains collide "
         "too fast for the time step: raise k, lower the intruder speed, or raise impact_speed / dt_safety; "
         "a medium meant to be this soft needs a larger bound (max_overlap; --max-overlap on the command line).";
    throw SimulationError(s.str());
  }
}

namespace {
// One grain's opening half kick and drift (open_pass, and finish_pass for the next step): with
// him = (dt/2)/m and hii = (dt/2)/I, x += dt (v + him f), v += 2 him f, w += 2 hii T; adds the
// squared displacement since the build (x0) to the largest and the new state to the finiteness sum.
inline __attribute__((always_inline)) void open_grain(double& x, double& y, double& z, double& vx, double& vy,
                                                      double& vz, double& wx, double& wy, double& wz, double fx,
                                                      double fy, double fz, double tx, double ty, double tz,
                                                      double him, double hii, double dt, double x0, double y0,
                                                      double z0, double& dmax2, double& sum) {
  const double ax = fx * him, ay = fy * him, az = fz * him;
  x += dt * (vx + ax); y += dt * (vy + ay); z += dt * (vz + az);
  vx += 2 * ax; vy += 2 * ay; vz += 2 * az;
  wx += 2 * tx * hii; wy += 2 * ty * hii; wz += 2 * tz * hii;
  const double ex = x - x0, ey = y - y0, ez = z - z0;
  const double d2 = ex * ex + ey * ey + ez * ez;
  dmax2 = d2 > dmax2 ? d2 : dmax2;
  sum += x + z + vx + vy + vz + wx + wy + wz;
}
}  // namespace

template <World::Kick kick, bool walls_y, bool sleeping>
void World::finish_pass(int t, std::size_t i0, std::size_t i1) {
  Impl& w = *impl_;
  const std::size_t n = g_.size();
  // This thread's buffer, plus what the threads before it wrote into its range.
  double* b = w.buf[t].data();
  for (int u = 0; u < t; ++u) {
    const double* bu = w.buf[u].data();
    const std::size_t hi = std::min<std::size_t>(i1, w.written_hi[u]);
    for (int c = 0; c < 6; ++c)
#pragma omp simd
      for (std::size_t i = i0; i < hi; ++i) b[c * n + i] += bu[c * n + i];
  }
  const double* bfx = b; const double* bfy = b + n; const double* bfz = b + 2 * n;
  const double* btx = b + 3 * n; const double* bty = b + 4 * n; const double* btz = b + 5 * n;
  double* X = g_.x.data(); double* Y = g_.y.data(); double* Z = g_.z.data();
  double* VX = g_.vx.data(); double* VY = g_.vy.data(); double* VZ = g_.vz.data();
  double* WX = g_.wx.data(); double* WY = g_.wy.data(); double* WZ = g_.wz.data();
  const double* R = g_.r.data(); const double* M = g_.m.data();
  const double* IM = w.inv_m.data(); const double* II = w.inv_i.data();
  const double* X0 = w.x0.data(); const double* Y0 = w.y0.data(); const double* Z0 = w.z0.data();
  double* FX = w.fx.data(); double* FY = w.fy.data(); double* FZ = w.fz.data();
  double* TX = w.tx.data(); double* TY = w.ty.data(); double* TZ = w.tz.data();
  const double* FXo = w.fx_old.data(); const double* FYo = w.fy_old.data(); const double* FZo = w.fz_old.data();
  const double* TXo = w.tx_old.data(); const double* TYo = w.ty_old.data(); const double* TZo = w.tz_old.data();
  const double g = gravity_, lx = box_.lx, ly = box_.ly, gn = law_.gn;
  const double sa = law_.hooke ? 0.0 : 1.0, sb = 1.0 - sa;  // delta^{1/2} or 1 (pair_forces_law)
  const double* KW = w.kwall.data();
  const bool has_ceiling = std::isfinite(ceiling_);
  const double ceil = has_ceiling ? ceiling_ : std::numeric_limits<double>::max();
  const double dt = dt_, h = 0.5 * dt_;
  // Sleeping grains: the frozen forces and the extra pairs (xb), the mask, the wake threshold.
  const double* XB = sleeping ? w.xb.data() : nullptr;
  double* AW = sleeping ? w.aw.data() : nullptr;
  double* F0X = w.f0x.data(); double* F0Y = w.f0y.data(); double* F0Z = w.f0z.data();
  double* T0X = w.t0x.data(); double* T0Y = w.t0y.data(); double* T0Z = w.t0z.data();
  const double wake_f = sleep_.force * std::abs(g);
  long wakes = 0;
  double dmax_wall = 0.0, dmax2 = 0.0, sum = 0.0, wall_x = 0.0, wall_y = 0.0, wall_z = 0.0;
#pragma omp simd reduction(max : dmax_wall, dmax2) reduction(+ : sum, wall_x, wall_y, wall_z, wakes)
  for (std::size_t i = i0; i < i1; ++i) {
    const double x = X[i], z = Z[i], r = R[i];
    // The law's normal force on the wall overlaps (positive) at their overlap rates.
    const double dl0 = r - x, dl1 = x + r - lx, dl2 = r - z, dl3 = z + r - ceil;
    const double s0 = std::sqrt(dl0 > 0.0 ? dl0 : 0.0) * sa + sb, s1 = std::sqrt(dl1 > 0.0 ? dl1 : 0.0) * sa + sb;
    const double s2 = std::sqrt(dl2 > 0.0 ? dl2 : 0.0) * sa + sb, s3 = std::sqrt(dl3 > 0.0 ? dl3 : 0.0) * sa + sb;
    const double k = KW[i];  // the law's k, or the grain's material stiffness on a wall
    const double f0 = k * dl0 * s0 - gn * VX[i] * s0, f1 = k * dl1 * s1 + gn * VX[i] * s1;
    const double f2 = k * dl2 * s2 - gn * VZ[i] * s2, f3 = k * dl3 * s3 + gn * VZ[i] * s3;
    const double wx_ = (dl0 > 0.0 && f0 > 0.0 ? f0 : 0.0) - (dl1 > 0.0 && f1 > 0.0 ? f1 : 0.0);
    const double wz_ = (dl2 > 0.0 && f2 > 0.0 ? f2 : 0.0) - (dl3 > 0.0 && f3 > 0.0 ? f3 : 0.0);
    wall_x += wx_;
    wall_z += wz_;
    double fx = bfx[i] + wx_;
    double fz = bfz[i] + wz_ - M[i] * g;
    double fy = bfy[i];
    double dl = std::max(std::max(dl0, dl1), std::max(dl2, dl3));
    if constexpr (walls_y) {  // walls at y = 0 and y = ly (3D beds)
      const double y = Y[i], dl4 = r - y, dl5 = y + r - ly;
      const double s4 = std::sqrt(dl4 > 0.0 ? dl4 : 0.0) * sa + sb, s5 = std::sqrt(dl5 > 0.0 ? dl5 : 0.0) * sa + sb;
      const double f4 = k * dl4 * s4 - gn * VY[i] * s4, f5 = k * dl5 * s5 + gn * VY[i] * s5;
      const double wy_ = (dl4 > 0.0 && f4 > 0.0 ? f4 : 0.0) - (dl5 > 0.0 && f5 > 0.0 ? f5 : 0.0);
      wall_y += wy_;
      fy += wy_;
      dl = std::max(dl, std::max(dl4, dl5));
    }
    double tx = btx[i], ty = bty[i], tz = btz[i];
    dmax_wall = dl > dmax_wall ? dl : dmax_wall;
    // Sleeping: a ("a"wake) of 1 or 0; act: integrated from here on (awake, or woken now by
    // its net force or torque at the frozen state: SleepRule).
    double a = 1.0, act = 1.0;
    if constexpr (sleeping) {
      fx += XB[i]; fy += XB[n + i]; fz += XB[2 * n + i];
      tx += XB[3 * n + i]; ty += XB[4 * n + i]; tz += XB[5 * n + i];
      a = AW[i];
      // The change since the grain fell asleep (its first evaluation asleep sets the reference).
      const bool fresh = F0X[i] != F0X[i];  // NaN
      const double rx = fresh ? fx : F0X[i], ry = fresh ? fy : F0Y[i], rz = fresh ? fz : F0Z[i];
      const double qx = fresh ? tx : T0X[i], qy = fresh ? ty : T0Y[i], qz = fresh ? tz : T0Z[i];
      F0X[i] = rx; F0Y[i] = ry; F0Z[i] = rz; T0X[i] = qx; T0Y[i] = qy; T0Z[i] = qz;
      const double th = wake_f * M[i], th2 = th * th;
      const double ex = fx - rx, ey = fy - ry, ez = fz - rz, ux = tx - qx, uy = ty - qy, uz = tz - qz;
      const double ff = ex * ex + ey * ey + ez * ez, tt = ux * ux + uy * uy + uz * uz;
      const bool wake = a == 0.0 && (ff > th2 || tt > th2 * r * r);
      wakes += wake ? 1 : 0;
      act = a != 0.0 || wake ? 1.0 : 0.0;
      AW[i] = act;
    }
    FX[i] = fx; FY[i] = fy; FZ[i] = fz; TX[i] = tx; TY[i] = ty; TZ[i] = tz;
    if constexpr (kick != Kick::kNone) {
      const double him = h * IM[i], hii = h * II[i];
      // A sleeping grain's velocities are zero and stay so (the closing kick times a = 0).
      const double ma = sleeping ? a * him : him, mi = sleeping ? a * hii : hii;
      double vx = VX[i] + (fx - FXo[i]) * ma, vy = VY[i] + (fy - FYo[i]) * ma, vz = VZ[i] + (fz - FZo[i]) * ma;
      double wx = WX[i] + (tx - TXo[i]) * mi, wy = WY[i] + (ty - TYo[i]) * mi, wz = WZ[i] + (tz - TZo[i]) * mi;
      if constexpr (kick == Kick::kCloseAndOpen)  // the next step's opening half kick and drift
        open_grain(X[i], Y[i], Z[i], vx, vy, vz, wx, wy, wz, fx, fy, fz, tx, ty, tz, act * him, act * hii, act * dt,
                   X0[i], Y0[i], Z0[i], dmax2, sum);
      VX[i] = vx; VY[i] = vy; VZ[i] = vz; WX[i] = wx; WY[i] = wy; WZ[i] = wz;
    }
  }
  w.thread_max_overlap[t] = dmax_wall;
  w.thread_wall_fx[t] = wall_x;
  w.thread_wall_fy[t] = wall_y;
  w.thread_wall_fz[t] = wall_z;
  if constexpr (kick == Kick::kCloseAndOpen) {
    w.thread_max_disp[t] = dmax2;
    w.thread_sum[t] = sum;
  }
  w.thread_wakes[t] = wakes;
}

// The opening half kick and drift of a step, for the grains [i0, i1): x += dt (v + (dt/2)
// a_old), and the velocity predicted at the full step, v + dt a_old, at which the
// velocity-dependent forces (damping, friction) are evaluated, so that they are second-order
// accurate in dt like the elastic ones; the largest squared displacement since the build and
// a finiteness sum. The pass that closes a step usually opens the next too (finish_pass).
void World::open_pass(int t, std::size_t i0, std::size_t i1) {
  Impl& w = *impl_;
  const double dt = dt_, h = 0.5 * dt_;
  double dmax2 = 0.0, sum = 0.0;
  const bool sleeping = sleep_.on() && w.aw.size() == g_.size();
  for (std::size_t i = i0; i < i1; ++i)
    if (!sleeping || w.aw[i] != 0.0)
      open_grain(g_.x[i], g_.y[i], g_.z[i], g_.vx[i], g_.vy[i], g_.vz[i], g_.wx[i], g_.wy[i], g_.wz[i], w.fx[i], w.fy[i],
               w.fz[i], w.tx[i], w.ty[i], w.tz[i], h * w.inv_m[i], h * w.inv_i[i], dt, w.x0[i], w.y0[i], w.z0[i], dmax2,
               sum);
  w.thread_max_disp[t] = dmax2;
  w.thread_sum[t] = sum;
}

// Two passes over the grains per step: the pair loop, and one pass that reduces the forces,
// closes the step (half kick) and opens the next (half kick, drift). The first step of a call
// opens in a pass of its own, the last closes without opening: between calls the state is
// that of a completed step.
void World::step(long nsteps) {
  if (nsteps < 0) throw InputError("World::step: negative step count");  // no string unless thrown
  Impl& w = *impl_;
  const std::size_t n = g_.size();
  if (!w.valid || w.fx.size() != n) {
    rebuild();
    compute_forces(reference_loop_, Kick::kNone);
    check_state();
  }
  if (nsteps == 0) return;
  const double dt = dt_;
  const double skin = num_.skin * spec_.d_small;
  const int T = w.nthreads;
  w.for_threads([&](int t) { open_pass(t, w.ranges[t], w.ranges[t + 1]); });
  for (long s = 0; s < nsteps; ++s) {
    double dmax2 = 0.0, sum = 0.0;
    for (int t = 0; t < T; ++t) {
      dmax2 = std::max(dmax2, w.thread_max_disp[t]);
      sum += w.thread_sum[t];
    }
    if (!std::isfinite(sum)) {
      std::ostringstream m;
      m << "DEM check failed at step " << steps_ << " (t = " << time_
        << " s): a grain position or velocity is not finite. The integration is unstable: raise "
           "dt_safety (smaller time step) or raise the contact law's slip_speed.";
      throw SimulationError(m.str());
    }
    double intr_disp = 0.0;
    if (mesh_) {
      advance_pose(mesh_->position, mesh_->rotation, mesh_->velocity, mesh_->omega, dt);
      // Rotation since the build: the angle of R0^T R, times the bounding radius.
      const double c = std::clamp(0.5 * ((w.mesh_rot0.transpose() * mesh_->rotation).trace() - 1.0), -1.0, 1.0);
      intr_disp = (mesh_->position - w.mesh0).norm() + std::acos(c) * mesh_->bounding_radius();
    }
    if (intruder_) {
      intruder_->position += dt * intruder_->velocity;
      intruder_->angle += dt * intruder_->omega;
      intr_disp = (intruder_->position - w.intruder0).norm() +
                  std::abs(intruder_->angle - w.intruder_angle0) * intruder_->bounding_radius();
    }
    time_ += dt;
    ++steps_;
    w.fx.swap(w.fx_old); w.fy.swap(w.fy_old); w.fz.swap(w.fz_old);
    w.tx.swap(w.tx_old); w.ty.swap(w.ty_old); w.tz.swap(w.tz_old);
    // A build when the skin is used up; while grains sleep, also at least every check_steps
    // (to let more fall asleep) and when the woken grains' extra pairs outgrow a sixteenth of
    // the list (they run serially).
    const bool sleep_due = sleep_.on() && (steps_ - w.build_step >= sleep_.check_steps ||
                                           16 * w.ex_j.size() > w.nb_j.size());
    if (std::sqrt(dmax2) + intr_disp > 0.5 * skin || sleep_due) rebuild(true);
    compute_forces(reference_loop_, s + 1 < nsteps ? Kick::kCloseAndOpen : Kick::kClose);
    check_state();
#ifndef NDEBUG
    if (intruder_ || mesh_) check_outside_intruder();  // every step in debug builds; at every build in all
#endif
  }
}

double World::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < g_.size(); ++i) {
    const double I = 0.4 * g_.m[i] * g_.r[i] * g_.r[i];
    e += 0.5 * g_.m[i] * (g_.vx[i] * g_.vx[i] + g_.vy[i] * g_.vy[i] + g_.vz[i] * g_.vz[i]) +
         0.5 * I * (g_.wx[i] * g_.wx[i] + g_.wy[i] * g_.wy[i] + g_.wz[i] * g_.wz[i]);
  }
  return e;
}

double World::potential_energy() const {
  const std::size_t n = g_.size();
  const double ly = box_.ly;
  // Elastic energy of a contact of stiffness k: (2/5) k delta^{5/2}, or k delta^2 / 2 (Hooke).
  auto hertz_k = [this](double k, double dl) { return elastic_energy(k, dl, law_.hooke); };
  double e = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double kw = law_.pair_k(g_.r[i], 0.0);
    auto hertz = [&](double dl) { return hertz_k(kw, dl); };
    e += g_.m[i] * gravity_ * g_.z[i];
    e += hertz(g_.r[i] - g_.x[i]) + hertz(g_.x[i] + g_.r[i] - box_.lx) + hertz(g_.r[i] - g_.z[i]);
    if (std::isfinite(ceiling_)) e += hertz(g_.z[i] + g_.r[i] - ceiling_);
    if (!box_.periodic_y) e += hertz(g_.r[i] - g_.y[i]) + hertz(g_.y[i] + g_.r[i] - ly);
    for (std::size_t j = i + 1; j < n; ++j) {
      double dy = g_.y[j] - g_.y[i];
      if (box_.periodic_y) dy -= ly * std::round(dy / ly);
      const double dx = g_.x[j] - g_.x[i], dz = g_.z[j] - g_.z[i];
      e += hertz_k(law_.pair_k(g_.r[i], g_.r[j]), g_.r[i] + g_.r[j] - std::sqrt(dx * dx + dy * dy + dz * dz));
    }
  }
  return e;
}

Eigen::Vector3d World::momentum() const {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < g_.size(); ++i) p += g_.m[i] * Eigen::Vector3d(g_.vx[i], g_.vy[i], g_.vz[i]);
  return p;
}

std::array<std::vector<double>, 6> World::forces_now(bool reference) {
  Impl& w = *impl_;
  if (!w.valid) rebuild();
  compute_forces(reference, Kick::kNone);  // reads the history springs, stores none
  return {w.fx, w.fy, w.fz, w.tx, w.ty, w.tz};
}

std::vector<std::pair<std::int32_t, std::int32_t>> World::contact_pairs_by_id() {
  if (!impl_->valid) rebuild();
  std::vector<std::pair<std::int32_t, std::int32_t>> out;
  const Impl& w = *impl_;
  const double ly = box_.ly;
  for (std::size_t i = 0; i < g_.size(); ++i)
    for (std::int32_t q = w.nb_start[i]; q < w.nb_start[i + 1]; ++q) {
      const std::int32_t j = w.nb_j[q];
      const double dx = g_.x[j] - g_.x[i], dy = g_.y[j] + w.nb_shift[q] * ly - g_.y[i], dz = g_.z[j] - g_.z[i];
      const double rs = g_.r[i] + g_.r[j];
      if (dx * dx + dy * dy + dz * dz < rs * rs)
        out.emplace_back(std::min(g_.id[i], g_.id[j]), std::max(g_.id[i], g_.id[j]));
    }
  // The frozen pairs of sleeping grains (each stored both ways: once here).
  if (sleep_.on() && w.fz_start.size() == g_.size() + 1)
    for (std::size_t i = 0; i < g_.size(); ++i)
      for (std::int32_t q = w.fz_start[i]; q < w.fz_start[i + 1]; ++q) {
        const std::int32_t j = w.fz_j[q];
        if (static_cast<std::size_t>(j) < i) continue;
        const double dx = g_.x[j] - g_.x[i], dy = g_.y[j] + w.fz_shift[q] * ly - g_.y[i], dz = g_.z[j] - g_.z[i];
        const double rs = g_.r[i] + g_.r[j];
        if (dx * dx + dy * dy + dz * dz < rs * rs)
          out.emplace_back(std::min(g_.id[i], g_.id[j]), std::max(g_.id[i], g_.id[j]));
      }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace grft::dem
