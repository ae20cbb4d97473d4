#include "grft/media/wedge_model.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include "grft/angles.hpp"
#include "grft/error.hpp"
#include "grft/io.hpp"
#include "../gsl_support.hpp"
#include "interp.hpp"

#ifndef GRFT_VERSION
#define GRFT_VERSION "unknown"
#endif

namespace grft {

namespace {
constexpr double kPD = 3.2e-3;  // the paper's particle diameter (m)
constexpr double kScanStepRad = deg2rad(0.05);
constexpr double kRootTolRad = 1e-12;
}  // namespace

WedgeParameters WedgeParameters::ding2011() {
  return {5.7, deg2rad(44.0), deg2rad(13.0), deg2rad(97.0), 31.3 * kPD, 7.94 * kPD, 12.5 * kPD, 0.27};
}

double default_mu_eff(double alpha, double mu_pi) {
  const double a = rad2deg(alpha);
  const double s = mu_pi / 67.5;  // slope at 60 degrees, per degree
  const auto hermite = [](double t, double h, double y0, double y1, double m0, double m1) {
    const double t2 = t * t, t3 = t2 * t;
    return (2 * t3 - 3 * t2 + 1) * y0 + (t3 - 2 * t2 + t) * h * m0 + (-2 * t3 + 3 * t2) * y1 +
           (t3 - t2) * h * m1;
  };
  if (a <= 0.0) return -mu_pi;
  if (a < 60.0) return hermite(a / 60.0, 60.0, -mu_pi, 0.0, 0.0, s);
  if (a < 135.0) return hermite((a - 60.0) / 75.0, 75.0, 0.0, mu_pi, s, 0.0);
  return mu_pi;
}

MuEffFunction mu_eff_from_table(const PlateTable& table) {
  std::vector<double> x, y;
  for (const auto& r : table.rows())
    if (r.sigma_Pa > 0.0) {
      x.push_back(deg2rad(r.alpha_deg));
      y.push_back(r.tau_Pa / r.sigma_Pa);
    }
  if (x.size() < 3)
    throw InputError("mu_eff from a table needs at least 3 rows with sigma > 0, the table has " +
                     std::to_string(x.size()));
  auto f = std::make_shared<detail::SteffenInterp>(std::move(x), std::move(y));
  return [f](double alpha) { return (*f)(std::clamp(alpha, f->x_min(), f->x_max())); };
}

WedgeModel::WedgeModel(const WedgeParameters& p, MuEffFunction mu_eff)
    : p_(p), mu_(std::move(mu_eff)), default_mu_(!mu_) {
  require_positive(p.c_N, "wedge c_N");
  require_positive(p.plate_length_m, "wedge plate_length_m");
  require_positive(p.plate_width_m, "wedge plate_width_m");
  require_positive(p.depth_m, "wedge depth_m");
  require_non_negative(p.mu_pi, "wedge mu_pi");
  require_finite(p.flow_angle, "wedge flow_angle");
  require_finite(p.repose_angle, "wedge repose_angle");
  require_finite(p.alpha_vp, "wedge alpha_vp");
  require(p.flow_angle > 0.0 && p.flow_angle < kPi / 2,
          "wedge flow_angle (psi) must be in (0, 90) degrees, got " + format_double(rad2deg(p.flow_angle)));
  require(p.repose_angle >= 0.0 && p.repose_angle < kPi / 2,
          "wedge repose_angle must be in [0, 90) degrees, got " + format_double(rad2deg(p.repose_angle)));
  require(p.alpha_vp > 0.0 && p.alpha_vp <= kPi,
          "wedge alpha_vp must be in (0, 180] degrees, got " + format_double(rad2deg(p.alpha_vp)));
  if (default_mu_) {
    const double mu_pi = p.mu_pi;
    mu_ = [mu_pi](double a) { return default_mu_eff(a, mu_pi); };
  }
  // Scan [0, pi] for angles with a denominator <= 0 and bracket their edges.
  detail::gsl_quiet();
  const double vp_const = std::sin(p_.alpha_vp - std::atan(mu_(p_.alpha_vp)) - p_.flow_angle - p_.repose_angle);
  const double vp_num = std::sin(p_.alpha_vp - std::atan(mu_(p_.alpha_vp)) - p_.repose_angle);
  double scan_from = 0.0;
  if (!(vp_const > 0.0) || !(vp_num > 0.0)) {
    invalid_.push_back({0.0, p_.alpha_vp,
                        "regime VP: sin(alpha_vp - beta' - psi - gamma) = " + format_double(vp_const) +
                            " and sin(alpha_vp - beta' - gamma) = " + format_double(vp_num) +
                            " must both be > 0"});
    scan_from = p_.alpha_vp;
  }
  std::unique_ptr<gsl_root_fsolver, void (*)(gsl_root_fsolver*)> solver(
      gsl_root_fsolver_alloc(gsl_root_fsolver_brent), gsl_root_fsolver_free);
  auto refine = [&](double a, double b) {  // root of the denominator in [a, b], same regime
    struct Ctx { const WedgeModel* m; } ctx{this};
    gsl_function F;
    F.function = [](double x, void* c) { return static_cast<Ctx*>(c)->m->denominator(x); };
    F.params = &ctx;
    detail::gsl_check(gsl_root_fsolver_set(solver.get(), &F, a, b), "wedge validity root bracket");
    for (int it = 0; it < 200; ++it) {
      detail::gsl_check(gsl_root_fsolver_iterate(solver.get()), "wedge validity root iteration");
      const double lo = gsl_root_fsolver_x_lower(solver.get()), hi = gsl_root_fsolver_x_upper(solver.get());
      if (gsl_root_test_interval(lo, hi, kRootTolRad, 0.0) == GSL_SUCCESS) break;
    }
    return gsl_root_fsolver_root(solver.get());
  };
  // Walk each regime separately (the denominator jumps at alpha_vp).
  const auto scan = [&](double lo, double hi, bool hi_inclusive, const char* reason) {
    if (!(hi > lo)) return;
    const int n = std::max(1, static_cast<int>(std::ceil((hi - lo) / kScanStepRad)));
    double prev_x = lo, prev_d = denominator(lo);
    double start = prev_d > 0.0 ? -1.0 : lo;  // start of the current invalid run, or -1
    for (int i = 1; i <= n; ++i) {
      double x = lo + (hi - lo) * i / n;
      if (i == n && !hi_inclusive) x = std::nextafter(hi, lo);
      const double d = denominator(x);
      if ((prev_d > 0.0) != (d > 0.0)) {
        const double r = (prev_d != 0.0 && d != 0.0) ? refine(prev_x, x) : (d == 0.0 ? x : prev_x);
        if (d > 0.0) {
          invalid_.push_back({start, r, reason});
          start = -1.0;
        } else {
          start = r;
        }
      }
      prev_x = x;
      prev_d = d;
    }
    if (start >= 0.0) invalid_.push_back({start, hi, reason});
  };
  if (scan_from < p_.alpha_vp)
    scan(0.0, p_.alpha_vp, false, "regime VP: sin(alpha - beta - gamma) <= 0");
  scan(p_.alpha_vp, kPi, true, "regime P: sin(alpha - beta - psi - gamma) <= 0");
}

double WedgeModel::denominator(double alpha) const {
  const double beta = std::atan(mu_(alpha));
  if (regime(alpha) == Regime::P) return std::sin(alpha - beta - p_.flow_angle - p_.repose_angle);
  return std::sin(alpha - beta - p_.repose_angle);
}

bool WedgeModel::valid_at(double alpha) const {
  if (!(alpha >= 0.0 && alpha <= kPi)) return false;
  for (const auto& iv : invalid_)
    if (alpha >= iv.lo && alpha <= iv.hi) return false;
  return denominator(alpha) > 0.0;
}

std::string WedgeModel::validity_report() const {
  if (invalid_.empty()) return "wedge model valid on [0, 180] deg";
  std::ostringstream s;
  s.precision(6);
  s << "wedge model invalid on";
  for (std::size_t i = 0; i < invalid_.size(); ++i)
    s << (i ? ";" : "") << " [" << rad2deg(invalid_[i].lo) << ", " << rad2deg(invalid_[i].hi)
      << "] deg (" << invalid_[i].reason << ")";
  return s.str();
}

double WedgeModel::weight(double alpha) const {
  // sin(pi - a) for a > pi/2 makes W exactly 0 at 180 degrees (sin(pi) rounds to 1.2e-16).
  return p_.c_N * std::sin(alpha <= kPi / 2 ? alpha : kPi - alpha);
}

double WedgeModel::mu_eff(double alpha) const { return mu_(alpha); }

double WedgeModel::sigma(double alpha) const {
  if (!(alpha >= 0.0 && alpha <= kPi))
    throw DomainError("wedge model asked at alpha = " + format_double(rad2deg(alpha)) +
                      " deg; it is defined on [0, 180]");
  if (!valid_at(alpha))
    throw DomainError("wedge model not valid at alpha = " + format_double(rad2deg(alpha)) +
                      " deg for these parameters: " + validity_report());
  const double psi = p_.flow_angle, g = p_.repose_angle;
  const double beta = std::atan(mu_(alpha));
  const double scale = weight(alpha) / (p_.plate_length_m * p_.plate_width_m) * std::cos(beta) * std::sin(psi + g);
  double s;
  if (regime(alpha) == Regime::P) {
    s = scale / std::sin(alpha - beta - psi - g);
  } else {
    const double bp = std::atan(mu_(p_.alpha_vp));
    s = scale / std::sin(p_.alpha_vp - bp - psi - g) * std::sin(p_.alpha_vp - bp - g) / std::sin(alpha - beta - g);
  }
  if (!std::isfinite(s))
    throw DomainError("wedge model sigma is not finite at alpha = " + format_double(rad2deg(alpha)) +
                      " deg (a denominator underflowed)");
  return std::max(0.0, s);  // W = c sin(alpha) is 0 (or -1e-16 by rounding) only at 0 and 180
}

double WedgeModel::tau(double alpha) const { return mu_(alpha) * sigma(alpha); }

PlateTable WedgeModel::to_table(double step_deg) const {
  const std::vector<double> grid = alpha_grid_deg(step_deg, "wedge table step_deg");
  if (!invalid_.empty()) throw DomainError("cannot tabulate: " + validity_report());
  std::vector<PlateRow> rows;
  const double nan = std::nan("");
  for (const double a_deg : grid) {
    const double a = deg2rad(a_deg);
    rows.push_back({a_deg, sigma(a), tau(a), nan, nan});
  }
  TableMetadata m;
  m.set("source", "wedge");
  m.set("depth_m", format_double(p_.depth_m));
  m.set("model", "Ding, Gravish & Goldman 2011 wedge force balance (regimes VP and P)");
  m.set("c_N", format_double(p_.c_N));
  m.set("flow_angle_deg", format_double(rad2deg(p_.flow_angle)));
  m.set("repose_angle_deg", format_double(rad2deg(p_.repose_angle)));
  m.set("alpha_vp_deg", format_double(rad2deg(p_.alpha_vp)));
  m.set("plate_length_m", format_double(p_.plate_length_m));
  m.set("plate_width_m", format_double(p_.plate_width_m));
  m.set("mu_eff", default_mu_ ? "default curve, mu_pi = " + format_double(p_.mu_pi) : "user-supplied function");
  m.set("step_deg", format_double(step_deg));
  m.set("generator", std::string("grft ") + GRFT_VERSION + " WedgeModel::to_table");
  return PlateTable(std::move(rows), std::move(m));
}

}  // namespace grft
