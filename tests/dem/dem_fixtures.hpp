#pragma once
// Small, fast DEM scenes shared by the DEM tests.
#include <cmath>
#include <cstdint>
#include <memory>

#include "grft/dem/scene.hpp"

namespace grft::test {

/// Box for a few free grains: long in x, the thinnest periodic y allowed.
inline dem::Box small_box() { return {0.1, 0.012}; }

/// A World holding the given grains with the paper's law (or `law`), no intruder.
inline dem::World world_of(dem::Grains g, dem::ContactLaw law = {}, dem::Numerics num = {},
                           dem::Box box = small_box()) {
  return dem::World(box, dem::GrainSpec{}, law, num, std::move(g));
}

/// A small settled bed (about 600 grains: 12 x 3.6 x 12 PD), prepared once per test binary.
struct SmallBed {
  dem::BedReport report;
  std::unique_ptr<dem::World> world;
};
/// A settled bed of lx x ly x depth PD (seed, walls in y or periodic), quick to settle.
inline SmallBed settled_bed(double lx_pd, double ly_pd, double depth_pd, std::uint64_t seed, bool periodic_y) {
  dem::BedConfig c;
  c.lx = lx_pd * dem::kPD;
  c.ly = ly_pd * dem::kPD;
  c.depth = depth_pd * dem::kPD;
  c.periodic_y = periodic_y;
  c.seed = seed;
  c.settle_speed = 0.01;
  c.settle_min_time = 0.03;
  SmallBed b;
  b.world = std::make_unique<dem::World>(dem::prepare_bed(c, b.report));
  return b;
}
inline const SmallBed& small_bed() {
  static const SmallBed bed = settled_bed(12, 3.6, 12, 7, true);
  return bed;
}

/// A small 3D bed with walls on every side (12 x 8 x 8 PD, about 900 grains), made once per
/// test binary: the mesh intruders' bed.
inline const SmallBed& small_bed3() {
  static const SmallBed bed = settled_bed(12, 8, 8, 3, false);
  return bed;
}

// The Hookean law's damped collision in closed form (m delta'' = -k delta - G delta', delta(0)
// = 0, delta'(0) = v, underdamped): delta = (v / w_d) e^{-a t} sin(w_d t), a = G / 2m. The force
// k delta + G delta' reaches 0 while the grains separate, at w_d t* = pi - atan(G w_d / (k - G a));
// from there they fly apart force-free (the law is never attractive), so the restitution is
// -delta'(t*) / v and the contact ends a further delta(t*) / |delta'(t*)| later.
struct HookeClosedForm {
  double restitution, duration, max_overlap;
};
inline HookeClosedForm hooke_closed_form(double k, double G, double m, double v) {
  const double w0 = std::sqrt(k / m), a = G / (2 * m), wd = std::sqrt(w0 * w0 - a * a);
  auto delta = [&](double t) { return v / wd * std::exp(-a * t) * std::sin(wd * t); };
  auto rate = [&](double t) { return v / wd * std::exp(-a * t) * (wd * std::cos(wd * t) - a * std::sin(wd * t)); };
  const double ts = (M_PI - std::atan(G * wd / (k - G * a))) / wd, tm = std::atan(wd / a) / wd;
  return {-rate(ts) / v, ts + delta(ts) / -rate(ts), delta(tm)};
}

/// A drag in the small bed: centre 5 PD deep, starting 1.5 PD from the wall, `travel` PD.
inline dem::DragConfig small_drag(double travel_pd) {
  dem::DragConfig c;
  c.depth = 5 * dem::kPD;
  c.travel = travel_pd * dem::kPD;
  c.start_gap = 1.5 * dem::kPD;
  return c;
}

}  // namespace grft::test
