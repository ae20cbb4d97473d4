// Quadrature references for the 3D evaluator (see reference3d.hpp).
#include "grft/body/reference3d.hpp"

#include <Eigen/Geometry>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "grft/angles.hpp"
#include "grft/error.hpp"
#include "../gsl_support.hpp"

namespace grft {
namespace {

using Eigen::Vector3d;

struct WorkspaceDeleter {
  void operator()(gsl_integration_workspace* w) const { gsl_integration_workspace_free(w); }
};
using WorkspacePtr = std::unique_ptr<gsl_integration_workspace, WorkspaceDeleter>;

// One adaptive integral over [pts.front(), pts.back()], split at the interior break points in
// pts (the integrand may have kinks or jumps there): QAG with the 61-point Gauss-Kronrod rule on
// each piece. QAG bisects without extrapolation, so kinks the break points do not name (the
// 3D-RFT friction cap, the linear lookup grids of the plate table and of Li's speed fractions,
// Li's steep speed fraction next to the leading boundary) only cost subintervals; QAGS/QAGP's
// epsilon-algorithm extrapolation reports roundoff on them instead. Failures are NumericalError.
double integrate(const std::function<double(double)>& f, std::vector<double> pts, const Quadrature3DOptions& q,
                 gsl_integration_workspace* ws, const char* what, double* err = nullptr) {
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end(), [](double a, double b) { return std::abs(a - b) <= 1e-14; }),
            pts.end());
  gsl_function F;
  F.params = const_cast<std::function<double(double)>*>(&f);
  F.function = [](double x, void* p) { return (*static_cast<const std::function<double(double)>*>(p))(x); };
  double sum = 0;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    double r = 0, e = 0;
    const int st = gsl_integration_qag(&F, pts[i], pts[i + 1], q.abs_tol, q.rel_tol, q.limit, GSL_INTEG_GAUSS61, ws,
                                       &r, &e);
    // Roundoff (GSL_EROUND: bisection stopped reducing the error, at a kink no break point
    // names: the 3D-RFT law turns steeply near grazing) is accepted when GSL's estimate is at most 1e-3 of the integral
    // of |f| over the piece (a 64-point midpoint sum; relative to |f|, not to r, since a component that cancels by
    // symmetry has r ~ 0). The estimates are summed into *err, so a caller sees the reference's own error beside the
    // error it measures with it.
    if (st == GSL_EROUND) {
      double mass = 0;
      for (int k = 0; k < 64; ++k) mass += std::abs(f(pts[i] + (k + 0.5) / 64.0 * (pts[i + 1] - pts[i])));
      mass *= (pts[i + 1] - pts[i]) / 64.0;
      if (e > std::max(q.abs_tol, 1e-3 * mass)) detail::gsl_check(st, what);
    } else {
      detail::gsl_check(st, what);
    }
    sum += r;
    if (err) *err += e;
  }
  if (!std::isfinite(sum)) throw NumericalError(std::string(what) + ": the integral is not finite");
  return sum;
}

// The law's stress per unit depth, times the underside weight where the element faces down
// (the integrals split at n_z = 0), visited once per call.
Vector3d stress(const Medium3D& m, const Vector3d& n, const Vector3d& v, double under) {
  return std::visit(
      [&](const auto& law) {
        const Stress3 s = law.stress(n.x(), n.y(), n.z(), v.x(), v.y(), v.z());
        const double wgt = n.z() < 0.0 ? under : 1.0;
        return Vector3d(wgt * s.x, wgt * s.y, wgt * s.z);  // a Vector3d, not an expression of a temporary
      },
      m);
}
bool inclusive(const Medium3D& m) {
  return std::visit([](const auto& law) { return std::decay_t<decltype(law)>::inclusive; }, m);
}

void check_inputs(const Quadrature3DOptions& q) {
  require(q.rel_tol > 0 && q.abs_tol >= 0 && q.limit >= 10,
          "quadrature options: rel_tol > 0, abs_tol >= 0 and limit >= 10 expected");
  const double w = q.underside_weight.value_or(1.0);
  require(valid_underside_weight(w), "quadrature options: underside_weight in (0, 1] expected");
}

Vector3d unit_velocity(const Vector3d& v) {
  require(v.allFinite(), "velocity must be finite");
  require(v.norm() > 0, "velocity must not be zero (the stress depends on the direction of motion)");
  return v / v.norm();
}

}  // namespace

