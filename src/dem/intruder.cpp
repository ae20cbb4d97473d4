#include "grft/dem/intruder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "grft/error.hpp"
#include "grft/plane/section.hpp"
#include "merge_contacts.hpp"
#include "grft/angles.hpp"

namespace grft::dem {

namespace {
using grft::kPi;  // grft/angles.hpp

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Brings t into [t0, t0 + 2 pi).
double unwrap(double t, double t0) {
  while (t < t0) t += 2.0 * kPi;
  while (t >= t0 + 2.0 * kPi) t -= 2.0 * kPi;
  return t;
}
}  // namespace

Intruder::Intruder(const CrossSection& section) : name_(section.name()) {
  // The chain: segments and circular arcs as they are, elliptic arcs as polylines.
  auto add_seg = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const Eigen::Vector2d e = b - a;
    const double len = e.norm();
    if (len == 0.0) return;
    segs_.push_back({a, b});
    chain_.push_back({false, static_cast<int>(segs_.size()) - 1, a, b, e / len, e / len, 0.5 * (a + b), 0.5 * len});
  };
  for (const auto& piece : section.pieces()) {
    if (const auto* s = std::get_if<Segment>(&piece)) {
      add_seg(s->a, s->b);
      continue;
    }
    const auto& e = std::get<EllipticArc>(piece);
    auto at = [&](double t) {
      return Eigen::Vector2d(e.centre + Eigen::Vector2d(e.rx * std::cos(t), e.rz * std::sin(t)));
    };
    if (std::abs(e.rx - e.rz) <= 1e-12 * std::max(e.rx, e.rz)) {
      arcs_.push_back({e.centre, e.rx, e.t0, e.t1});
      const Eigen::Vector2d a = at(e.t0), b = at(e.t1);
      const Eigen::Vector2d ta(-std::sin(e.t0), std::cos(e.t0)), tb(-std::sin(e.t1), std::cos(e.t1));
      chain_.push_back({true, static_cast<int>(arcs_.size()) - 1, a, b, ta, tb, e.centre, e.rx});
      continue;
    }
    // Chord sagitta <= R h^2 / 8 for a parameter step h, R the larger semi-axis.
    const int n = std::max(2, static_cast<int>(std::ceil((e.t1 - e.t0) / std::sqrt(8.0 * kArcSagitta))));
    for (int k = 0; k < n; ++k)
      add_seg(at(e.t0 + (e.t1 - e.t0) * k / n), at(k + 1 == n ? e.t1 : e.t0 + (e.t1 - e.t0) * (k + 1) / n));
  }
  require(!chain_.empty(), "DEM intruder '" + name_ + "': the cross-section has no outline");
  const auto b = section.bounds();
  lo_ = b.first;
  hi_ = b.second;
  const double size = (hi_ - lo_).norm();
  // One closed chain, and the kind of each vertex.
  const std::size_t m = chain_.size();
  vertex_convex_.assign(m, 0);
  for (std::size_t k = 0; k < m; ++k) {
    const Link& a = chain_[k];
    const Link& c = chain_[(k + 1) % m];
    if ((a.end - c.start).norm() > 1e-9 * size) {
      std::ostringstream s;
      s << "DEM intruder '" << name_ << "': the outline is not one closed chain (piece " << k + 1 << " ends at ("
        << a.end.x() << ", " << a.end.y() << "), piece " << (k + 1) % m + 1 << " starts at (" << c.start.x() << ", "
        << c.start.y() << "))";
      throw InputError(s.str());
    }
    // Convex vertex: the outline turns left (counter-clockwise); a smooth joint (tangents equal)
    // needs no vertex contact, a reflex one has no outer cone.
    const double turn = cross(a.t_end, c.t_start);
    vertex_convex_[k] = turn > 1e-12 || (turn >= -1e-12 && a.t_end.dot(c.t_start) < 0.0);
  }
  // Fine polygon: containment, bounding radius, convexity, area.
  poly_ = section.discretise(256).vertices;
  for (const auto& v : poly_) radius_ = std::max(radius_, v.norm());
  for (const auto& l : chain_) radius_ = std::max({radius_, l.start.norm(), l.centre.norm() + l.reach});
  area_ = section.area();
  const Polygon2 coarse = section.discretise(64);
  const auto& v = coarse.vertices;
  const std::size_t n = v.size();
  const double tol = 1e-9 * size;
  for (std::size_t i = 0; i < n && n >= 3 && convex_; ++i) {
    const Eigen::Vector2d a = v[i], e = v[(i + 1) % n] - v[i];
    const double len = e.norm();
    if (len == 0.0) continue;
    for (std::size_t j = 0; j < n; ++j)
      if (cross(e, v[j] - a) / len < -tol) {
        convex_ = false;
        break;
      }
  }
}

bool Intruder::contains(const Eigen::Vector2d& p) const {
  const std::size_t n = poly_.size();
  if (n < 3) return false;
  bool in = true;
  if (convex_) {
    for (std::size_t i = 0; i < n && in; ++i) {
      const Eigen::Vector2d e = poly_[(i + 1) % n] - poly_[i], q = p - poly_[i];
      in = e.x() * q.y() - e.y() * q.x() >= 0.0;
    }
  } else {  // crossing number of a ray along +x
    in = false;
    for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
      const Eigen::Vector2d& a = poly_[i];
      const Eigen::Vector2d& b = poly_[j];
      if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
        in = !in;
    }
  }
  if (in) return true;
  // The slivers between an arc and the polygon's chords inscribed in it belong to the solid.
  for (const auto& a : arcs_) {
    const Eigen::Vector2d rel = p - a.c;
    if (rel.squaredNorm() >= a.r * a.r) continue;
    const double t = unwrap(std::atan2(rel.y(), rel.x()), a.t0);
    if (t <= a.t1) return true;
  }
  return false;
}

