#include "grft/dem/intrusion.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "grft/dem/mesh_intruder.hpp"
#include "grft/error.hpp"
#include "grft/plane/section.hpp"

namespace grft::dem {

namespace {
// ", asleep 63% (1234 wakes)" while grains sleep (World::set_sleep), else nothing.
std::string sleep_note(const World& w) {
  if (!w.sleep().on()) return {};
  std::ostringstream m;
  m.precision(3);
  m << ", asleep " << 100.0 * static_cast<double>(w.asleep_count()) / static_cast<double>(w.grains().size())
    << "% (" << w.wakes() << " wakes)";
  return m.str();
}
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string seg_name(std::size_t k) { return "motion segment " + std::to_string(k + 1); }

// World bounds of the body with its origin at p and angle a (the whole circle if turning).
void bounds_at(const Intruder& body, const Eigen::Vector2d& p, double a, bool turning, Eigen::Vector2d& lo,
               Eigen::Vector2d& hi) {
  if (turning) {
    lo = p - Eigen::Vector2d::Constant(body.bounding_radius());
    hi = p + Eigen::Vector2d::Constant(body.bounding_radius());
    return;
  }
  Intruder probe = body;
  probe.position = p;
  probe.angle = a;
  probe.world_bounds(lo, hi);
}

// The region the body sweeps from origin `start`: the union of its bounds at every segment end
// (straight segments: the bounds at the ends contain the path's).
void swept(const Intruder& body, const IntrusionConfig& cfg, const Eigen::Vector2d& start, Eigen::Vector2d& lo,
           Eigen::Vector2d& hi) {
  Eigen::Vector2d p = start;
  double a = cfg.angle;
  const bool turning = cfg.rotation() != 0.0 || std::any_of(cfg.motion.begin(), cfg.motion.end(),
                                                            [](const MotionSegment& m) { return m.omega != 0.0; });
  bounds_at(body, p, a, turning, lo, hi);
  for (const auto& m : cfg.motion) {
    p += m.duration * m.velocity;
    a += m.duration * m.omega;
    Eigen::Vector2d l, h;
    bounds_at(body, p, a, turning, l, h);
    lo = lo.cwiseMin(l);
    hi = hi.cwiseMax(h);
  }
}

// Steps per sample (0.05 PD of travel at the fastest body point's speed vmax, unless given) and
// each segment's whole samples (the last partial sample is not run; 1e-9: a duration of whole
// samples stays whole).
struct Sampling {
  long per_sample = 0, total = 0;
  std::vector<long> samples;
};
Sampling plan_sampling(long sample_steps, double vmax, double dt, const std::vector<double>& durations) {
  Sampling s;
  s.per_sample = sample_steps > 0 ? sample_steps : std::max(1L, std::lround(0.05 * kPD / vmax / dt));
  for (const double t : durations) {
    s.samples.push_back(static_cast<long>(std::floor(t / (static_cast<double>(s.per_sample) * dt) + 1e-9)));
    s.total += s.samples.back() * s.per_sample;
  }
  require(s.total > 0, "intrusion: the motion is shorter than one sample (" + std::to_string(s.per_sample) +
                           " steps of " + std::to_string(dt) + " s)");
  return s;
}

// Where the origin starts along x when it is planned: a motion that goes nowhere horizontally
// (under kInPlaceFraction of the body's width: a press, a rotation) centred in the bed, else
// `behind` from the wall it moves away from. lo, hi: the swept region with the origin at x = 0.
double planned_x(double dx, double width, double behind, double lx, double lo, double hi) {
  if (std::abs(dx) < kInPlaceFraction * width) return 0.5 * lx - 0.5 * (lo + hi);
  return dx > 0.0 ? behind - lo : lx - behind - hi;
}

// The end of a run: totals, the grains' snapshot if asked, wall time and throughput.
void finish_run(IntrusionResult& res, const World& w, long done, double max_ov, const std::string& snapshot,
                std::chrono::steady_clock::time_point t0) {
  res.steps = done;
  res.max_overlap = max_ov;
  if (!snapshot.empty()) write_grains_vtk(snapshot, w);
  res.wall_seconds = seconds_since(t0);
  res.particle_steps_per_second = static_cast<double>(done) * static_cast<double>(res.grains) / res.wall_seconds;
  res.sleep = w.sleep_report();
}

std::string fmt(double m, double d) {
  std::ostringstream s;
  s.precision(4);
  s << m << " m (" << m / d << " d)";
  return s.str();
}

// The per-element forces of a run (surface_elements.hpp): each step's contacts summed on the
// element nearest their surface point, and the elements' centroid depths, averaged per sample.
class ElementRecorder {
 public:
  void start(SurfaceElements el, SurfaceElements& out) {
    out_ = &out;
    out = std::move(el);
    force_.assign(3 * out.size(), 0.0);
    depth_.assign(out.size(), 0.0);
  }
  // A section: contacts in the world frame (x, z), turned back into the body's by its angle
  // (Intruder::angle's convention); forces scaled to the length l as the body's are.
  void add_section_step(const World& w, const Intruder& in, double surface_z, double scale) {
    const double ca = std::cos(in.angle), sa = std::sin(in.angle);
    for (const IntruderContact& c : w.contacts()) {
      const double bx = c.point.x() * ca - c.point.y() * sa, bz = c.point.x() * sa + c.point.y() * ca;
      const std::size_t e = out_->nearest_piece(bx, bz);
      force_[3 * e] += scale * c.force.x();
      force_[3 * e + 2] += scale * c.force.y();
    }
    for (std::size_t e = 0; e < out_->size(); ++e) {
      const Eigen::Vector3d& q = out_->centroid[e];
      depth_[e] += surface_z - (in.position.y() - q.x() * sa + q.z() * ca);
    }
  }
  void add_mesh_step(const World& w, const MeshIntruder& in, double surface_z) {
    for (const MeshIntruderContact& c : w.mesh_contacts()) {
      const Eigen::Vector3d p = in.rotation.transpose() * c.point;
      int f = in.face_at(p, kNearReach);
      if (f < 0) f = in.face_at(p, in.bounding_radius());  // rounding beyond the near reach
      require(f >= 0, "surface elements: a contact point is not on the mesh intruder's surface");
      for (int k = 0; k < 3; ++k) force_[3 * f + k] += c.force[k];
    }
    for (std::size_t e = 0; e < out_->size(); ++e)
      depth_[e] += surface_z - (in.position.z() + in.rotation.row(2).dot(out_->centroid[e]));
  }
  void end_sample(long steps) {
    const double inv = 1.0 / static_cast<double>(steps);
    for (double& v : force_) {
      out_->force.push_back(v * inv);
      v = 0.0;
    }
    for (double& v : depth_) {
      out_->depth.push_back(v * inv);
      v = 0.0;
    }
  }

