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

using grft::kPi;  // grft/angles.hpp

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

// ------------------------------------------------------------------ the world (World::Impl: world_impl.hpp)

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
  t_collision_ =
      undamped_collision(law_, law_.pair_k(0.5 * spec_.d_small, 0.5 * spec_.d_small), m_eff, num_.impact_speed)
          .duration;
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