double Intruder::distance(const Eigen::Vector2d& p, Eigen::Vector2d& normal) const {
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector2d q_best = p;
  for (const auto& s : segs_) {
    const Eigen::Vector2d e = s.b - s.a;
    const double ee = e.squaredNorm();
    double t = ee > 0.0 ? (p - s.a).dot(e) / ee : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    const Eigen::Vector2d q = s.a + t * e;
    const double d = (p - q).norm();
    if (d < best) { best = d; q_best = q; }
  }
  for (const auto& a : arcs_) {
    const Eigen::Vector2d rel = p - a.c;
    const double t = unwrap(std::atan2(rel.y(), rel.x()), a.t0);
    Eigen::Vector2d q;
    if (t <= a.t1) {
      q = a.c + a.r * Eigen::Vector2d(std::cos(t), std::sin(t));
    } else {
      const Eigen::Vector2d q0 = a.c + a.r * Eigen::Vector2d(std::cos(a.t0), std::sin(a.t0));
      const Eigen::Vector2d q1 = a.c + a.r * Eigen::Vector2d(std::cos(a.t1), std::sin(a.t1));
      q = (p - q0).squaredNorm() < (p - q1).squaredNorm() ? q0 : q1;
    }
    const double d = (p - q).norm();
    if (d < best) { best = d; q_best = q; }
  }
  const Eigen::Vector2d dv = p - q_best;
  normal = best > 0.0 ? Eigen::Vector2d(dv / best) : Eigen::Vector2d(0.0, 1.0);
  return best;
}

int Intruder::contacts(const Eigen::Vector2d& p, double r, OutlineContact* out) const {
  // Candidates (more than kept: merging may drop some), deepest first after sorting.
  constexpr int kCap = 2 * kMaxGrainContacts;
  OutlineContact cand[kCap];
  int nc = 0;
  auto push = [&](const Eigen::Vector2d& q, double d) {
    if (nc == kCap) return;
    cand[nc++] = {q, (p - q) / d, d};
  };
  const std::size_t m = chain_.size();
  for (std::size_t k = 0; k < m; ++k) {
    const Link& l = chain_[k];
    if ((p - l.centre).squaredNorm() > (l.reach + r) * (l.reach + r)) continue;
    if (!l.arc) {
      const Seg& s = segs_[l.index];
      const Eigen::Vector2d e = s.b - s.a;
      const double t = (p - s.a).dot(e) / e.squaredNorm();
      if (!(t > 0.0 && t < 1.0) || cross(e, p - s.a) >= 0.0) continue;  // outside the span, or on the solid side
      const Eigen::Vector2d q = s.a + t * e;
      const double d = (p - q).norm();
      if (d < r && d > 0.0) push(q, d);
    } else {
      const Arc& a = arcs_[l.index];
      const Eigen::Vector2d rel = p - a.c;
      const double dist = rel.norm();
      if (!(dist > a.r) || dist - a.r >= r) continue;
      const bool full = a.t1 - a.t0 >= 2.0 * kPi * (1.0 - 1e-12);
      if (!full) {
        const double t = unwrap(std::atan2(rel.y(), rel.x()), a.t0);
        if (!(t > a.t0 && t < a.t1)) continue;
      }
      push(a.c + rel * (a.r / dist), dist - a.r);
    }
  }
  for (std::size_t k = 0; k < m; ++k) {
    if (!vertex_convex_[k]) continue;
    const Link& a = chain_[k];
    const Link& c = chain_[(k + 1) % m];
    const Eigen::Vector2d dv = p - a.end;
    if (dv.dot(a.t_end) < 0.0 || dv.dot(c.t_start) > 0.0) continue;  // not in the vertex's outer cone
    const double d = dv.norm();
    if (d < r && d > 0.0) push(a.end, d);
  }
  return detail::merge_contacts(cand, nc, out);
}

void Intruder::world_bounds(Eigen::Vector2d& lo, Eigen::Vector2d& hi) const {
  if (angle == 0.0) {
    lo = position + lo_;
    hi = position + hi_;
    return;
  }
  lo = hi = position + to_world_dir(lo_);
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(hi_.x(), lo_.y()), Eigen::Vector2d(lo_.x(), hi_.y()), hi_}) {
    const Eigen::Vector2d w = position + to_world_dir(c);
    lo = lo.cwiseMin(w);
    hi = hi.cwiseMax(w);
  }
}

Eigen::Vector2d Intruder::to_body(const Eigen::Vector2d& world) const {
  const Eigen::Vector2d d = world - position;
  if (angle == 0.0) return d;
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * d.x() - s * d.y(), s * d.x() + c * d.y()};
}

Eigen::Vector2d Intruder::to_world_dir(const Eigen::Vector2d& b) const {
  if (angle == 0.0) return b;
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * b.x() + s * b.y(), -s * b.x() + c * b.y()};
}

}  // namespace grft::dem
