#include "grft/plane/section.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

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

namespace {

// Exact orientation of (a, b, c) for doubles: the sign of (b - a) x (c - a). Shewchuk's filter
// first (his ccwerrboundA bounds the rounding of the whole double evaluation); where it cannot
// tell, the determinant's 16 exact products (two-sum, fma two-product) summed as an expansion.
void two_sum(double a, double b, double& s, double& e) {
  s = a + b;
  const double bb = s - a;
  e = (a - (s - bb)) + (b - bb);
}

int orient_exact(const Vector2d& a, const Vector2d& b, const Vector2d& c) {
  double p[2][2], q[2][2];  // (b - a) and (c - a) as exact two-term sums: [x|y][hi, lo]
  two_sum(b.x(), -a.x(), p[0][0], p[0][1]);
  two_sum(b.y(), -a.y(), p[1][0], p[1][1]);
  two_sum(c.x(), -a.x(), q[0][0], q[0][1]);
  two_sum(c.y(), -a.y(), q[1][0], q[1][1]);
  double terms[16];
  int n = 0;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      double h = p[0][i] * q[1][j];  // + px qy
      terms[n++] = h;
      terms[n++] = std::fma(p[0][i], q[1][j], -h);
      h = -(p[1][i] * q[0][j]);  // - py qx
      terms[n++] = h;
      terms[n++] = std::fma(-p[1][i], q[0][j], -h);
    }
  // Shewchuk's grow-expansion: e stays a non-overlapping sum in increasing magnitude, so its
  // sign is that of its largest non-zero component.
  double e[17];
  int m = 0;
  for (int k = 0; k < n; ++k) {
    double Q = terms[k];
    for (int i = 0; i < m; ++i) two_sum(Q, e[i], Q, e[i]);
    e[m++] = Q;
  }
  for (int i = m - 1; i >= 0; --i)
    if (e[i] != 0.0) return e[i] > 0 ? 1 : -1;
  return 0;
}

int orient(const Vector2d& a, const Vector2d& b, const Vector2d& c) {
  const double l = (b.x() - a.x()) * (c.y() - a.y()), r = (b.y() - a.y()) * (c.x() - a.x());
  const double det = l - r, bound = 3.3306690738754716e-16 * (std::abs(l) + std::abs(r));
  if (det > bound) return 1;
  if (-det > bound) return -1;
  return orient_exact(a, b, c);
}

// p on the closed segment [a, b], given that the three are collinear.
bool within(const Vector2d& a, const Vector2d& b, const Vector2d& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) && std::min(a.y(), b.y()) <= p.y() &&
         p.y() <= std::max(a.y(), b.y());
}

// Whether the closed segments [a, b] and [c, d] share a point.
bool segments_meet(const Vector2d& a, const Vector2d& b, const Vector2d& c, const Vector2d& d) {
  const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && within(a, b, c)) || (o2 == 0 && within(a, b, d)) || (o3 == 0 && within(c, d, a)) ||
         (o4 == 0 && within(c, d, b));
}

// Whether neighbouring edges (p -> v) and (v -> q) fold back onto each other past v.
bool folds_back(const Vector2d& p, const Vector2d& v, const Vector2d& q) {
  if (orient(p, v, q) != 0) return false;
  const bool px = p.x() != v.x();
  const double s = px ? p.x() - v.x() : p.y() - v.y(), t = px ? q.x() - v.x() : q.y() - v.y();
  return (s > 0) == (t > 0);
}

}  // namespace

std::optional<std::pair<std::size_t, std::size_t>> polygon_self_intersection(const std::vector<Vector2d>& v) {
  const std::size_t n = v.size();
  if (n < 3) return std::nullopt;
  // Edges by their least x; each is tested against those that start before it ends in x.
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  const auto lo_x = [&](std::size_t i) { return std::min(v[i].x(), v[(i + 1) % n].x()); };
  const auto hi_x = [&](std::size_t i) { return std::max(v[i].x(), v[(i + 1) % n].x()); };
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return lo_x(i) < lo_x(j); });
  std::optional<std::pair<std::size_t, std::size_t>> first;
  for (std::size_t ai = 0; ai < n; ++ai) {
    const std::size_t i = order[ai];
    const Vector2d &a = v[i], &b = v[(i + 1) % n];
    for (std::size_t bj = ai + 1; bj < n && lo_x(order[bj]) <= hi_x(i); ++bj) {
      const std::size_t j = order[bj];
      const Vector2d &c = v[j], &d = v[(j + 1) % n];
      if (std::max(a.y(), b.y()) < std::min(c.y(), d.y()) || std::max(c.y(), d.y()) < std::min(a.y(), b.y())) continue;
      bool meet;
      if ((i + 1) % n == j) meet = folds_back(a, b, d);       // j follows i: they share b = c
      else if ((j + 1) % n == i) meet = folds_back(c, a, b);  // i follows j: they share a = d
      else meet = segments_meet(a, b, c, d);
      if (meet) {
        const std::pair<std::size_t, std::size_t> pair(std::min(i, j), std::max(i, j));
        if (!first || pair < *first) first = pair;
      }
    }
  }
  return first;
}

