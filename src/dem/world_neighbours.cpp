// The DEM world's neighbour lists: the Verlet list rebuild (cells, tiles, the intruder's
// candidates), the pairs frozen among sleeping grains, and waking them.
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

#include "grft/angles.hpp"
#include "grft/plane/section.hpp"
#include "world_impl.hpp"

namespace grft::dem {

namespace {
// Largest neighbour grid (cells): 2e7 cells take 80 MB of counters; the paper's full bed needs 2.4e5.
constexpr double kMaxCells = 2e7;
}  // namespace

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
    for (std::int32_t q = w.nb_start[w.ranges[t]]; q < w.nb_start[w.ranges[t + 1]]; ++q)
      hi = std::max(hi, w.nb_j[q] + 1);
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
    const double fn =
        delta > 0.0 ? normal_force(law_.pair_k(g_.r[i], g_.r[j]), law_.gn, delta, 0.0, law_.hooke) / d : 0.0;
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

}  // namespace grft::dem
