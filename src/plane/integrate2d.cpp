#include "grft/plane/integrate2d.hpp"

#include <array>
#include <cmath>

#include "grft/error.hpp"
#include "grft/io.hpp"

namespace grft {

using Eigen::Vector2d;

namespace {
double cross_y(const Vector2d& r, double fx, double fz) { return r.y() * fx - r.x() * fz; }

void check_placement(const Placement2D& w) {
  require_finite(w.depth, "depth");
  require_positive(w.length, "length");
  require_finite(w.surface_z, "free-surface height");
  require_finite(w.x, "horizontal position");
}

// Edge i of the placed polygon: its ends, outward normal (CCW outline) and the part below the
// free surface, clipped exactly (depth is linear along the edge, zero at the cut).
struct PlacedEdge {
  Vector2d a, b, n, a1, b1;
  double len = 0, da = 0, db = 0;  // da, db: depths of a1, b1
  bool submerged = false;
};
PlacedEdge place_edge(const Polygon2& body, std::size_t i, const Vector2d& ref, double h) {
  PlacedEdge E;
  E.a = body.vertices[i] + ref;
  E.b = body.vertices[(i + 1) % body.vertices.size()] + ref;
  const Vector2d e = E.b - E.a;
  E.len = e.norm();
  if (!(E.len > 0.0)) return E;
  E.n = Vector2d(e.y() / E.len, -e.x() / E.len);
  E.da = h - E.a.y();
  E.db = h - E.b.y();
  E.submerged = E.da > 0.0 || E.db > 0.0;
  E.a1 = E.a;
  E.b1 = E.b;
  if (E.da < 0.0) {
    E.a1 = E.a + e * (E.da / (E.da - E.db));
    E.da = 0.0;
  } else if (E.db < 0.0) {
    E.b1 = E.a + e * (E.da / (E.da - E.db));
    E.db = 0.0;
  }
  return E;
}

// A uniform stress per unit depth k (N/m^3) over the straight piece c0 -> c1 with end depths
// z0, z1, times the length l: F = l k int depth ds, and the torque about p of the depth-weighted
// distribution, int (r - p) depth ds = ls/6 [(c0 - p)(2 z0 + z1) + (c1 - p)(z0 + 2 z1)].
void uniform_piece(const std::array<double, 2>& k, const Vector2d& c0, const Vector2d& c1, double z0, double z1,
                   const Vector2d& p, double length, EdgeForce& ef) {
  const double ls = (c1 - c0).norm();
  const double depth_integral = ls * 0.5 * (z0 + z1);  // int depth ds (m^2)
  const Vector2d R = ls / 6.0 * ((c0 - p) * (2 * z0 + z1) + (c1 - p) * (z0 + 2 * z1));
  ef.Fx = length * k[0] * depth_integral;
  ef.Fz = length * k[1] * depth_integral;
  ef.My = length * cross_y(R, k[0], k[1]);
}

// An edge facing down (n_z < 0) carries Options2D::underside_weight of its force.
void underside(const Vector2d& n, const Options2D& opt, EdgeForce& ef) {
  if (n.y() < 0.0) {
    const double w = *opt.underside_weight;  // resolved by integrate()
    ef.Fx *= w;
    ef.Fz *= w;
    ef.My *= w;
  }
}

// The paper's drag along +x: the leading test is n_x > tolerance and k depends on alpha alone.
template <class Medium>
Wrench2D integrate_with(const Medium& medium, const Polygon2& body, const Placement2D& where,
                        const Options2D& opt, std::vector<EdgeForce>* edges) {
  const std::size_t n = body.vertices.size();
  const Vector2d ref = where.reference_world();
  const Vector2d p = opt.moment_point.value_or(ref);
  Wrench2D w;
  w.point = p;
  if (edges) edges->assign(n, EdgeForce{});
  for (std::size_t i = 0; i < n; ++i) {
    const PlacedEdge E = place_edge(body, i, ref, where.surface_z);
    EdgeForce ef;
    ef.a = E.a;
    ef.b = E.b;
    ef.alpha = std::nan("");
    if (E.len > 0.0) {
      ef.leading = E.n.x() > opt.grazing_tolerance;
      if (ef.leading && E.submerged) {
        ef.alpha = std::atan2(E.n.x(), -E.n.y());  // in [0, pi] since n_x > 0
        ef.submerged = (E.b1 - E.a1).norm();
        uniform_piece(medium.horizontal_per_depth(ef.alpha), E.a1, E.b1, E.da, E.db, p, where.length, ef);
        underside(E.n, opt, ef);
        w.Fx += ef.Fx;
        w.Fz += ef.Fz;
        w.My += ef.My;
      }
    }
    if (edges) (*edges)[i] = ef;
  }
  return w;
}

// Gauss-Legendre nodes and weights on [0, 1], kTurningGaussPoints of them.
struct Gauss8 {
  double x[kTurningGaussPoints], w[kTurningGaussPoints];
  Gauss8() {
    static const double xs[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
    static const double ws[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
    for (int i = 0; i < 4; ++i) {
      x[3 - i] = 0.5 * (1.0 - xs[i]);
      x[4 + i] = 0.5 * (1.0 + xs[i]);
      w[3 - i] = w[4 + i] = 0.5 * ws[i];
    }
  }
};

// Any motion: the element's direction gamma and the leading test follow its own velocity.
template <class Medium>
Wrench2D integrate_moving(const Medium& medium, const Polygon2& body, const Placement2D& where, const Options2D& opt,
                          std::vector<EdgeForce>* edges) {
  static const Gauss8 gl;
  const std::size_t n = body.vertices.size();
  const Vector2d ref = where.reference_world();
  const Vector2d p = opt.moment_point.value_or(ref);
  const double h = where.surface_z, tol = opt.grazing_tolerance, L = where.length;
  const auto vel = [&](const Vector2d& q) {
    return Vector2d(opt.velocity.x() + opt.omega * (q.y() - ref.y()), opt.velocity.y() - opt.omega * (q.x() - ref.x()));
  };
  // n . v_hat - tol at a point (negative where the body stands still).
  const auto lead = [&](const Vector2d& nrm, const Vector2d& q) {
    const Vector2d v = vel(q);
    const double s = v.norm();
    return s > 0.0 ? nrm.dot(v) / s - tol : -1.0;
  };
  Wrench2D w;
  w.point = p;
  if (edges) edges->assign(n, EdgeForce{});
  for (std::size_t i = 0; i < n; ++i) {
    const PlacedEdge E = place_edge(body, i, ref, h);
    EdgeForce ef;
    ef.a = E.a;
    ef.b = E.b;
    ef.alpha = std::nan("");
    if (E.len > 0.0) {
      const Vector2d& nrm = E.n;
      const double alpha = std::atan2(nrm.x(), -nrm.y());
      ef.leading = lead(nrm, E.a) > 0.0 || lead(nrm, E.b) > 0.0;
      // The leading part [s0, s1] of the submerged [a1, b1]: n . v is linear along it, so
      // n . v_hat - tol changes sign at most once for tol = 0 (bisection finds it; a
      // translation has none).
      double s0 = 0.0, s1 = 1.0;
      const double f0 = lead(nrm, E.a1), f1 = lead(nrm, E.b1);
      const bool any = E.submerged && (f0 > 0.0 || f1 > 0.0);
      if (any && !(f0 > 0.0 && f1 > 0.0)) {
        double lo = 0.0, hi = 1.0;  // f(lo) and f(hi) of opposite signs
        for (int it = 0; it < 60; ++it) {
          const double mid = 0.5 * (lo + hi);
          ((lead(nrm, E.a1 + (E.b1 - E.a1) * mid) > 0.0) == (f0 > 0.0) ? lo : hi) = mid;
        }
        (f0 > 0.0 ? s1 : s0) = 0.5 * (lo + hi);
      }
      if (any && s1 > s0) {
        ef.alpha = alpha;
        const Vector2d c0 = E.a1 + (E.b1 - E.a1) * s0, c1 = E.a1 + (E.b1 - E.a1) * s1;
        const double z0 = E.da + (E.db - E.da) * s0, z1 = E.da + (E.db - E.da) * s1, ls = (c1 - c0).norm();
        ef.submerged = (E.b1 - E.a1).norm();
        if (opt.omega == 0.0) {  // one direction: the closed form of the +x path, with k(alpha, gamma)
          const Vector2d v = vel(c0);
          uniform_piece(per_depth(medium, alpha, std::atan2(-v.y(), v.x())), c0, c1, z0, z1, p, L, ef);
        } else {
          for (int g = 0; g < kTurningGaussPoints; ++g) {
            const Vector2d q = c0 + (c1 - c0) * gl.x[g];
            const Vector2d v = vel(q);
            if (!(v.squaredNorm() > 0.0)) continue;
            const auto k = per_depth(medium, alpha, std::atan2(-v.y(), v.x()));
            const double wd = L * ls * gl.w[g] * (z0 + (z1 - z0) * gl.x[g]);
            ef.Fx += wd * k[0];
            ef.Fz += wd * k[1];
            ef.My += wd * cross_y(q - p, k[0], k[1]);
          }
        }
        underside(nrm, opt, ef);
        w.Fx += ef.Fx;
        w.Fz += ef.Fz;
        w.My += ef.My;
      }
    }
    if (edges) (*edges)[i] = ef;
  }
  return w;
}
}  // namespace

Wrench2D Wrench2D::about(const Vector2d& q) const {
  Wrench2D r = *this;
  r.My = My + cross_y(point - q, Fx, Fz);
  r.point = q;
  return r;
}

Options2D resolve_underside(const Medium2D& medium, Options2D opt) {
  if (!opt.underside_weight) {
    opt.underside_weight = default_underside_weight(medium);
    return opt;
  }
  const double w = *opt.underside_weight;
  require(valid_underside_weight(w),
          "the underside weight must be in (0, 1] (1: the plain sum), got " + format_double(w));
  return opt;
}

Wrench2D integrate(const Medium2D& medium, const Polygon2& body, const Placement2D& where,
                   const Options2D& opt_in, std::vector<EdgeForce>* edges) {
  const Options2D opt = resolve_underside(medium, opt_in);
  check_placement(where);
  // Messages are built only on failure: this runs once per call, on every vertex.
  if (body.vertices.size() < 2)
    throw InputError("polygon needs at least 2 vertices, got " + std::to_string(body.vertices.size()));
  for (std::size_t i = 0; i < body.vertices.size(); ++i)
    if (!body.vertices[i].allFinite()) throw InputError("polygon vertex " + std::to_string(i + 1) + " is not finite");
  if (opt.moment_point) require(opt.moment_point->allFinite(), "moment point must be finite");
  require(std::isfinite(opt.grazing_tolerance) && opt.grazing_tolerance >= 0.0,
          "grazing tolerance must be a finite number >= 0");
  require(opt.velocity.allFinite() && std::isfinite(opt.omega), "the motion (velocity, omega) must be finite");
  require(opt.velocity.squaredNorm() > 0.0 || opt.omega != 0.0, "the body does not move (velocity 0 and omega 0)");
  if (opt.horizontal_drag())
    return std::visit([&](const auto& m) { return integrate_with(m, body, where, opt, edges); }, medium);
  if (!any_direction(medium))
    require(opt.omega == 0.0 && opt.velocity.y() == 0.0,
            "a plate table holds horizontal drag only (velocity (" + format_double(opt.velocity.x()) + ", " +
                format_double(opt.velocity.y()) + ") m/s, omega " + format_double(opt.omega) +
                " rad/s asked): use li2013 or a generic table (grft dem generic-sweep) for other motions");
  return std::visit([&](const auto& m) { return integrate_moving(m, body, where, opt, edges); }, medium);
}

}  // namespace grft