 private:
  // A contact's point is on the surface to rounding: a micrometre finds its face in the
  // grid cells around it.
  static constexpr double kNearReach = 1e-6;
  SurfaceElements* out_ = nullptr;
  std::vector<double> force_, depth_;
};
}  // namespace

void IntrusionConfig::validate() const {
  require(!motion.empty(), "intrusion: the motion has no segment");
  require(motion.size() <= 100, "intrusion: at most 100 motion segments");
  for (std::size_t k = 0; k < motion.size(); ++k) {
    const MotionSegment& m = motion[k];
    require(m.velocity.allFinite() && m.velocity.norm() <= 2.0,
            seg_name(k) +
                ": the velocity must be finite and at most 2 m/s (the paper's quasi-static regime is <= 0.4 m/s)");
    require(std::isfinite(m.omega) && std::abs(m.omega) <= 500.0, seg_name(k) + ": |omega| must be at most 500 rad/s");
    require(std::isfinite(m.duration) && m.duration > 0.0, seg_name(k) + ": the duration must be > 0 s");
    require(m.velocity.norm() > 0.0 || m.omega != 0.0,
            seg_name(k) + ": the body does not move (velocity 0 and omega 0); a rest needs no DEM run");
  }
  require(std::isfinite(depth), "intrusion: the start depth must be finite");
  require(std::isnan(start_x) || std::isfinite(start_x), "intrusion: start_x must be finite (or NaN: planned)");
  require(std::isfinite(angle), "intrusion: the start angle must be finite");
  require(std::isnan(wall_margin) || (std::isfinite(wall_margin) && wall_margin >= 0.0),
          "intrusion: wall_margin must be >= 0 m (or NaN: the default)");
  require(std::isfinite(margin_scale) && margin_scale >= 0.25 && margin_scale <= 10.0,
          "intrusion: margin_scale (the sized bed's margins) must be in [0.25, 10]");
  require(sample_steps >= 0, "intrusion: sample_steps must be >= 0 (0: 0.05 PD of travel per sample)");
  require_positive(length, "intrusion: length");
  require(leading_normal.allFinite(), "intrusion: leading_normal must be finite");
  require(std::isfinite(element_size) && element_size >= 0.0,
          "intrusion: element_size (the surface elements' largest piece, m) must be >= 0 (0: off)");
}

Eigen::Vector2d IntrusionConfig::displacement() const {
  Eigen::Vector2d d(0.0, 0.0);
  for (const auto& m : motion) d += m.duration * m.velocity;
  return d;
}

double IntrusionConfig::rotation() const {
  double a = 0.0;
  for (const auto& m : motion) a += m.duration * m.omega;
  return a;
}

SceneSize size_scene(const CrossSection& section, const IntrusionConfig& cfg, const GrainSpec& grains) {
  cfg.validate();
  const Intruder body(section);
  const double d = grains.mean_diameter();
  const double width = body.hi().x() - body.lo().x();
  // The swept region with the origin at x = 0 and the surface at z = 0.
  Eigen::Vector2d lo, hi;
  swept(body, cfg, Eigen::Vector2d(0.0, -cfg.depth), lo, hi);
  const double deepest = std::max(0.0, -lo.y());  // of the bottom below the surface
  const Eigen::Vector2d disp = cfg.displacement();
  const double ms = cfg.margin_scale;
  const double behind = ms * std::max(kBehindGrains * d, width);
  const double ahead = ms * std::max(kAheadDepths * deepest, kAheadGrains * d);
  const double below = ms * std::max(kBelowWidths * width, kBelowGrains * d);
  SceneSize s;
  // Forwards is the sense of the net horizontal displacement; a motion in place (a press) gets
  // on each side the larger of the margin behind and the deepest bottom depth (the flow around a
  // penetrating body spreads about that far), and is centred.
  const bool in_place = std::abs(disp.x()) < kInPlaceFraction * width;
  const bool forwards = disp.x() >= 0.0;
  const double side = std::max(behind, ms * deepest);
  const double x_lo = lo.x() - (in_place ? side : forwards ? behind : ahead);
  const double x_hi = hi.x() + (in_place ? side : forwards ? ahead : behind);
  s.lx = x_hi - x_lo;
  s.start_x = -x_lo;
  s.surface_z = deepest + below;
  s.fill_depth = s.surface_z + d;
  std::ostringstream r;
  r << "scene sized for '" << body.name() << "' (d = " << fmt(d, d) << "): swept region x " << fmt(hi.x() - lo.x(), d)
    << ", deepest bottom " << fmt(deepest, d) << " below the surface; margins behind " << fmt(behind, d)
    << ", ahead " << fmt(ahead, d) << ", below " << fmt(below, d) << "; bed length " << fmt(s.lx, d)
    << ", fill height " << fmt(s.fill_depth, d);
  s.report = r.str();
  return s;
}

Eigen::Vector2d plan_start(const World& bed, double surface_z, const Intruder& body, const IntrusionConfig& cfg) {
  return plan_start(bed.box(), bed.spec(), surface_z, body, cfg);
}

Eigen::Vector2d plan_start(const Box& box, const GrainSpec& grains, double surface_z, const Intruder& body,
                           const IntrusionConfig& cfg) {
  cfg.validate();
  const double d = grains.mean_diameter();
  const double wall = std::isnan(cfg.wall_margin) ? kWallGrains * d : cfg.wall_margin;
  Eigen::Vector2d start(0.0, surface_z - cfg.depth);
  if (std::isfinite(cfg.start_x)) {
    start.x() = cfg.start_x;
  } else {
    // Behind the swept region by the margin, on the side opposite the net horizontal motion;
    // a motion that goes nowhere horizontally (a press) in the middle of the bed.
    Eigen::Vector2d lo, hi;
    swept(body, cfg, Eigen::Vector2d(0.0, start.y()), lo, hi);
    const double width = body.hi().x() - body.lo().x();
    const double behind = cfg.margin_scale * std::max(kBehindGrains * d, width);
    start.x() = planned_x(cfg.displacement().x(), width, behind, box.lx, lo.x(), hi.x());
  }
  Eigen::Vector2d lo, hi;
  swept(body, cfg, start, lo, hi);
  std::ostringstream m;
  m.precision(4);
  if (lo.y() < wall) {
    m << "intrusion: the body's bottom comes within " << std::max(0.0, lo.y()) / d
      << " grain diameters of the floor (at least " << wall / d << " needed): deepen the bed by " << (wall - lo.y())
      << " m or shorten the downward motion";
    throw InputError(m.str());
  }
  if (lo.x() < wall || hi.x() > box.lx - wall) {
    m << "intrusion: the body's swept region x in [" << lo.x() << ", " << hi.x() << "] m comes within " << wall / d
      << " grain diameters of a wall of the bed [0, " << box.lx
      << "] m: lengthen the bed, move the start (start_x) or shorten the travel";
    throw InputError(m.str());
  }
  return start;
}

void summarise_segment(const IntrusionResult& r, const MotionSegment& m, double grain_d, SegmentSummary& s,
                       const std::vector<double>* given) {
  const std::size_t n = s.end - s.first;
  s.has_stats = false;
  s.has_fit = false;
  s.depth_varying = std::abs(m.velocity.y()) * m.duration >= kDepthFitGrains * grain_d;
  if (n < 20) {
    s.note = "fewer than 20 samples: no statistics (lengthen the segment or shorten sample_steps)";
    return;
  }
  // The resisting force: -F along the velocity, or -M_y along omega for a pure rotation.
  const double speed = m.velocity.norm();
  std::vector<double> fx(n), fz(n), ty(n), resist(n), t(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = s.first + k;
    fx[k] = r.fx_at(i);
    fz[k] = r.fz_at(i);
    ty[k] = r.torque[i];
    t[k] = r.time[i];
    resist[k] = given ? (*given)[k]
                      : speed > 0.0 ? -(fx[k] * m.velocity.x() + fz[k] * m.velocity.y()) / speed
                                    : -ty[k] * (m.omega > 0.0 ? 1.0 : -1.0);
  }
  s.has_stats = true;
  s.steady_from = s.first + mser_truncation(resist, 5);
  const std::size_t w0 = s.steady_from - s.first;
  s.fx = block_mean(fx, w0);
  s.fz = block_mean(fz, w0);
  s.torque = block_mean(ty, w0);
  if (!r.fy.empty()) {
    s.fy = block_mean(std::vector<double>(r.fy.begin() + s.first, r.fy.begin() + s.end), w0);
    s.mx = block_mean(std::vector<double>(r.mx.begin() + s.first, r.mx.begin() + s.end), w0);
    s.mz = block_mean(std::vector<double>(r.mz.begin() + s.first, r.mz.begin() + s.end), w0);
  }
  s.drift = relative_drift(resist, w0);
  const LineFit trend = block_line_fit(t, resist, w0, n);
  s.steady = !s.depth_varying && std::abs(trend.slope) <= 2.0 * trend.slope_err;
  std::ostringstream note;
  if (!s.depth_varying && !s.steady)
    note << "no steady state: the resisting force still trends by " << trend.slope * (t[n - 1] - t[w0]) << " +- "
         << 2.0 * trend.slope_err * (t[n - 1] - t[w0]) << " N (2 s.e.) across the window; lengthen the segment";
  if (s.depth_varying) {
    // Force against depth where the body is wholly below the surface.
    std::vector<double> dep, gx, gz;
    for (std::size_t k = 0; k < n; ++k)
      if (r.top_depth[s.first + k] > 0.0) {
        dep.push_back(r.depth[s.first + k]);
        gx.push_back(fx[k]);
        gz.push_back(fz[k]);
      }
    if (dep.size() >= 20) {
      s.fit.fx = block_line_fit(dep, gx, 0, dep.size());
      s.fit.fz = block_line_fit(dep, gz, 0, dep.size());
      s.fit.depth_from = dep.front();
      s.fit.depth_to = dep.back();
      s.fit.depth_mid = 0.5 * (dep.front() + dep.back());
      std::vector<double> centred(dep);
      for (double& z : centred) z -= s.fit.depth_mid;
      s.fit.fx_mid = block_line_fit(centred, gx, 0, dep.size());
      s.fit.fz_mid = block_line_fit(centred, gz, 0, dep.size());
      s.has_fit = true;
    } else {
      note << "fewer than 20 samples with the body wholly submerged: no force-depth fit";
    }
  }
  s.note = note.str();
}

SectionScene place_section(const World& bed, double surface_z, const CrossSection& section,
                           const IntrusionConfig& cfg) {
  cfg.validate();
  SectionScene sc{copy_world(bed), {}, cfg.angle, 0, {}, 0};
  World& w = sc.world;
  auto intr = std::make_unique<Intruder>(section);
  intr->position = plan_start(w, surface_z, *intr, cfg);
  intr->angle = cfg.angle;
  intr->leading_normal = cfg.leading_normal;
  sc.start = intr->position;
  double vmax = 0.0;
  std::vector<double> durations;
  for (const auto& m : cfg.motion) {
    vmax = std::max(vmax, m.velocity.norm() + std::abs(m.omega) * intr->bounding_radius());
    durations.push_back(m.duration);
  }
  const Sampling plan = plan_sampling(cfg.sample_steps, vmax, w.dt(), durations);
  sc.per_sample = plan.per_sample;
  sc.samples = plan.samples;
  sc.removed = remove_overlapping(w.grains_mut(), *intr);
  w.set_intruder(std::move(intr));
  return sc;
}

IntrusionResult intrude(const World& bed, double surface_z, const CrossSection& section, const IntrusionConfig& cfg,
                        const Progress& progress, const IntrusionHooks& hooks) {
  const auto t0 = std::chrono::steady_clock::now();
  SectionScene sc = place_section(bed, surface_z, section, cfg);
  World& w = sc.world;
  const long per_sample = sc.per_sample;
  long total = 0;
  for (const long n : sc.samples) total += n * per_sample;
  const std::vector<long>& seg_samples = sc.samples;
  IntrusionResult res;
  res.intruder = section.name();
  res.surface_z = surface_z;
  res.per_sample = per_sample;
  res.removed = sc.removed;
  const bool elements = cfg.element_size > 0.0;
  w.record_contacts(cfg.record_contacts || elements);
  Intruder& in = *w.intruder();
  res.grains = w.grains().size();
  const double scale = cfg.length / w.box().ly;
  ElementRecorder rec;
  if (elements) rec.start(outline_elements(section, cfg.element_size), res.elements);
  double max_ov = 0.0;
  long done = 0;
  for (std::size_t k = 0; k < cfg.motion.size(); ++k) {
    in.velocity = cfg.motion[k].velocity;
    in.omega = cfg.motion[k].omega;
    SegmentSummary summary;
    summary.first = res.time.size();
    for (long s = 0; s < seg_samples[k]; ++s) {
      Eigen::Vector2d lead(0, 0), trail(0, 0), edge(0, 0);
      double torque = 0.0, depth = 0.0, top = 0.0;
      for (long q = 0; q < per_sample; ++q) {
        w.step(1);
        ++done;
        const IntruderLoad& L = w.load();
        lead += L.lead;
        trail += L.trail;
        edge += L.edge;
        torque += L.torque;
        Eigen::Vector2d lo, hi;
        in.world_bounds(lo, hi);
        depth += surface_z - in.position.y();
        top += surface_z - hi.y();
        max_ov = std::max(max_ov, w.max_overlap_ratio());
        if (elements) rec.add_section_step(w, in, surface_z, scale);
        if (hooks.step) hooks.step(w, done);
      }
      if (elements) rec.end_sample(per_sample);
      const double f = scale / static_cast<double>(per_sample);
      lead *= f;
      trail *= f;
      edge *= f;
      res.time.push_back(w.time());
      res.x.push_back(in.position.x());
      res.z.push_back(in.position.y());
      res.angle.push_back(in.angle);
      res.depth.push_back(depth / static_cast<double>(per_sample));
      res.top_depth.push_back(top / static_cast<double>(per_sample));
      res.lead_fx.push_back(lead.x());
      res.lead_fz.push_back(lead.y());
      res.trail_fx.push_back(trail.x());
      res.trail_fz.push_back(trail.y());
      res.edge_fx.push_back(edge.x());
      res.edge_fz.push_back(edge.y());
      res.torque.push_back(torque * f);
      res.segment.push_back(static_cast<int>(k));
      if (hooks.sample) hooks.sample(res.time.size() - 1);
      if (progress && (s % 20 == 0 || s + 1 == seg_samples[k])) {
        const double el = seconds_since(t0), frac = static_cast<double>(done) / static_cast<double>(total);
        std::ostringstream m;
        m.precision(3);
        m << res.intruder << ": " << seg_name(k) << "/" << cfg.motion.size() << ", t = " << w.time() << " s, origin ("
          << in.position.x() << ", " << in.position.y() << ") m, depth " << res.depth.back() / kPD << " PD, F = ("
          << lead.x() + trail.x() + edge.x() << ", " << lead.y() + trail.y() + edge.y() << ") N, "
          << static_cast<double>(done) * static_cast<double>(w.grains().size()) / el << " particle-steps/s, ETA "
          << el * (1 - frac) / frac << " s" << sleep_note(w);
        progress(frac, m.str());
      }
    }
    summary.end = res.time.size();
    res.segments.push_back(summary);
  }
  const double d = w.spec().mean_diameter();
  for (std::size_t k = 0; k < cfg.motion.size(); ++k) summarise_segment(res, cfg.motion[k], d, res.segments[k]);
  finish_run(res, w, done, max_ov, cfg.snapshot_vtk, t0);
  return res;
}

// ------------------------------------------------------------------ mesh intruders (3D)

void MeshIntrusionConfig::validate() const {
  require(!motion.empty() && motion.size() <= 100, "mesh intrusion: give 1 to 100 motion segments");
  for (std::size_t k = 0; k < motion.size(); ++k) {
    const MeshMotionSegment& m = motion[k];
    require(m.velocity.allFinite() && m.velocity.norm() <= 2.0,
            seg_name(k) + ": the velocity must be finite and at most 2 m/s");
    require(m.omega.allFinite() && m.omega.norm() <= 500.0, seg_name(k) + ": |omega| must be at most 500 rad/s");
    require(std::isfinite(m.duration) && m.duration > 0.0, seg_name(k) + ": the duration must be > 0 s");
    require(m.velocity.norm() > 0.0 || m.omega.norm() > 0.0, seg_name(k) + ": the body does not move");
  }
  require(std::isfinite(depth), "mesh intrusion: the start depth must be finite");
  require(std::isnan(start_x) || std::isfinite(start_x), "mesh intrusion: start_x must be finite or NaN");
  require(std::isnan(start_y) || std::isfinite(start_y), "mesh intrusion: start_y must be finite or NaN");
  require(std::isfinite(margin_scale) && margin_scale >= 0.25 && margin_scale <= 10.0,
          "mesh intrusion: margin_scale (the sized bed's margins) must be in [0.25, 10]");
  require(rotation.allFinite() && (rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).norm() < 1e-9 &&
              rotation.determinant() > 0.0,
          "mesh intrusion: the start rotation must be a rotation matrix");
  require(sample_steps >= 0, "mesh intrusion: sample_steps must be >= 0");
  require(std::isnan(wall_margin) || (std::isfinite(wall_margin) && wall_margin >= 0.0),
          "mesh intrusion: wall_margin must be >= 0 m (or NaN)");
}

namespace {
// The body's extent about its origin, in the world's axes, for the whole motion: its vertices
// turned by cfg.rotation when no segment turns it (a plate keeps its long axis), else the
// bounding sphere (any orientation it may take); and its width along x, which scales the
// margins as the section's does in 2D.
struct MeshExtent {
  Eigen::Vector3d lo, hi;
  double width = 0;
};
MeshExtent mesh_extent(const MeshIntruder& body, const MeshIntrusionConfig& cfg) {
  const double R = body.bounding_radius();
  MeshExtent e;
  e.lo = Eigen::Vector3d::Constant(-R);
  e.hi = Eigen::Vector3d::Constant(R);
  bool turns = false;
  for (const auto& m : cfg.motion) turns = turns || m.omega.squaredNorm() > 0.0;
  if (!turns) {
    e.lo = e.hi = cfg.rotation * body.mesh().vertices.front();
    for (const auto& v : body.mesh().vertices) {
      const Eigen::Vector3d w = cfg.rotation * v;
      e.lo = e.lo.cwiseMin(w);
      e.hi = e.hi.cwiseMax(w);
    }
  }
  e.width = e.hi.x() - e.lo.x();
  return e;
}

// The region the body's extent sweeps from `start` over the motion.
void swept_extent(const MeshIntrusionConfig& cfg, const Eigen::Vector3d& start, const MeshExtent& e,
                  Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  Eigen::Vector3d p = start;
  lo = hi = p;
  for (const auto& m : cfg.motion) {
    p += m.duration * m.velocity;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  lo += e.lo;
  hi += e.hi;
}
}  // namespace

SceneSize size_mesh_scene(const TriMesh& mesh, const MeshIntrusionConfig& cfg, const GrainSpec& grains, double& ly) {
  cfg.validate();
  const MeshIntruder body(mesh);
  const double d = grains.mean_diameter();
  const MeshExtent ext = mesh_extent(body, cfg);
  Eigen::Vector3d lo, hi;
  swept_extent(cfg, Eigen::Vector3d(0.0, 0.0, -cfg.depth), ext, lo, hi);
  const double width = ext.width, deepest = std::max(0.0, -lo.z()), ms = cfg.margin_scale;
  const double behind = ms * std::max(kBehindGrains * d, width), side = std::max(behind, ms * deepest);
  const double ahead = ms * std::max(kAheadDepths * deepest, kAheadGrains * d);
  const double below = ms * std::max(kBelowWidths * width, kBelowGrains * d);
  Eigen::Vector3d disp = Eigen::Vector3d::Zero();
  for (const auto& m : cfg.motion) disp += m.duration * m.velocity;
  const bool in_place = std::abs(disp.x()) < kInPlaceFraction * width, forwards = disp.x() >= 0.0;
  SceneSize s;
  const double x_lo = lo.x() - (in_place ? side : forwards ? behind : ahead);
  const double x_hi = hi.x() + (in_place ? side : forwards ? ahead : behind);
  s.lx = x_hi - x_lo;
  s.start_x = -x_lo;
  ly = hi.y() - lo.y() + 2.0 * side;
  s.surface_z = deepest + below;
  s.fill_depth = s.surface_z + d;
  std::ostringstream r;
  r << "3D scene sized for the body (extent " << fmt(ext.hi.x() - ext.lo.x(), d) << " x "
    << fmt(ext.hi.y() - ext.lo.y(), d) << " x " << fmt(ext.hi.z() - ext.lo.z(), d) << "): bed " << fmt(s.lx, d)
    << " long, " << fmt(ly, d) << " wide, fill height " << fmt(s.fill_depth, d) << " (margins behind " << fmt(behind, d)
    << ", on each side " << fmt(side, d) << ", ahead " << fmt(ahead, d) << ", below " << fmt(below, d) << ")";
  s.report = r.str();
  return s;
}

MeshScene place_mesh(const World& bed, double surface_z, const TriMesh& mesh, const std::string& name,
                     const MeshIntrusionConfig& cfg) {
  cfg.validate();
  require(
      !bed.box().periodic_y,
      "mesh intrusion: the bed is periodic in y; a 3D mesh intruder needs a bed with walls in y (BedConfig::periodic_y "
      "= false; grft dem intruder --mesh makes one)");
  MeshScene sc{copy_world(bed), {}, cfg.rotation, 0, {}, 0};
  World& w = sc.world;
  auto body = std::make_unique<MeshIntruder>(mesh, name);
  const double d = w.spec().mean_diameter(), R = body->bounding_radius();
  const MeshExtent ext = mesh_extent(*body, cfg);
  const double wall = std::isnan(cfg.wall_margin) ? kWallGrains * d : cfg.wall_margin;
  const Box& box = w.box();
  Eigen::Vector3d start(cfg.start_x, std::isnan(cfg.start_y) ? 0.5 * box.ly : cfg.start_y, surface_z - cfg.depth);
  if (std::isnan(start.x())) {
    Eigen::Vector3d disp = Eigen::Vector3d::Zero();
    for (const auto& m : cfg.motion) disp += m.duration * m.velocity;
    const double behind = cfg.margin_scale * std::max(kBehindGrains * d, ext.width);
    Eigen::Vector3d lo, hi;
    swept_extent(cfg, Eigen::Vector3d(0.0, start.y(), start.z()), ext, lo, hi);
    start.x() = planned_x(disp.x(), ext.width, behind, box.lx, lo.x(), hi.x());
  }
  {
    Eigen::Vector3d lo, hi;
    swept_extent(cfg, start, ext, lo, hi);
    std::ostringstream m;
    m.precision(4);
    if (lo.z() < wall) {
      m << "mesh intrusion: the body comes within " << std::max(0.0, lo.z()) / d
        << " grain diameters of the floor (at least " << wall / d << " needed): deepen the bed or shorten the motion";
      throw InputError(m.str());
    }
    if (lo.x() < wall || hi.x() > box.lx - wall || lo.y() < wall || hi.y() > box.ly - wall) {
      m << "mesh intrusion: the body sweeps x in [" << lo.x() << ", " << hi.x() << "], y in [" << lo.y()
        << ", " << hi.y() << "] m, within " << wall / d << " grain diameters of a wall of the bed [0, " << box.lx
        << "] x [0, " << box.ly << "] m: enlarge the bed (--auto-bed sizes it) or shorten the travel";
      throw InputError(m.str());
    }
    sc.swept_top = hi.z();
  }
  body->position = start;
  body->rotation = cfg.rotation;
  sc.start = start;
  double vmax = 0.0;
  std::vector<double> durations;
  for (const auto& m : cfg.motion) {
    vmax = std::max(vmax, m.velocity.norm() + m.omega.norm() * R);
    durations.push_back(m.duration);
  }
  const Sampling plan = plan_sampling(cfg.sample_steps, vmax, w.dt(), durations);
  sc.per_sample = plan.per_sample;
  sc.samples = plan.samples;
  // Insertion: grains inside the body or touching it are removed; touching is a centre closer
  // to the surface than the radius, a centre on the surface included (contacts() skips that
  // point, which has no normal, and a grain left there would meet the body at full overlap as
  // soon as it moves).
  Grains& g = w.grains_mut();
  std::vector<char> rm(g.size(), 0);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const Eigen::Vector3d p = body->to_body(Eigen::Vector3d(g.x[i], g.y[i], g.z[i]));
    if (p.norm() > R + g.r[i]) continue;
    if (body->contains(p) || body->surface_distance(p, g.r[i]) < g.r[i]) {
      rm[i] = 1;
      ++sc.removed;
    }
  }
  g.erase_if(rm);
  w.set_mesh_intruder(std::move(body));
  return sc;
}

void summarise_mesh_segments(IntrusionResult& res, const MeshIntrusionConfig& cfg, double grain_d) {
  std::vector<std::vector<double>> resist(cfg.motion.size());
  for (std::size_t s = 0; s < res.time.size(); ++s) {
    const MeshMotionSegment& m = cfg.motion[static_cast<std::size_t>(res.segment[s])];
    const Eigen::Vector3d f(res.lead_fx[s], res.fy[s], res.lead_fz[s]), t(res.mx[s], res.torque[s], res.mz[s]);
    const double speed = m.velocity.norm();
    resist[static_cast<std::size_t>(res.segment[s])].push_back(speed > 0.0 ? -f.dot(m.velocity) / speed
                                                                           : -t.dot(m.omega) / m.omega.norm());
  }
  res.segments.assign(cfg.motion.size(), SegmentSummary{});
  std::size_t first = 0;
  for (std::size_t k = 0; k < cfg.motion.size(); ++k) {
    SegmentSummary& sum = res.segments[k];
    sum.first = first;
    sum.end = first + resist[k].size();
    first = sum.end;
    const MeshMotionSegment& m = cfg.motion[k];
    const MotionSegment plane{{m.velocity.x(), m.velocity.z()}, m.omega.y(), m.duration};
    summarise_segment(res, plane, grain_d, sum, &resist[k]);
  }
}

IntrusionResult intrude_mesh(const World& bed, double surface_z, const TriMesh& mesh, const std::string& name,
                             const MeshIntrusionConfig& cfg, const Progress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  MeshScene sc = place_mesh(bed, surface_z, mesh, name, cfg);
  World& w = sc.world;
  const double d = w.spec().mean_diameter();
  const long per_sample = sc.per_sample;
  long total = 0;
  for (const long n : sc.samples) total += n * per_sample;
  IntrusionResult res;
  res.intruder = name;
  res.surface_z = surface_z;
  res.per_sample = per_sample;
  res.removed = sc.removed;
  MeshIntruder& in = *w.mesh_intruder();
  res.grains = w.grains().size();
  w.record_contacts(cfg.record_elements);
  ElementRecorder rec;
  if (cfg.record_elements) rec.start(mesh_elements(in.mesh()), res.elements);
  double max_ov = 0.0;
  long done = 0;
  for (std::size_t k = 0; k < cfg.motion.size(); ++k) {
    const MeshMotionSegment& mseg = cfg.motion[k];
    in.velocity = mseg.velocity;
    in.omega = mseg.omega;
    for (long s = 0; s < sc.samples[k]; ++s) {
      Eigen::Vector3d f = Eigen::Vector3d::Zero(), t = Eigen::Vector3d::Zero();
      double depth = 0.0, top = 0.0;
      for (long q = 0; q < per_sample; ++q) {
        w.step(1);
        ++done;
        f += w.load().force3;
        t += w.load().torque3;
        depth += surface_z - in.position.z();
        top += surface_z - mesh_top_z(in.mesh(), in.position, in.rotation);
        max_ov = std::max(max_ov, w.max_overlap_ratio());
        if (cfg.record_elements) rec.add_mesh_step(w, in, surface_z);
      }
      if (cfg.record_elements) rec.end_sample(per_sample);
      const double inv = 1.0 / static_cast<double>(per_sample);
      f *= inv;
      t *= inv;
      push_mesh_sample(res, static_cast<int>(k), w.time(), in.position, cfg.rotation, in.rotation, depth * inv,
                       top * inv, f, t);
      if (progress && (s % 20 == 0 || s + 1 == sc.samples[k])) {
        const double el = seconds_since(t0), frac = static_cast<double>(done) / static_cast<double>(total);
        std::ostringstream m;
        m.precision(3);
        m << name << ": " << seg_name(k) << "/" << cfg.motion.size() << ", t = " << w.time() << " s, depth "
          << res.depth.back() / kPD << " PD, F = (" << f.x() << ", " << f.y() << ", " << f.z() << ") N, "
          << static_cast<double>(done) * static_cast<double>(w.grains().size()) / el << " particle-steps/s, ETA "
          << el * (1 - frac) / frac << " s" << sleep_note(w);
        progress(frac, m.str());
      }
    }
  }
  summarise_mesh_segments(res, cfg, d);
  finish_run(res, w, done, max_ov, cfg.snapshot_vtk, t0);
  return res;
}

double mesh_top_z(const TriMesh& mesh, const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation) {
  double z = -std::numeric_limits<double>::infinity();
  for (const auto& v : mesh.vertices) z = std::max(z, (rotation * v).z());
  return position.z() + z;
}

void push_mesh_sample(IntrusionResult& res, int segment, double time, const Eigen::Vector3d& position,
                      const Eigen::Matrix3d& start_rotation, const Eigen::Matrix3d& rotation, double depth,
                      double top_depth, const Eigen::Vector3d& force, const Eigen::Vector3d& torque) {
  res.time.push_back(time);
  res.x.push_back(position.x());
  res.y.push_back(position.y());
  res.z.push_back(position.z());
  res.angle.push_back(std::acos(std::clamp(0.5 * ((start_rotation.transpose() * rotation).trace() - 1.0), -1.0, 1.0)));
  res.depth.push_back(depth);
  res.top_depth.push_back(top_depth);
  res.lead_fx.push_back(force.x());
  res.lead_fz.push_back(force.z());
  for (auto* v : {&res.trail_fx, &res.trail_fz, &res.edge_fx, &res.edge_fz}) v->push_back(0.0);
  res.fy.push_back(force.y());
  res.torque.push_back(torque.y());
  res.mx.push_back(torque.x());
  res.mz.push_back(torque.z());
  res.segment.push_back(segment);
}

}  // namespace grft::dem
