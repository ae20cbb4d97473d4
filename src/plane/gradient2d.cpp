#include "grft/plane/gradient2d.hpp"

#include <cmath>

#include "grft/error.hpp"

namespace grft {

using Eigen::Matrix2d;
using Eigen::Vector2d;

ForceGradient2D integrate_gradient(const PlateTable& table, const Polygon2& body, const Placement2D& where,
                                   double grazing_tolerance) {
  ForceGradient2D g;
  Options2D opt;
  opt.grazing_tolerance = grazing_tolerance;
  g.wrench = integrate(Medium2D(table), body, where, opt);  // the value, and every input check
  const std::size_t n = body.vertices.size();
  g.dF_dvertex.assign(n, Matrix2d::Zero());
  const Vector2d ref = where.reference_world();
  const double h = where.surface_z, l = where.length;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    const Vector2d a = body.vertices[i] + ref, b = body.vertices[j] + ref, e = b - a;
    const double len = e.norm();
    if (!(len > 0.0) || !(e.y() / len > grazing_tolerance)) continue;  // not leading (n_x = e_z / |e|)
    const double da = h - a.y(), db = h - b.y();
    if (!(da > 0.0 || db > 0.0)) continue;  // dry
    const double alpha = std::atan2(e.y(), e.x());
    const auto k = table.horizontal_per_depth(alpha);
    const auto dk = table.horizontal_per_depth_derivative(alpha);
    const Vector2d kv(k[0], k[1]), dkv(dk[0], dk[1]);
    // I and its partial derivatives in |e|, d_a, d_b.
    double I, dI_dlen, dI_dda, dI_ddb;
    if (da >= 0.0 && db >= 0.0) {
      I = len * 0.5 * (da + db);
      dI_dlen = 0.5 * (da + db);
      dI_dda = dI_ddb = 0.5 * len;
    } else if (da > 0.0) {  // b dry
      const double q = da - db;
      I = len * da * da / (2 * q);
      dI_dlen = da * da / (2 * q);
      dI_dda = len * (2 * da * q - da * da) / (2 * q * q);
      dI_ddb = len * da * da / (2 * q * q);
    } else {  // a dry
      const double q = db - da;
      I = len * db * db / (2 * q);
      dI_dlen = db * db / (2 * q);
      dI_ddb = len * (2 * db * q - db * db) / (2 * q * q);
      dI_dda = len * db * db / (2 * q * q);
    }
    // Gradients with respect to b's (x, z); a's follow with the signs of e = b - a.
    const Vector2d dalpha_db = Vector2d(-e.y(), e.x()) / (len * len);
    const Vector2d dlen_db = e / len;
    const Vector2d dI_db = dI_dlen * dlen_db + Vector2d(0.0, -dI_ddb);   // d_b = h - b_z
    const Vector2d dI_da = -dI_dlen * dlen_db + Vector2d(0.0, -dI_dda);
    // dF/dp = l (k' I dalpha/dp^T + k dI/dp^T): a 2x2 block per vertex.
    g.dF_dvertex[j] += l * (dkv * I * dalpha_db.transpose() + kv * dI_db.transpose());
    g.dF_dvertex[i] += l * (-dkv * I * dalpha_db.transpose() + kv * dI_da.transpose());
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Vector2d r = body.vertices[i];  // from the reference point
    g.dF_ddepth -= g.dF_dvertex[i].col(1);  // deeper: every z goes down
    g.dF_dpitch += g.dF_dvertex[i] * Vector2d(-r.y(), r.x());
  }
  return g;
}

}  // namespace grft
