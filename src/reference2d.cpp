#include "grft/reference2d.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_roots.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "grft/error.hpp"
#include "gsl_support.hpp"

namespace grft {

using Eigen::Vector2d;

namespace {

// A piece as r(t), r'(t) on [t0, t1].
struct Param {
  const Piece* piece;
  double t0, t1;
  Vector2d r(double t) const {
    if (const auto* s = std::get_if<Segment>(piece)) return s->a + t * (s->b - s->a);
    const auto& e = std::get<EllipticArc>(*piece);
    return {e.centre.x() + e.rx * std::cos(t), e.centre.y() + e.rz * std::sin(t)};
  }
  Vector2d dr(double t) const {
    if (const auto* s = std::get_if<Segment>(piece)) return s->b - s->a;
    const auto& e = std::get<EllipticArc>(*piece);
    return {-e.rx * std::sin(t), e.rz * std::cos(t)};
  }
};

Param param_of(const Piece& p) {
  if (std::holds_alternative<Segment>(p)) return {&p, 0.0, 1.0};
  const auto& e = std::get<EllipticArc>(p);
  return {&p, e.t0, e.t1};
}

struct Integrand {
  const Medium2D* medium;
  Param par;
  Vector2d offset;  // body -> world
  Vector2d p;       // moment point
  double h, length;
  int component;    // 0 Fx, 1 Fz, 2 My
  double eval(double t) const {
    const Vector2d d = par.dr(t);
    const double speed = d.norm();
    if (!(speed > 0.0)) return 0.0;
    const double nx = d.y() / speed, nz = -d.x() / speed;
    const Vector2d r = par.r(t) + offset;
    const double depth = h - r.y();
    if (!(nx > 0.0) || !(depth > 0.0)) return 0.0;
    const auto k = horizontal_per_depth(*medium, std::atan2(nx, -nz));
    const double wgt = length * depth * speed;
    if (component == 0) return wgt * k[0];
    if (component == 1) return wgt * k[1];
    const Vector2d q = r - p;
    return wgt * (q.y() * k[0] - q.x() * k[1]);
  }
};

double call(double t, void* ctx) { return static_cast<const Integrand*>(ctx)->eval(t); }

}  // namespace

Wrench2D integrate_reference(const Medium2D& medium, const CrossSection& section, const Placement2D& where,
                             const Options2D& opt, const QuadratureOptions& q) {
  require_finite(where.depth, "depth");
  require_positive(where.length, "length");
  require(q.scan_points >= 2 && q.limit >= 10, "quadrature options: scan_points >= 2 and limit >= 10");
  detail::gsl_quiet();
  const Vector2d ref = where.reference_world();
  const Vector2d p = opt.moment_point.value_or(ref);
  const double h = where.surface_z, tol = opt.grazing_tolerance;
  std::unique_ptr<gsl_integration_workspace, void (*)(gsl_integration_workspace*)> ws(
      gsl_integration_workspace_alloc(q.limit), gsl_integration_workspace_free);
  std::unique_ptr<gsl_root_fsolver, void (*)(gsl_root_fsolver*)> solver(
      gsl_root_fsolver_alloc(gsl_root_fsolver_brent), gsl_root_fsolver_free);
  const std::vector<double> kink_list = kinks(medium);
  Wrench2D w;
  w.point = p;
  for (const Piece& piece : section.pieces()) {
    const Param par = param_of(piece);
    // Split the piece where it crosses the free surface (which 0), where its normal turns
    // leading (which 1) and where its plate angle passes a kink of the medium (which 2).
    struct SignCtx {
      const Param* par;
      Vector2d offset;
      double h, tol, kink;
      int which;
    };
    const auto sign_fn = [](double t, void* c) {
      const auto* s = static_cast<const SignCtx*>(c);
      if (s->which == 0) return s->h - (s->par->r(t) + s->offset).y();
      const Vector2d d = s->par->dr(t);
      const double nx = d.y() / d.norm();
      if (s->which == 1) return nx - s->tol;
      return std::atan2(nx, d.x() / d.norm()) - s->kink;  // alpha = atan2(n_x, -n_z), n_z = -d_x/|d|
    };
    const auto root = [&](SignCtx ctx, double a, double b) {
      gsl_function F{+sign_fn, &ctx};
      detail::gsl_check(gsl_root_fsolver_set(solver.get(), &F, a, b), "reference split bracket");
      for (int it = 0; it < 200; ++it) {
        detail::gsl_check(gsl_root_fsolver_iterate(solver.get()), "reference split iteration");
        if (gsl_root_test_interval(gsl_root_fsolver_x_lower(solver.get()), gsl_root_fsolver_x_upper(solver.get()),
                                   1e-15, 0.0) == GSL_SUCCESS)
          break;
      }
      return gsl_root_fsolver_root(solver.get());
    };
    std::vector<double> cuts{par.t0, par.t1};
    const auto t_at = [&](int i) { return par.t0 + (par.t1 - par.t0) * i / q.scan_points; };
    for (int which = 0; which < 2; ++which) {
      const SignCtx ctx{&par, ref, h, tol, 0.0, which};
      double tp = par.t0, fp = sign_fn(tp, const_cast<SignCtx*>(&ctx));
      for (int i = 1; i <= q.scan_points; ++i) {
        const double t = t_at(i), f = sign_fn(t, const_cast<SignCtx*>(&ctx));
        if (f == 0.0) cuts.push_back(t);
        else if (fp != 0.0 && (f > 0.0) != (fp > 0.0)) cuts.push_back(root(ctx, tp, t));
        tp = t;
        fp = f;
      }
    }
    if (!kink_list.empty()) {
      SignCtx ctx{&par, ref, h, tol, 0.0, 2};
      double tp = par.t0, ap = sign_fn(tp, &ctx);
      bool lp = sign_fn(tp, &(ctx.which = 1, ctx)) > 0.0;
      for (int i = 1; i <= q.scan_points; ++i) {
        const double t = t_at(i);
        ctx.which = 2;
        const double a = sign_fn(t, &ctx);
        ctx.which = 1;
        const bool l = sign_fn(t, &ctx) > 0.0;
        if (l && lp && a != ap) {  // alpha is continuous while leading; find kinks strictly between
          const double lo = std::min(a, ap), hi = std::max(a, ap);
          for (auto it = std::upper_bound(kink_list.begin(), kink_list.end(), lo);
               it != kink_list.end() && *it < hi; ++it) {
            SignCtx k{&par, ref, h, tol, *it, 2};
            cuts.push_back(root(k, tp, t));
          }
        }
        tp = t;
        ap = a;
        lp = l;
      }
    }
    std::sort(cuts.begin(), cuts.end());
    for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
      const double lo = cuts[c], hi = cuts[c + 1];
      if (!(hi > lo)) continue;
      Integrand ig{&medium, par, ref, p, h, where.length, 0};
      const double mid = 0.5 * (lo + hi);
      const Vector2d d = par.dr(mid);
      if (!(d.y() / d.norm() > tol) || !(h - (par.r(mid) + ref).y() > 0.0)) continue;
      double out[3];
      for (int comp = 0; comp < 3; ++comp) {
        ig.component = comp;
        gsl_function G{&call, &ig};
        // A purely relative target cannot be met by an integral that cancels to ~0 (a
        // torque about a symmetry point): floor the absolute target at rel_tol * 1e-3 of
        // the integral of |integrand| estimated by one 21-point Kronrod rule.
        double val = 0, err = 0, resabs = 0, resasc = 0;
        gsl_integration_qk21(&G, lo, hi, &val, &err, &resabs, &resasc);
        const double epsabs = std::max(q.abs_tol, q.rel_tol * 1e-3 * resabs);
        const int st = gsl_integration_qag(&G, lo, hi, epsabs, q.rel_tol, q.limit, GSL_INTEG_GAUSS61, ws.get(),
                                           &val, &err);
        detail::gsl_check(st, "reference quadrature on " + section.name());
        out[comp] = val;
      }
      w.Fx += out[0];
      w.Fz += out[1];
      w.My += out[2];
    }
  }
  return w;
}

}  // namespace grft