Vector3d reference_sphere_force(const Medium3D& medium, double radius, double centre_depth, const Vector3d& velocity,
                                const Quadrature3DOptions& q, Vector3d* abs_error) {
  detail::gsl_quiet();
  check_inputs(q);
  const double under = q.underside_weight.value_or(default_underside_weight(medium));  // the evaluator's
  require_positive(radius, "sphere radius");
  require_finite(centre_depth, "sphere centre depth");
  require(centre_depth > -radius, "the sphere must reach into the medium: centre depth > -radius expected");
  const Vector3d vh = unit_velocity(velocity);
  require(std::abs(vh.z()) <= 1e-12, "reference_sphere_force is for horizontal motion (v_z = 0 expected)");
  // n = cos(phi) u + sin(phi) (cos(psi) w + sin(psi) z): u along the motion, w = z x u; the
  // leading hemisphere is phi in [0, pi/2]; depth = d - R sin(phi) sin(psi); dA = R^2 sin(phi).
  const Vector3d u = vh, z = Vector3d::UnitZ(), w = z.cross(u);
  const double R = radius, d = centre_depth;
  WorkspacePtr wo(gsl_integration_workspace_alloc(q.limit)), wi(gsl_integration_workspace_alloc(q.limit));
  if (!wo || !wi) throw NumericalError("reference_sphere_force: cannot allocate GSL workspaces");
  Vector3d out;
  for (int c = 0; c < 3; ++c) {
    const std::function<double(double)> outer = [&](double phi) {
      const double sp = std::sin(phi), cp = std::cos(phi);
      if (sp <= 0.0) return 0.0;
      // Submerged where sin(psi) < t = d / (R sin phi).
      const double t = d / (R * sp);
      std::vector<double> pts;
      if (t >= 1.0) {
        pts = {0.0, kPi, 2 * kPi};
      } else if (t <= -1.0) {
        return 0.0;
      } else {
        const double lo = kPi - std::asin(t), hi = 2 * kPi + std::asin(t);
        pts = {lo, hi};
        for (double k : {kPi, 2 * kPi})  // n_z = 0 inside the band
          if (k > lo && k < hi) pts.push_back(k);
      }
      const std::function<double(double)> inner = [&](double psi) {
        const Vector3d n = cp * u + sp * (std::cos(psi) * w + std::sin(psi) * z);
        const double depth = d - R * n.z();
        return std::max(depth, 0.0) * R * R * sp * stress(medium, n, vh, under)[c];
      };
      return integrate(inner, pts, q, wi.get(), "reference_sphere_force (inner integral)");
    };
    std::vector<double> pts{0.0, kPi / 2};
    if (d > 0 && d < R) pts.push_back(std::asin(d / R));  // where the band starts to close
    double e = 0;
    out[c] = integrate(outer, pts, q, wo.get(), "reference_sphere_force (outer integral)", &e);
    if (abs_error) (*abs_error)[c] = e;
  }
  return out;
}

Vector3d reference_cylinder_force(const Medium3D& medium, double diameter, double length, const Vector3d& axis,
                                  double centre_depth, const Vector3d& velocity, const Quadrature3DOptions& q,
                                  Vector3d* abs_error) {
  detail::gsl_quiet();
  check_inputs(q);
  const double under = q.underside_weight.value_or(default_underside_weight(medium));  // the evaluator's
  require_positive(diameter, "cylinder diameter");
  require_positive(length, "cylinder length");
  require_finite(centre_depth, "cylinder centre depth");
  require(axis.allFinite() && axis.norm() > 0, "cylinder axis must be a finite, non-zero vector");
  const Vector3d a = axis.normalized(), vh = unit_velocity(velocity);
  const double r = diameter / 2, L = length, d = centre_depth;
  const double reach = 0.5 * L * std::abs(a.z()) + r * std::sqrt(std::max(0.0, 1.0 - a.z() * a.z()));
  require(d > reach, "reference_cylinder_force needs the whole cylinder under the surface: centre depth > " +
                         std::to_string(reach) + " m expected");
  // e1 horizontal and normal to the axis (x if the axis is vertical), e2 = a x e1.
  const Vector3d z = Vector3d::UnitZ();
  Vector3d e1 = a.cross(z);
  e1 = e1.norm() > 1e-12 ? Vector3d(e1.normalized()) : Vector3d::UnitX();
  const Vector3d e2 = a.cross(e1);
  const double A = e1.dot(vh), B = e2.dot(vh);
  // Leading part of the side: n(theta) . v > 0 on (theta0 - pi/2, theta0 + pi/2). Motion along
  // the axis: no side element leads for strict laws, all of them for inclusive ones.
  std::vector<double> pts;
  if (std::hypot(A, B) > kLeadTolerance) {
    const double th0 = std::atan2(B, A);
    pts = {th0 - kPi / 2, th0 + kPi / 2};
  } else if (inclusive(medium)) {
    pts = {0.0, 2 * kPi};
  }
  if (!pts.empty() && std::hypot(e1.z(), e2.z()) > 1e-12) {  // the rim n_z = 0: theta* + k pi
    const double ts = std::atan2(-e1.z(), e2.z());
    for (int k = -3; k <= 3; ++k) {
      const double t = ts + k * kPi;
      if (t > pts[0] && t < pts[1]) pts.push_back(t);
    }
  }
  WorkspacePtr ws(gsl_integration_workspace_alloc(q.limit));
  if (!ws) throw NumericalError("reference_cylinder_force: cannot allocate a GSL workspace");
  Vector3d out = Vector3d::Zero();
  for (int c = 0; c < 3; ++c) {
    const std::function<double(double)> side = [&](double th) {
      const Vector3d n = std::cos(th) * e1 + std::sin(th) * e2;
      return r * L * (d - r * n.z()) * stress(medium, n, vh, under)[c];
    };
    double e = 0;
    if (!pts.empty()) out[c] = integrate(side, pts, q, ws.get(), "reference_cylinder_force (side)", &e);
    if (abs_error) (*abs_error)[c] = e;
  }
  for (double s : {1.0, -1.0}) {
    const Vector3d n = s * a;
    if (leads(medium, n.dot(vh))) out += stress(medium, n, vh, under) * (d - s * 0.5 * L * a.z()) * kPi * r * r;
  }
  return out;
}

}  // namespace grft
