#include "grft/media/medium3d.hpp"

#include "grft/angles.hpp"
#include "grft/error.hpp"

#include <cstring>
#include <string>

namespace grft {

namespace {
// The differences to the next node of a tabulated function (0 after the last node), which the
// hot path's linear interpolation reads at the same index as the values.
std::vector<double> differences(const std::vector<double>& v) {
  std::vector<double> d(v.size(), 0.0);
  for (std::size_t i = 0; i + 1 < v.size(); ++i) d[i] = v[i + 1] - v[i];
  return d;
}
}  // namespace

// ------------------------------------------------------------------ plate table, 3D
PlateTable3D::PlateTable3D(const PlateTable& table, int grid) : table_(table) {
  require(grid >= 16, "3D table grid must have at least 16 nodes");
  kf_.resize(grid);
  kz_.resize(grid);
  for (int i = 0; i < grid; ++i) {
    const double p = 2.0 * i / (grid - 1);
    // invert the diamond angle: p <= 1: q = p, tan(alpha) = q / (1 - q); p > 1: mirrored
    const double q = p <= 1.0 ? p : 2.0 - p;
    const double a0 = std::atan2(q, 1.0 - q);
    const double alpha = p <= 1.0 ? a0 : kPi - a0;
    const auto k = table.horizontal_per_depth(alpha);
    const double w = std::sin(alpha) + std::abs(std::cos(alpha));  // >= 1 on [0, pi]
    kf_[i] = k[0] / w;
    kz_[i] = k[1] / w;
  }
  dkf_ = differences(kf_);
  dkz_ = differences(kz_);
  scale_ = (grid - 1) / 2.0;
  last_ = grid - 2;
}

std::array<double, 3> PlateTable3D::stress_exact(const double* n, const double* v) const {
  const double uh = std::hypot(v[0], v[1]);
  if (!(uh > 0)) return {0, 0, 0};
  const double ux = v[0] / uh, uy = v[1] / uh;
  const double a = n[0] * ux + n[1] * uy, m = std::hypot(a, n[2]);
  if (!(m > 0) || a < 0) return {0, 0, 0};
  const double alpha = std::atan2(a / m, -n[2] / m);
  const auto k = table_.horizontal_per_depth(alpha);
  return {m * k[0] * ux, m * k[0] * uy, m * k[1]};
}

// ------------------------------------------------------------------ Treers 2021 speed fractions
namespace {
// Speed-fraction fits of Treers, Cao & Stuart (2021), from the authors' public code.
constexpr double kF1[4] = {0.440850096954369, 3.62263982880971, 1.60910808139526, 0.832324700111401};
constexpr double kF23[4] = {1.99392673405210, 1.61146827229181, 0.973746396532650, 5.81083560370960};
double f1_odd_exact(double x) { return x < 0.0 ? -TreersFractions::f1_exact(-x) : TreersFractions::f1_exact(x); }
}  // namespace

double TreersFractions::f1_exact(double x) {
  return kF1[0] * (std::tanh(kF1[1] * x - kF1[2]) + std::tanh(kF1[2])) / kF1[3];
}
double TreersFractions::f23_exact(double x) {
  return kF23[0] * (std::atanh(kF23[1] * x - kF23[2]) + std::atanh(kF23[2])) / kF23[3];
}
double TreersFractions::f1_slope(double x) {
  const double t = std::tanh(kF1[1] * x - kF1[2]);
  return kF1[0] * kF1[1] * (1.0 - t * t) / kF1[3];
}
double TreersFractions::f23_slope(double x) {
  const double u = kF23[1] * x - kF23[2];
  return kF23[0] * kF23[1] / ((1.0 - u * u) * kF23[3]);
}

std::uint64_t TreersFractions::pack_ends(double lo, double hi) {
  const float a = static_cast<float>(lo), b = static_cast<float>(hi);
  std::uint32_t ua, ub;
  std::memcpy(&ua, &a, sizeof ua);
  std::memcpy(&ub, &b, sizeof ub);
  return static_cast<std::uint64_t>(ua) | (static_cast<std::uint64_t>(ub) << 32);
}

TreersFractions::TreersFractions(int grid) {
  require(grid >= 16, "Treers speed-fraction grid must have at least 16 nodes");
  // f1 odd on [-1, 1]: node j at x = j / (grid - 1) - 1 (exact for these grids), f1(0) = 0.
  const int grid1 = 2 * grid - 1;
  std::vector<double> f1(grid1), f23(grid);
  for (int j = 0; j < grid1; ++j) {
    const double x = double(j) / (grid - 1) - 1.0;
    f1[j] = f1_odd_exact(x);
  }
  for (int i = 0; i < grid; ++i) f23[i] = f23_exact(double(i) / (grid - 1));
  // At the diamond angles q of e2, node j and the next (the last node twice).
  const auto node = [&](int j) {
    const double q = double(std::min(j, grid1 - 1)) / (grid - 1) - 1.0;  // e2 along (1 - |q|, q)
    const double r = std::hypot(1.0 - std::abs(q), q), ex = (1.0 - std::abs(q)) / r, ey = q / r;
    return std::array<double, 2>{f1_odd_exact(ey), f23_exact(ex)};
  };
  for (int j = 0; j < grid1; ++j) {
    const auto a = node(j), b = node(j + 1);
    pq1_.push_back(pack_ends(a[0], b[0]));
    pq23_.push_back(pack_ends(a[1], b[1]));
  }
  for (int j = 0; j < grid1; ++j) p1_.push_back(pack_ends(f1[j], f1[std::min(j + 1, grid1 - 1)]));
  for (int i = 0; i < grid; ++i) p23_.push_back(pack_ends(f23[i], f23[std::min(i + 1, grid - 1)]));
  grid_last_ = grid - 1;
  last1_ = grid1 - 2;
  last23_ = grid - 2;
}

// ------------------------------------------------------------------ Li 2013 via Treers 2021
Li3D::Li3D(const Li2013& law, int grid)
    : law_(law), fr_(grid), clip_(law.tension() == TensionRule::clipped ? 1.0 : 0.0) {
  const Li2013 unit(1.0, law.coefficients());
  alpha_y_ = unit.generic(0.0, 0.0)[0];
}

// ------------------------------------------------------------------ generic table via Treers 2021
Generic3D::Generic3D(const GenericTable& table, int cells, int fraction_grid)
    : table_(table), fr_(fraction_grid), alpha_y_(table.alpha(0.0, 0.0)[0]) {
  require(cells >= 8 && cells % 2 == 0, "Generic3D: cells per angle must be even and at least 8 (" +
                                            std::to_string(cells) + " given)");
  cells_ = cells;
  last_ = cells - 1;
  crease_diagonal_ = table.interpolant() == GenericInterpolant::crease ? last_ : -1;
  half_ = 0.5 * cells;
  // Node values at the diamond angles p = 2 k / cells - 1 (exact in binary), k = 0 .. cells.
  const std::size_t n = static_cast<std::size_t>(cells) + 1;
  std::vector<double> ax(n * n), az(n * n);
  for (std::size_t j = 0; j < n; ++j) {
    const double g = angle_of(2.0 * double(j) / cells - 1.0);
    for (std::size_t i = 0; i < n; ++i) {
      const auto a = table.alpha(angle_of(2.0 * double(i) / cells - 1.0), g);
      ax[j * n + i] = a[0];
      az[j * n + i] = a[1];
    }
  }
  cell_.resize(4 * static_cast<std::size_t>(cells) * cells);
  for (std::size_t j = 0; j + 1 < n; ++j)
    for (std::size_t i = 0; i + 1 < n; ++i) {
      std::uint64_t* c = cell_.data() + 4 * (j * cells + i);
      for (int v = 0; v < 2; ++v) {
        const std::vector<double>& a = v == 0 ? ax : az;
        const double a00 = a[j * n + i], a10 = a[j * n + i + 1], a01 = a[(j + 1) * n + i], a11 = a[(j + 1) * n + i + 1];
        c[2 * v + 0] = TreersFractions::pack_ends(a00, a10 - a00);
        c[2 * v + 1] = TreersFractions::pack_ends(a01 - a00, a11 - a10 - a01 + a00);
      }
    }
  const std::size_t j0 = static_cast<std::size_t>(cells / 2);  // p_gamma = 0
  for (std::size_t i = 0; i < static_cast<std::size_t>(cells); ++i) {
    const std::size_t k = j0 * n + i;
    r_x_.push_back(TreersFractions::pack_ends(ax[k], ax[k + 1]));
    r_z_.push_back(TreersFractions::pack_ends(az[k], az[k + 1]));
  }
}

// ------------------------------------------------------------------ 3D-RFT

const double (&Rft3D::coefficients())[3][20] { return kRft3dCoefficients; }

Rft3D::Rft3D(const Parameters& p) : p_(p) {

  require_positive(p.bulk_density, "3D-RFT bulk density");
  require_positive(p.mu_internal, "3D-RFT internal friction");
  require_non_negative(p.mu_surface, "3D-RFT surface friction");
  require_positive(p.gravity, "gravity");
  const double mu = p.mu_internal;
  xi_n_ = p.bulk_density * p.gravity * (894 * mu * mu * mu - 386 * mu * mu + 89 * mu);
  require(xi_n_ > 0, "3D-RFT xi_n must be positive for the given internal friction");
}

std::array<double, 3> Rft3D::generic(double beta, double gamma, double psi) {
  const double x1 = std::sin(gamma), x2 = std::cos(beta);
  const double x3 = std::cos(psi) * std::cos(gamma) * std::sin(beta) + std::sin(gamma) * std::cos(beta);
  const double T[20] = {1, x1, x2, x3, x1 * x1, x2 * x2, x3 * x3, x1 * x2, x2 * x3, x3 * x1, x1 * x1 * x1,
                        x2 * x2 * x2, x3 * x3 * x3, x1 * x2 * x2, x2 * x1 * x1, x2 * x3 * x3, x3 * x2 * x2,
                        x3 * x1 * x1, x1 * x3 * x3, x1 * x2 * x3};
  double f[3] = {0, 0, 0};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 20; ++k) f[i] += kRft3dCoefficients[i][k] * T[k];
  return {f[0] * std::sin(beta) * std::cos(psi) + f[1] * std::cos(gamma), f[0] * std::sin(beta) * std::sin(psi),
          -f[0] * std::cos(beta) - f[1] * std::sin(gamma) - f[2]};
}

}  // namespace grft
