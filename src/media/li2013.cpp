#include "grft/media/li2013.hpp"

#include <cmath>

#include "grft/angles.hpp"
#include "grft/error.hpp"
#include "grft/io.hpp"

namespace grft {

Li2013Coefficients Li2013Coefficients::generic() {
  return {0.206, 0.169, 0.212, 0.358, 0.055, -0.124, 0.253, 0.007, 0.088};
}

Li2013::Li2013(double zeta, const Li2013Coefficients& c, TensionRule tension) : zeta_(zeta), c_(c), tension_(tension) {
  require_positive(zeta, "Li 2013 zeta (N/m^3)");
  for (double v : {c.A00, c.A10, c.B11, c.B01, c.Bm11, c.C11, c.C01, c.Cm11, c.D10})
    require_finite(v, "Li 2013 coefficient");
}

namespace {
double wrap_pi(double x) {  // into (-pi, pi]
  x = std::remainder(x, 2.0 * kPi);
  return x <= -kPi ? x + 2.0 * kPi : x;
}
}  // namespace

double fold_generic(double& beta, double& gamma) {
  double g = wrap_pi(gamma), b = beta, sx = 1.0;
  if (g > kPi / 2) {
    g = kPi - g;
    b = -b;
    sx = -1.0;
  } else if (g < -kPi / 2) {
    g = -kPi - g;
    b = -b;
    sx = -1.0;
  }
  beta = std::remainder(b, kPi);  // into [-pi/2, pi/2]
  gamma = g;
  return sx;
}

std::array<double, 2> Li2013::generic(double beta, double gamma) const {
  double b = beta, g = gamma;
  const double sx = fold_generic(b, g);
  const double az = c_.A00 + c_.A10 * std::cos(2 * b) + c_.B11 * std::sin(2 * b + g) + c_.B01 * std::sin(g) +
                    c_.Bm11 * std::sin(g - 2 * b);
  const double ax = c_.C11 * std::cos(2 * b + g) + c_.C01 * std::cos(g) + c_.Cm11 * std::cos(g - 2 * b) +
                    c_.D10 * std::sin(2 * b);
  return {sx * ax, az};
}

std::array<double, 2> apply_tension_rule(TensionRule rule, double alpha, std::array<double, 2> f) {
  if (rule == TensionRule::allowed) return f;
  const double nx = std::sin(alpha), nz = -std::cos(alpha), fn = f[0] * nx + f[1] * nz;
  if (fn > 0.0) {
    f[0] -= fn * nx;
    f[1] -= fn * nz;
  }
  return f;
}

std::array<double, 2> Li2013::per_depth(double alpha, double gamma) const {
  const auto a = generic(alpha, gamma);
  return apply_tension_rule(tension_, alpha, {-zeta_ * a[0], zeta_ * a[1]});
}

std::array<double, 2> Li2013::horizontal_per_depth(double alpha) const { return per_depth(alpha, 0.0); }

PlateTable Li2013::to_table(double depth_m, double step_deg) const {
  require_positive(depth_m, "Li 2013 table depth_m");
  std::vector<PlateRow> rows;
  for (const double a_deg : alpha_grid_deg(step_deg, "Li 2013 table step_deg")) {
    const double a = deg2rad(a_deg);
    const auto k = horizontal_per_depth(a);
    const double fx = k[0] * depth_m, fz = k[1] * depth_m, sa = std::sin(a), ca = std::cos(a);
    rows.push_back({a_deg, -fx * sa + fz * ca, fx * ca + fz * sa, std::nan(""), std::nan("")});
  }
  TableMetadata m;
  m.set("source", "li2013");
  m.set("depth_m", format_double(depth_m));
  m.set("model", "Li, Zhang & Goldman 2013 generic coefficients, horizontal motion (gamma = 0)");
  m.set("zeta_N_m3", format_double(zeta_));
  m.set("step_deg", format_double(step_deg));
  m.set("tension", tension_name(tension_));
  return PlateTable(std::move(rows), std::move(m));
}

}  // namespace grft
