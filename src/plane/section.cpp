#include "grft/plane/section.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "grft/angles.hpp"
#include "grft/error.hpp"
#include "grft/io.hpp"

namespace grft {

using Eigen::Vector2d;

CrossSection::CrossSection(std::string name, std::vector<Piece> pieces)
    : name_(std::move(name)), pieces_(std::move(pieces)) {}

CrossSection CrossSection::cylinder(double diameter) {
  require_positive(diameter, "cylinder diameter");
  const double r = diameter / 2;
  return CrossSection("cylinder", {EllipticArc{{0, 0}, r, r, -kPi / 2, 3 * kPi / 2}});
}

CrossSection CrossSection::ellipse(double width, double height) {
  require_positive(width, "ellipse width");
  require_positive(height, "ellipse height");
  return CrossSection("ellipse", {EllipticArc{{0, 0}, width / 2, height / 2, -kPi / 2, 3 * kPi / 2}});
}

CrossSection CrossSection::square(double side) {
  require_positive(side, "square side");
  const double h = side / 2;
  const Vector2d p0(h, -h), p1(h, h), p2(-h, h), p3(-h, -h);
  return CrossSection("square", {Segment{p0, p1}, Segment{p1, p2}, Segment{p2, p3}, Segment{p3, p0}});
}

CrossSection CrossSection::half_cylinder(double diameter, bool curved_side_up) {
  require_positive(diameter, "half-cylinder diameter");
  const double r = diameter / 2, q = diameter / 4;  // bounding box is D x D/2, centred
  if (curved_side_up)
    return CrossSection("half-cylinder", {EllipticArc{{0, -q}, r, r, 0.0, kPi}, Segment{{-r, -q}, {r, -q}}});
  return CrossSection("half-cylinder-flipped", {EllipticArc{{0, q}, r, r, kPi, 2 * kPi}, Segment{{r, q}, {-r, q}}});
}

CrossSection CrossSection::plate(double width, double thickness, double alpha) {
  require_positive(width, "plate width");
  require_non_negative(thickness, "plate thickness");
  require_finite(alpha, "plate angle");
  require(alpha >= 0.0 && alpha <= kPi,
          "plate angle must be in [0, 180] degrees, got " + format_double(rad2deg(alpha)));
  const Vector2d t(std::cos(alpha), std::sin(alpha)), n(std::sin(alpha), -std::cos(alpha));
  const Vector2d ht = 0.5 * width * t, hn = 0.5 * thickness * n;
  if (thickness == 0.0) return CrossSection("plate", {Segment{-ht, ht}, Segment{ht, -ht}});
  const Vector2d A = -ht + hn, B = ht + hn, C = ht - hn, D = -ht - hn;
  return CrossSection("plate", {Segment{A, B}, Segment{B, C}, Segment{C, D}, Segment{D, A}});
}

CrossSection CrossSection::polygon(std::vector<Vector2d> v, std::string name) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!v[i].allFinite())
      throw InputError("polygon vertex " + std::to_string(i + 1) + " has a non-finite coordinate");
  // Drop repeated consecutive vertices, including a closing copy of the first.
  std::vector<Vector2d> u;
  for (const auto& p : v)
    if (u.empty() || p != u.back()) u.push_back(p);
  while (u.size() > 1 && u.front() == u.back()) u.pop_back();
  if (u.size() < 3)
    throw InputError("polygon has " + std::to_string(u.size()) + " distinct vertices; at least 3 are needed");
  double a2 = 0;
  for (std::size_t i = 0; i < u.size(); ++i) {
    const Vector2d& p = u[i];
    const Vector2d& q = u[(i + 1) % u.size()];
    a2 += p.x() * q.y() - q.x() * p.y();
  }
  Vector2d lo = u[0], hi = u[0];
  for (const auto& p : u) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double scale = (hi - lo).norm();
  if (!(std::abs(a2) > 1e-14 * scale * scale))
    throw InputError("polygon has zero area (all vertices on one line?)");
  if (a2 < 0) std::reverse(u.begin(), u.end());
  const Vector2d c = 0.5 * (lo + hi);
  std::vector<Piece> pieces;
  for (std::size_t i = 0; i < u.size(); ++i) pieces.emplace_back(Segment{u[i] - c, u[(i + 1) % u.size()] - c});
  return CrossSection(std::move(name), std::move(pieces));
}

bool CrossSection::is_polygonal() const {
  return std::all_of(pieces_.begin(), pieces_.end(), [](const Piece& p) { return std::holds_alternative<Segment>(p); });
}

double CrossSection::area() const {
  double a = 0;  // Green: area = closed integral of x dz, counter-clockwise
  for (const auto& p : pieces_) {
    if (const auto* s = std::get_if<Segment>(&p)) {
      a += 0.5 * (s->a.x() + s->b.x()) * (s->b.y() - s->a.y());
    } else {
      const auto& e = std::get<EllipticArc>(p);
      a += e.centre.x() * e.rz * (std::sin(e.t1) - std::sin(e.t0)) +
           e.rx * e.rz * (0.5 * (e.t1 - e.t0) + 0.25 * (std::sin(2 * e.t1) - std::sin(2 * e.t0)));
    }
  }
  return a;
}

std::pair<Vector2d, Vector2d> CrossSection::bounds() const {
  const double inf = std::numeric_limits<double>::infinity();
  Vector2d lo(inf, inf), hi(-inf, -inf);
  const auto add = [&](const Vector2d& q) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  };
  for (const auto& p : pieces_) {
    if (const auto* s = std::get_if<Segment>(&p)) {
      add(s->a);
      add(s->b);
    } else {
      const auto& e = std::get<EllipticArc>(p);
      const auto at = [&](double t) { return Vector2d(e.centre.x() + e.rx * std::cos(t), e.centre.y() + e.rz * std::sin(t)); };
      add(at(e.t0));
      add(at(e.t1));
      for (int k = -4; k <= 8; ++k) {  // axis extremes at multiples of pi/2 inside the arc
        const double t = k * kPi / 2;
        if (t > e.t0 && t < e.t1) add(at(t));
      }
    }
  }
  return {lo, hi};
}

Polygon2 CrossSection::discretise(int segments_per_turn) const {
  require(segments_per_turn >= 3, "resolution must be at least 3 segments per turn, got " +
                                      std::to_string(segments_per_turn));
  require(segments_per_turn <= 10000000, "resolution must be at most 1e7 segments per turn, got " +
                                             std::to_string(segments_per_turn));
  Polygon2 poly;
  for (const auto& p : pieces_) {
    if (const auto* s = std::get_if<Segment>(&p)) {
      poly.vertices.push_back(s->a);
    } else {
      const auto& e = std::get<EllipticArc>(p);
      const double span = e.t1 - e.t0;
      const int m = std::max(1, static_cast<int>(std::ceil(segments_per_turn * span / (2 * kPi) - 1e-9)));
      for (int k = 0; k < m; ++k) {
        const double t = e.t0 + span * k / m;
        poly.vertices.emplace_back(e.centre.x() + e.rx * std::cos(t), e.centre.y() + e.rz * std::sin(t));
      }
    }
  }
  return poly;
}

}  // namespace grft
