#include "grft/integrate2d.hpp"

#include <cmath>

#include "grft/error.hpp"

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

template <class Medium>
Wrench2D integrate_with(const Medium& medium, const Polygon2& body, const Placement2D& where,
                        const Options2D& opt, std::vector<EdgeForce>* edges) {
  const std::size_t n = body.vertices.size();
  const Vector2d ref = where.reference_world();
  const Vector2d p = opt.moment_point.value_or(ref);
  const double h = where.surface_z;
  Wrench2D w;
  w.point = p;
  if (edges) edges->assign(n, EdgeForce{});
  for (std::size_t i = 0; i < n; ++i) {
    const Vector2d a = body.vertices[i] + ref;
    const Vector2d b = body.vertices[(i + 1) % n] + ref;
    EdgeForce ef;
    ef.a = a;
    ef.b = b;
    ef.alpha = std::nan("");
    const Vector2d e = b - a;
    const double len = e.norm();
    if (len > 0.0) {
      const double nx = e.y() / len, nz = -e.x() / len;  // outward normal (CCW outline)
      ef.leading = nx > opt.grazing_tolerance;
      double da = h - a.y(), db = h - b.y();
      if (ef.leading && (da > 0.0 || db > 0.0)) {
        ef.alpha = std::atan2(nx, -nz);  // in [0, pi] since nx > 0
        // Clip to the submerged part: depth is linear along the edge, zero at the cut.
        Vector2d a1 = a, b1 = b;
        if (da < 0.0) {
          a1 = a + e * (da / (da - db));
          da = 0.0;
        } else if (db < 0.0) {
          b1 = a + e * (da / (da - db));
          db = 0.0;
        }
        const double ls = (b1 - a1).norm();
        const auto k = medium.horizontal_per_depth(ef.alpha);  // N/m^3
        const double depth_integral = ls * 0.5 * (da + db);   // int depth ds (m^2)
        // int (r - p) depth ds for linear depth: ls/6 [A (2 da + db) + B (da + 2 db)]
        const Vector2d R = ls / 6.0 * ((a1 - p) * (2 * da + db) + (b1 - p) * (da + 2 * db));
        ef.submerged = ls;
        ef.Fx = where.length * k[0] * depth_integral;
        ef.Fz = where.length * k[1] * depth_integral;
        ef.My = where.length * cross_y(R, k[0], k[1]);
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

Wrench2D integrate(const Medium2D& medium, const Polygon2& body, const Placement2D& where,
                   const Options2D& opt, std::vector<EdgeForce>* edges) {
  check_placement(where);
  // Messages are built only on failure: this runs once per call, on every vertex.
  if (body.vertices.size() < 2)
    throw InputError("polygon needs at least 2 vertices, got " + std::to_string(body.vertices.size()));
  for (std::size_t i = 0; i < body.vertices.size(); ++i)
    if (!body.vertices[i].allFinite()) throw InputError("polygon vertex " + std::to_string(i + 1) + " is not finite");
  if (opt.moment_point) require(opt.moment_point->allFinite(), "moment point must be finite");
  require(std::isfinite(opt.grazing_tolerance) && opt.grazing_tolerance >= 0.0,
          "grazing tolerance must be a finite number >= 0");
  return std::visit([&](const auto& m) { return integrate_with(m, body, where, opt, edges); }, medium);
}

}  // namespace grft