CrossSection CrossSection::polygon(std::vector<Vector2d> v, std::string name) {
  // The messages name the polygon's file when it has one ("shape.txt: polygon ...").
  const std::string who = name == "polygon" ? std::string("polygon") : name + ": polygon";
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!v[i].allFinite())
      throw InputError(who + " vertex " + std::to_string(i + 1) + " has a non-finite coordinate");
  // Drop repeated consecutive vertices, including a closing copy of the first.
  std::vector<Vector2d> u;
  for (const auto& p : v)
    if (u.empty() || p != u.back()) u.push_back(p);
  while (u.size() > 1 && u.front() == u.back()) u.pop_back();
  if (u.size() < 3)
    throw InputError(who + " has " + std::to_string(u.size()) + " distinct vertices; at least 3 are needed");
  double a2 = 0;
  for (std::size_t i = 0; i < u.size(); ++i) {
    const Vector2d& p = u[i];
    const Vector2d& q = u[(i + 1) % u.size()];
    a2 += p.x() * q.y() - q.x() * p.y();
  }
  bool collinear = true;
  for (std::size_t i = 2; i < u.size() && collinear; ++i) collinear = orient(u[0], u[1], u[i]) == 0;
  if (collinear) throw InputError(who + " has zero area (all vertices on one line)");
  if (const auto x = polygon_self_intersection(u)) {
    const auto vertex = [&](std::size_t i) {
      return "(" + format_double(u[i].x()) + ", " + format_double(u[i].y()) + ")";
    };
    const std::size_t n = u.size(), i = x->first, j = x->second;
    throw InputError(who + " outline intersects itself (not simple): edge " + std::to_string(i + 1) + " " + vertex(i) +
                     "-" + vertex((i + 1) % n) + " meets edge " + std::to_string(j + 1) + " " + vertex(j) + "-" +
                     vertex((j + 1) % n) + "; expected one closed loop that neither crosses nor touches itself");
  }
  Vector2d lo = u[0], hi = u[0];
  for (const auto& p : u) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double scale = (hi - lo).norm();
  if (!(std::abs(a2) > 1e-14 * scale * scale))
    throw InputError(who + " has zero area (all vertices on one line?)");
  if (a2 < 0) std::reverse(u.begin(), u.end());
  const Vector2d c = 0.5 * (lo + hi);
  std::vector<Piece> pieces;
  for (std::size_t i = 0; i < u.size(); ++i) pieces.emplace_back(Segment{u[i] - c, u[(i + 1) % u.size()] - c});
  return CrossSection(std::move(name), std::move(pieces));
}

CrossSection CrossSection::from_pieces(std::string name, std::vector<Piece> pieces) {
  require(!pieces.empty(), "a section needs at least one piece");
  const auto ends = [](const Piece& p) {
    if (const auto* s = std::get_if<Segment>(&p)) return std::pair<Vector2d, Vector2d>(s->a, s->b);
    const auto& e = std::get<EllipticArc>(p);
    const auto at = [&](double t) {
      return Vector2d(e.centre.x() + e.rx * std::cos(t), e.centre.y() + e.rz * std::sin(t));
    };
    return std::pair<Vector2d, Vector2d>(at(e.t0), at(e.t1));
  };
  double size = 0;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const std::string which = "section piece " + std::to_string(i + 1);
    if (const auto* s = std::get_if<Segment>(&pieces[i])) {
      require(s->a.allFinite() && s->b.allFinite(), which + ": a segment's ends must be finite");
    } else {
      const auto& e = std::get<EllipticArc>(pieces[i]);
      require(e.centre.allFinite() && std::isfinite(e.rx) && std::isfinite(e.rz) && std::isfinite(e.t0) &&
                  std::isfinite(e.t1),
              which + ": an arc's centre, radii and angles must be finite");
      require(e.rx > 0 && e.rz > 0, which + ": an arc's radii must be positive");
      require(e.t1 > e.t0 && e.t1 - e.t0 <= 2 * kPi + 1e-12, which + ": an arc needs t0 < t1 <= t0 + 2 pi");
    }
    const auto [a, b] = ends(pieces[i]);
    size = std::max({size, a.norm(), b.norm()});
  }
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const Vector2d end = ends(pieces[i]).second, next = ends(pieces[(i + 1) % pieces.size()]).first;
    require((end - next).norm() <= 1e-9 * std::max(size, 1e-300),
            "section piece " + std::to_string(i + 1) + " ends at (" + format_double(end.x()) + ", " +
                format_double(end.y()) + ") but the next starts at (" + format_double(next.x()) + ", " +
                format_double(next.y()) + "): the pieces must join into one closed outline");
  }
  // A closed outline that would still give a wrong force: one that crosses itself (checked
  // exactly for straight pieces, as polygon() does) or runs clockwise (inward normals).
  if (std::all_of(pieces.begin(), pieces.end(), [](const Piece& p) { return std::holds_alternative<Segment>(p); })) {
    std::vector<Vector2d> starts;
    for (const Piece& p : pieces) starts.push_back(std::get<Segment>(p).a);
    if (const auto x = polygon_self_intersection(starts))
      throw InputError("section " + name + ": its outline intersects itself (pieces " + std::to_string(x->first + 1) +
                       " and " + std::to_string(x->second + 1) + " meet); expected one simple closed loop");
  }
  CrossSection cs(std::move(name), std::move(pieces));
  const double a = cs.area();
  if (!(a > 0.0))
    throw InputError("section " + cs.name() + ": the outline must run counter-clockwise (outward normals), but its "
                     "signed area is " + format_double(a) + " m^2");
  return cs;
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
      const auto at = [&](double t) {
        return Vector2d(e.centre.x() + e.rx * std::cos(t), e.centre.y() + e.rz * std::sin(t));
      };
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
