#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <cmath>

#include "../gsl_support.hpp"
#include "grft/dem/contact.hpp"
#include "grft/error.hpp"

namespace grft::dem {

namespace {
struct OdeParams {
  const ContactLaw* law;
  double m;
};

int rhs(double, const double y[], double dydt[], void* p) {
  const auto* q = static_cast<const OdeParams*>(p);
  dydt[0] = y[1];
  dydt[1] = -normal_force(*q->law, y[0], y[1]) / q->m;
  return GSL_SUCCESS;
}

// Integrates the state y from t0 to t1 (fresh driver: exact restart for the bisection).
void advance(OdeParams& p, double y[2], double t0, double t1, double h0) {
  gsl_odeiv2_system sys{rhs, nullptr, 2, &p};
  gsl_odeiv2_driver* d = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, h0, 1e-12, 1e-12);
  double t = t0;
  const int st = gsl_odeiv2_driver_apply(d, &t, t1, y);
  gsl_odeiv2_driver_free(d);
  detail::gsl_check(st, "collide_ode: gsl_odeiv2_driver_apply");
}
}  // namespace

CollisionResult collide_ode(const ContactLaw& law, double m_eff, double v) {
  detail::gsl_quiet();
  require_positive(m_eff, "effective mass");
  require_positive(v, "impact speed");
  OdeParams p{&law, m_eff};
  const HertzCollision hz = undamped_collision(law, law.k, m_eff, v);
  const double h = hz.duration / 2000.0;  // output step: bracket the separation
  double y[2] = {0.0, v}, t = 0.0, dmax = 0.0;
  for (int k = 0; k < 100000; ++k) {
    double yn[2] = {y[0], y[1]};
    advance(p, yn, t, t + h, h / 10);
    dmax = std::max(dmax, yn[0]);
    if (yn[0] <= 0.0 && t > 0.0) {
      // Bisect [t, t + h] for delta = 0 from the stored state at t.
      double a = 0.0, b = h;
      for (int it = 0; it < 60; ++it) {
        const double m = 0.5 * (a + b);
        double ym[2] = {y[0], y[1]};
        if (m > 0.0) advance(p, ym, t, t + m, std::min(h / 10, m));
        (ym[0] > 0.0 ? a : b) = m;
      }
      double ye[2] = {y[0], y[1]};
      advance(p, ye, t, t + b, std::min(h / 10, b));
      return {-ye[1] / v, t + b, dmax};
    }
    y[0] = yn[0];
    y[1] = yn[1];
    t += h;
  }
  throw NumericalError("collide_ode: no separation within 50 Hertz collision times");
}

}  // namespace grft::dem
