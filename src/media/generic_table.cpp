#include "grft/media/generic_table.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "grft/angles.hpp"
#include "grft/error.hpp"
#include "grft/io.hpp"
#include "grft/media/li2013.hpp"
#include "table_csv.hpp"

namespace grft {

namespace {
const char* const kKnownSources[] = {"dem", "li2013", "experiment", "file"};
constexpr double kGridToleranceDeg = 1e-9;  // ends at +-90 and the beta grid's symmetry

// The slope at the middle of three nodes: the derivative of the parabola through them.
double three_point_slope(double x0, double y0, double x1, double y1, double x2, double y2) {
  const double h0 = x1 - x0, h1 = x2 - x1;
  return (h0 * (y2 - y1) / h1 + h1 * (y1 - y0) / h0) / (h0 + h1);
}

// Cubic Hermite on [x0, x1] with values y and slopes m, at x.
double hermite(double x0, double x1, double y0, double y1, double m0, double m1, double x) {
  const double h = x1 - x0, t = (x - x0) / h, t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * y0 + (t3 - 2 * t2 + t) * h * m0 + (-2 * t3 + 3 * t2) * y1 + (t3 - t2) * h * m1;
}
// Its derivative in x.
double hermite_slope(double x0, double x1, double y0, double y1, double m0, double m1, double x) {
  const double h = x1 - x0, t = (x - x0) / h, t2 = t * t;
  return ((6 * t2 - 6 * t) * y0 + (3 * t2 - 4 * t + 1) * h * m0 + (-6 * t2 + 6 * t) * y1 + (3 * t2 - 2 * t) * h * m1) /
         h;
}
}  // namespace

struct GenericTable::Impl {
  std::vector<GenericRow> rows;
  TableMetadata meta;
  std::vector<double> beta, gamma;  // degrees, as given
  std::vector<double> b, g;         // radians, with one ghost node at each end
  // Node values with ghosts, (nb + 2) x (ng + 2), index [(j + 1) * (nb + 2) + (i + 1)].
  std::vector<double> ax, az;
  bool has_errors = false;
  double underside_default = 1.0;  // default_underside_weight()
  std::size_t nbg = 0;  // nb + 2
  double at(const std::vector<double>& v, long i, long j) const {
    return v[static_cast<std::size_t>(j + 1) * nbg + static_cast<std::size_t>(i + 1)];
  }
  // The crease interpolant's lattice (a uniform grid of N steps of h radians in both angles):
  // values at (beta_i, u_k) = (-pi/2 + i h, -pi + k h), i in [-1, N + 1], k in [-1, 2N + 1],
  // index [(k + 1) * (N + 3) + (i + 1)]. That point's gamma = u - beta is node k - i.
  GenericInterpolant interpolant = GenericInterpolant::tensor;
  long N = 0;
  double h = 0;
  std::vector<double> cx, cz;
  double lattice(const std::vector<double>& v, long i, long k) const {
    return v[static_cast<std::size_t>(k + 1) * static_cast<std::size_t>(N + 3) + static_cast<std::size_t>(i + 1)];
  }
};

namespace {
// Whether both grids are uniform with one step (degrees; N steps from -90 to 90).
bool uniform_equal_grids(const std::vector<double>& betas, const std::vector<double>& gammas) {
  if (betas.size() != gammas.size()) return false;
  const double step = 180.0 / double(betas.size() - 1);
  for (std::size_t i = 0; i < betas.size(); ++i) {
    const double node = -90.0 + double(i) * step;
    if (std::abs(betas[i] - node) > kGridToleranceDeg || std::abs(gammas[i] - node) > kGridToleranceDeg) return false;
  }
  return true;
}
}  // namespace

GenericTable::GenericTable(std::vector<GenericRow> rows, TableMetadata meta, GenericInterpolant interpolant) {
  auto impl = std::make_shared<Impl>();
  const auto fail = [](std::size_t i, const std::string& what) {
    throw InputError("row " + std::to_string(i + 1) + ": " + what);
  };
  if (rows.empty()) throw InputError("generic table has no rows");
  const bool errs = std::isfinite(rows[0].alpha_x_err) || std::isfinite(rows[0].alpha_z_err);
  std::vector<double> betas, gammas;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const GenericRow& r = rows[i];
    for (const auto& [v, what] : {std::pair<double, const char*>{r.beta_deg, "beta_deg"}, {r.gamma_deg, "gamma_deg"},
                                  {r.alpha_x, "alpha_x"}, {r.alpha_z, "alpha_z"}})
      if (!std::isfinite(v)) fail(i, std::string(what) + " is not a finite number");
    if (std::abs(r.beta_deg) > 90.0) fail(i, "beta_deg " + format_double(r.beta_deg) + " is outside [-90, 90]");
    if (std::abs(r.gamma_deg) > 90.0) fail(i, "gamma_deg " + format_double(r.gamma_deg) + " is outside [-90, 90]");
    const bool row_errs = std::isfinite(r.alpha_x_err) || std::isfinite(r.alpha_z_err);
    if (row_errs != errs) fail(i, "error columns must be given for every row or for none");
    if (errs && !(r.alpha_x_err >= 0.0 && r.alpha_z_err >= 0.0 && std::isfinite(r.alpha_x_err) &&
                  std::isfinite(r.alpha_z_err)))
      fail(i, "the errors must be finite numbers >= 0");
    // Ordered by gamma, then by strictly increasing beta within one gamma.
    if (i == 0 || r.gamma_deg != rows[i - 1].gamma_deg) {
      if (i > 0 && !(r.gamma_deg > rows[i - 1].gamma_deg))
        fail(i, "gamma_deg " + format_double(r.gamma_deg) + " after " + format_double(rows[i - 1].gamma_deg) +
                    ": rows must be ordered by increasing gamma, then by increasing beta");
      gammas.push_back(r.gamma_deg);
    } else if (!(r.beta_deg > rows[i - 1].beta_deg)) {
      fail(i, "beta_deg " + format_double(r.beta_deg) + " is not greater than the previous row's " +
                  format_double(rows[i - 1].beta_deg) + " at gamma_deg " + format_double(r.gamma_deg) +
                  (r.beta_deg == rows[i - 1].beta_deg ? " (given twice)" : ": within one gamma, beta must increase"));
    }
    if (gammas.size() == 1) betas.push_back(r.beta_deg);
  }
  // A full grid: every gamma holds the first gamma's betas, in order.
  const std::size_t nb = betas.size(), ng = gammas.size();
  std::size_t k = 0;
  for (std::size_t j = 0; j < ng; ++j)
    for (std::size_t i = 0; i < nb; ++i, ++k) {
      if (k >= rows.size() || rows[k].gamma_deg != gammas[j])
        fail(std::min(k, rows.size() - 1), "the grid has a hole: (beta, gamma) = (" + format_double(betas[i]) + ", " +
                                                format_double(gammas[j]) +
                                                ") deg is missing (every gamma needs the betas of the first)");
      if (rows[k].beta_deg != betas[i])
        fail(k, "beta_deg " + format_double(rows[k].beta_deg) + " at gamma_deg " + format_double(gammas[j]) +
                    " where the grid has " + format_double(betas[i]) + ": the grid has a hole or an extra node");
    }
  if (k != rows.size())
    fail(k, "beta_deg " + format_double(rows[k].beta_deg) + " is not in the grid of the first gamma");
  if (nb < 3 || ng < 3)
    throw InputError("generic table has " + std::to_string(nb) + " beta and " + std::to_string(ng) +
                     " gamma nodes; each needs at least 3, from -90 to 90 degrees");
  for (const auto& [grid, what] :
       {std::pair<const std::vector<double>*, const char*>{&betas, "beta"}, {&gammas, "gamma"}})
    if (std::abs(grid->front() + 90.0) > kGridToleranceDeg || std::abs(grid->back() - 90.0) > kGridToleranceDeg)
      throw InputError(std::string("generic table: the ") + what + " grid runs from " + format_double(grid->front()) +
                       " to " + format_double(grid->back()) + " deg; it must span [-90, 90]");
  for (std::size_t i = 0; i < nb; ++i)
    if (std::abs(betas[i] + betas[nb - 1 - i]) > kGridToleranceDeg)
      throw InputError("generic table: the beta grid is not symmetric about 0 (" + format_double(betas[i]) + " but " +
                       format_double(betas[nb - 1 - i]) + "); the mirror fold needs -beta for every beta");
  // The fold lines.
  double amax = 0.0;
  for (const auto& r : rows) amax = std::max({amax, std::abs(r.alpha_x), std::abs(r.alpha_z)});
  const double tol = kFoldTolerance * std::max(amax, 1e-300);
  const auto row_at = [&](std::size_t i, std::size_t j) -> const GenericRow& { return rows[j * nb + i]; };
  for (std::size_t j = 0; j < ng; ++j) {
    const GenericRow &lo = row_at(0, j), &hi = row_at(nb - 1, j);
    if (std::abs(lo.alpha_x - hi.alpha_x) > tol || std::abs(lo.alpha_z - hi.alpha_z) > tol)
      fail(j * nb, "beta = -90 and beta = 90 are the same plate, but at gamma_deg " + format_double(gammas[j]) +
                       " their stresses differ; give both the same values (their mean, for measured data)");
  }
  for (const std::size_t j : {std::size_t(0), ng - 1})
    for (std::size_t i = 0; i < nb; ++i) {
      const GenericRow &a = row_at(i, j), &m = row_at(nb - 1 - i, j);
      if (std::abs(a.alpha_z - m.alpha_z) > tol || std::abs(a.alpha_x + m.alpha_x) > tol)
        fail(j * nb + i, "at gamma_deg " + format_double(gammas[j]) + " the mirror x -> -x maps beta " +
                             format_double(a.beta_deg) + " onto " + format_double(m.beta_deg) +
                             ": alpha_z must be equal and alpha_x opposite there (symmetrise measured data: the mean "
                             "of the pair)");
    }
  if (!meta.has("source"))
    throw InputError("generic table: missing metadata '# source: ...' (one of dem, li2013, experiment, file)");
  const std::string& src = meta.get("source");
  if (std::find(std::begin(kKnownSources), std::end(kKnownSources), src) == std::end(kKnownSources))
    throw InputError("generic table: metadata source '" + src + "' is not one of dem, li2013, experiment, file");

  // Nodes in radians with one ghost at each end: beta continues periodically, gamma by the
  // mirror (gamma = 90 + h is gamma = 90 - h at -beta, alpha_x negated).
  impl->nbg = nb + 2;
  impl->b.resize(nb + 2);
  impl->g.resize(ng + 2);
  for (std::size_t i = 0; i < nb; ++i) impl->b[i + 1] = deg2rad(betas[i]);
  for (std::size_t j = 0; j < ng; ++j) impl->g[j + 1] = deg2rad(gammas[j]);
  impl->b.front() = impl->b[1] - (impl->b[nb] - impl->b[nb - 1]);
  impl->b.back() = impl->b[nb] + (impl->b[2] - impl->b[1]);
  impl->g.front() = impl->g[1] - (impl->g[2] - impl->g[1]);
  impl->g.back() = impl->g[ng] + (impl->g[ng] - impl->g[ng - 1]);
  impl->ax.assign((nb + 2) * (ng + 2), 0.0);
  impl->az.assign((nb + 2) * (ng + 2), 0.0);
  for (long j = -1; j <= static_cast<long>(ng); ++j)
    for (long i = -1; i <= static_cast<long>(nb); ++i) {
      long ii = i, jj = j;
      double sx = 1.0;
      if (jj < 0 || jj >= static_cast<long>(ng)) {  // mirror: -beta, the gamma inside
        jj = jj < 0 ? 1 : static_cast<long>(ng) - 2;
        ii = static_cast<long>(nb) - 1 - ii;
        sx = -1.0;
      }
      if (ii < 0) ii = static_cast<long>(nb) - 2;  // beta - 180
      if (ii >= static_cast<long>(nb)) ii = 1;
      const GenericRow& r = row_at(static_cast<std::size_t>(ii), static_cast<std::size_t>(jj));
      const std::size_t at = static_cast<std::size_t>(j + 1) * (nb + 2) + static_cast<std::size_t>(i + 1);
      impl->ax[at] = sx * r.alpha_x;
      impl->az[at] = r.alpha_z;
    }
  const bool uniform = uniform_equal_grids(betas, gammas);
  if (interpolant == GenericInterpolant::crease && !uniform)
    throw InputError("generic table: the crease interpolant needs a uniform grid with the same step in beta and gamma "
                     "(this one has " + std::to_string(nb) + " beta and " + std::to_string(ng) +
                     " gamma nodes, not evenly spaced alike); use the tensor interpolant");
  if (interpolant == GenericInterpolant::crease || (interpolant == GenericInterpolant::automatic && uniform)) {
    // The lattice (beta_i, u_k): node (i, j = k - i) folded into the grid. gamma beyond +-90 is
    // the mirror (j -> 2N - j or -j, beta -> -beta, alpha_x negated); beta is 180-periodic
    // (i -> i mod N; the column i = N is i = 0 by the fold line).
    const long N = static_cast<long>(nb) - 1;
    impl->interpolant = GenericInterpolant::crease;
    impl->N = N;
    impl->h = kPi / double(N);
    const std::size_t n = static_cast<std::size_t>((N + 3) * (2 * N + 3));
    impl->cx.assign(n, 0.0);
    impl->cz.assign(n, 0.0);
    for (long ku = -1; ku <= 2 * N + 1; ++ku)
      for (long i = -1; i <= N + 1; ++i) {
        long ii = i, jj = ku - i;
        double sx = 1.0;
        while (jj < 0 || jj > N) {
          jj = jj < 0 ? -jj : 2 * N - jj;
          ii = N - ii;
          sx = -sx;
        }
        ii = ((ii % N) + N) % N;
        const GenericRow& r = row_at(static_cast<std::size_t>(ii), static_cast<std::size_t>(jj));
        const std::size_t at =
            static_cast<std::size_t>(ku + 1) * static_cast<std::size_t>(N + 3) + static_cast<std::size_t>(i + 1);
        impl->cx[at] = sx * r.alpha_x;
        impl->cz[at] = r.alpha_z;
      }
  }
  impl->rows = std::move(rows);
  impl->meta = std::move(meta);
  {  // the law's default underside weight, kept so that the engines read a number per call
    const TableMetadata& m = impl->meta;
    const bool dem = m.get("source") == "dem";  // (source is required, checked above)
    const bool whole = !m.has("columns_read") || m.get("columns_read") == "whole";
    impl->underside_default = dem && whole ? kDemWholeUndersideWeight : 1.0;
  }
  impl->beta = std::move(betas);
  impl->gamma = std::move(gammas);
  impl->has_errors = errs;
  impl_ = std::move(impl);
}

std::array<double, 2> GenericTable::alpha_at(double beta, double gamma) const {
  require_finite(beta, "generic table beta");
  require_finite(gamma, "generic table gamma");
  const double sx = fold_generic(beta, gamma);
  const auto a = impl_->interpolant == GenericInterpolant::crease ? interpolate_crease(beta, gamma, false)
                                                                  : interpolate(beta, gamma, false);
  return {sx * a[0], a[1]};
}

std::array<double, 6> GenericTable::alpha_slopes(double beta, double gamma) const {
  require_finite(beta, "generic table beta");
  require_finite(gamma, "generic table gamma");
  constexpr double kSlack = 1e-12;  // rounding of an angle computed at the domain's edge
  if (!(std::abs(beta) <= kPi / 2 + kSlack && std::abs(gamma) <= kPi / 2 + kSlack))
    throw DomainError("generic table slopes: (beta, gamma) = (" + format_double(beta) + ", " + format_double(gamma) +
                      ") rad is outside the domain [-pi/2, pi/2]^2; fold it first");
  const double b = std::clamp(beta, -kPi / 2, kPi / 2), g = std::clamp(gamma, -kPi / 2, kPi / 2);
  return impl_->interpolant == GenericInterpolant::crease ? interpolate_crease(b, g, true) : interpolate(b, g, true);
}

// The crease interpolant at (beta, gamma) in the domain: the tensor Hermite in (beta, u = beta +
// gamma) over the lattice, first along beta at fixed u (rows k - 1 .. k + 2), then along u with
// one-sided slopes at u = 0 so that no pass reaches across the crease (and at u = +-pi, where
// the plate moves edge-on too: the corners (90, 90) and (-90, -90) deg). Derivatives at fixed
// gamma: d/dbeta = d/dbeta|u + d/du, d/dgamma = d/du.
std::array<double, 6> GenericTable::interpolate_crease(double beta, double gamma, bool slopes) const {
  const Impl& m = *impl_;
  const long N = m.N;
  const double h = m.h, u = beta + gamma;
  const long i = std::clamp(static_cast<long>(std::floor((beta + kPi / 2) / h)), 0L, N - 1);
  const long k = std::clamp(static_cast<long>(std::floor((u + kPi) / h)), 0L, 2 * N - 1);
  const double b0 = -kPi / 2 + double(i) * h, u0 = -kPi + double(k) * h;
  // Uniform steps: the three-point slopes are central differences, one-sided at the crease.
  const auto along_u = [&](const double (&r)[4], bool derivative) {
    const bool lo = k == 0 || k == N, hi = k + 1 == N || k + 1 == 2 * N;  // a crease at u_k, u_k+1
    const double m0 = lo ? (-3 * r[1] + 4 * r[2] - r[3]) / (2 * h) : (r[2] - r[0]) / (2 * h);
    const double m1 = hi ? (r[0] - 4 * r[1] + 3 * r[2]) / (2 * h) : (r[3] - r[1]) / (2 * h);
    return derivative ? hermite_slope(u0, u0 + h, r[1], r[2], m0, m1, u) : hermite(u0, u0 + h, r[1], r[2], m0, m1, u);
  };
  std::array<double, 6> out{};
  for (int c = 0; c < 2; ++c) {
    const std::vector<double>& v = c == 0 ? m.cx : m.cz;
    double row[4], drow[4];
    for (int q = 0; q < 4; ++q) {
      const long kk = k - 1 + q;
      const double ym = m.lattice(v, i - 1, kk), y0 = m.lattice(v, i, kk), y1 = m.lattice(v, i + 1, kk),
                   y2 = m.lattice(v, i + 2, kk);
      const double m0 = (y1 - ym) / (2 * h), m1 = (y2 - y0) / (2 * h);
      row[q] = hermite(b0, b0 + h, y0, y1, m0, m1, beta);
      drow[q] = slopes ? hermite_slope(b0, b0 + h, y0, y1, m0, m1, beta) : 0.0;
    }
    const auto ck = static_cast<std::size_t>(c);
    out[ck] = along_u(row, false);
    if (slopes) {
      const double du = along_u(row, true);
      out[2 + ck] = along_u(drow, false) + du;
      out[4 + ck] = du;
    }
  }
  return out;
}

// The tensor Hermite interpolant at (beta, gamma) in the domain: (alpha_x, alpha_z) and, with
// slopes, their derivatives in beta and then in gamma. The gamma pass is linear in its four row
// values (three-point slopes are linear in the values), so the beta derivative is the same pass
// over the rows' beta derivatives.
std::array<double, 6> GenericTable::interpolate(double beta, double gamma, bool slopes) const {
  const Impl& m = *impl_;
  const long nb = static_cast<long>(m.beta.size()), ng = static_cast<long>(m.gamma.size());
  // The cells [b_i, b_i+1] x [g_j, g_j+1] (node indices 0-based, ghosts at -1 and n).
  const auto cell = [](const std::vector<double>& x, long n, double v) {
    long lo = 0, hi = n - 1;  // x[k + 1] is node k
    while (hi - lo > 1) {
      const long mid = (lo + hi) / 2;
      (x[static_cast<std::size_t>(mid + 1)] <= v ? lo : hi) = mid;
    }
    return lo;
  };
  const long i = cell(m.b, nb, beta), j = cell(m.g, ng, gamma);
  const auto B = [&](long k) { return m.b[static_cast<std::size_t>(k + 1)]; };
  const auto G = [&](long k) { return m.g[static_cast<std::size_t>(k + 1)]; };
  // Along gamma through four values at nodes j - 1 .. j + 2 (ghosts exist at -1 and ng).
  const auto along_gamma = [&](const double (&r)[4], bool derivative) {
    const double m0 = three_point_slope(G(j - 1), r[0], G(j), r[1], G(j + 1), r[2]);
    const double m1 = three_point_slope(G(j), r[1], G(j + 1), r[2], G(j + 2), r[3]);
    return derivative ? hermite_slope(G(j), G(j + 1), r[1], r[2], m0, m1, gamma)
                      : hermite(G(j), G(j + 1), r[1], r[2], m0, m1, gamma);
  };
  std::array<double, 6> out{};
  for (int c = 0; c < 2; ++c) {
    const std::vector<double>& v = c == 0 ? m.ax : m.az;
    // Along beta in the rows j - 1 .. j + 2 (each a Hermite cubic with three-point slopes).
    double row[4], drow[4];
    for (int q = 0; q < 4; ++q) {
      const long jj = j - 1 + q;  // in [-1, ng]: ghosts included
      const double y0 = m.at(v, i, jj), y1 = m.at(v, i + 1, jj);
      const double m0 = three_point_slope(B(i - 1), m.at(v, i - 1, jj), B(i), y0, B(i + 1), y1);
      const double m1 = three_point_slope(B(i), y0, B(i + 1), y1, B(i + 2), m.at(v, i + 2, jj));
      row[q] = hermite(B(i), B(i + 1), y0, y1, m0, m1, beta);
      drow[q] = slopes ? hermite_slope(B(i), B(i + 1), y0, y1, m0, m1, beta) : 0.0;
    }
    const auto k = static_cast<std::size_t>(c);
    out[k] = along_gamma(row, false);
    if (slopes) {
      out[2 + k] = along_gamma(drow, false);
      out[4 + k] = along_gamma(row, true);
    }
  }
  return out;
}

GenericTable GenericTable::parse_csv(const std::string& text, const std::string& name, GenericFace face,
                                     GenericInterpolant interpolant) {
  static const std::vector<std::string> known{
      "beta_deg",          "gamma_deg",          "alpha_x_N_m3",          "alpha_z_N_m3",
      "alpha_x_err_N_m3",  "alpha_z_err_N_m3",   "lead_alpha_x_N_m3",     "lead_alpha_z_N_m3",
      "lead_alpha_x_err_N_m3", "lead_alpha_z_err_N_m3", "slope_alpha_x_N_m3", "slope_alpha_z_N_m3",
      "slope_alpha_x_err_N_m3", "slope_alpha_z_err_N_m3"};
  std::string bad;
  const auto header_ok = [&](const std::vector<std::string>& cells) {
    bad.clear();
    for (const auto& c : cells)
      if (std::find(known.begin(), known.end(), c) == known.end() ||
          std::count(cells.begin(), cells.end(), c) > 1)
        bad = c;
    return bad.empty() && cells.size() >= 4 && cells[0] == "beta_deg" && cells[1] == "gamma_deg";
  };
  const std::string expected = "'beta_deg,gamma_deg,alpha_x_N_m3,alpha_z_N_m3' and optional columns (docs/model.md)";
  detail::CsvDocument doc;
  try {
    doc = detail::parse_table_csv(text, name, header_ok, expected);
  } catch (const InputError& e) {
    if (bad.empty()) throw;
    throw InputError(std::string(e.what()) + " ('" + bad + "' is not a known column or is given twice)");
  }
  const auto col = [&](const std::string& c) -> long {
    const auto it = std::find(doc.header.begin(), doc.header.end(), c);
    return it == doc.header.end() ? -1 : static_cast<long>(it - doc.header.begin());
  };
  const std::string pre = face == GenericFace::leading ? "lead_" : "";
  doc.meta.set("columns_read", face == GenericFace::leading ? "leading" : "whole");
  const long cx = col(pre + "alpha_x_N_m3"), cz = col(pre + "alpha_z_N_m3");
  const long ex = col(pre + "alpha_x_err_N_m3"), ez = col(pre + "alpha_z_err_N_m3");
  if (cx < 0 || cz < 0)
    throw InputError(name + ": no columns " + pre + "alpha_x_N_m3 and " + pre + "alpha_z_N_m3" +
                     (face == GenericFace::leading ? " (the leading face's stresses; a DEM table has them)" : ""));
  if ((ex < 0) != (ez < 0)) throw InputError(name + ": give both error columns of " + pre + "alpha or neither");
  std::vector<GenericRow> rows;
  const double nan = std::nan("");
  for (const auto& r : doc.rows) {
    const auto& v = r.values;
    rows.push_back({v[0], v[1], v[static_cast<std::size_t>(cx)], v[static_cast<std::size_t>(cz)],
                    ex < 0 ? nan : v[static_cast<std::size_t>(ex)], ez < 0 ? nan : v[static_cast<std::size_t>(ez)]});
  }
  try {
    return GenericTable(std::move(rows), std::move(doc.meta), interpolant);
  } catch (const InputError& e) {
    // "row N" is the N-th data row: name its line in the file too.
    std::string what = e.what();
    if (what.rfind("row ", 0) == 0) {
      const std::size_t n = std::stoul(what.substr(4));
      if (n >= 1 && n <= doc.rows.size()) what = std::to_string(doc.rows[n - 1].line) + ": " + what;
    }
    throw InputError(name + ":" + (what[0] >= '0' && what[0] <= '9' ? "" : " ") + what);
  }
}

std::vector<GenericRow> read_generic_points(const std::string& path) {
  static const char* const need[] = {"beta_deg", "gamma_deg", "alpha_x_N_m3", "alpha_z_N_m3", "alpha_x_err_N_m3",
                                     "alpha_z_err_N_m3"};
  const auto has_all = [](const std::vector<std::string>& cells) {
    return std::all_of(std::begin(need), std::end(need), [&](const char* c) {
      return std::count(cells.begin(), cells.end(), std::string(c)) == 1;
    });
  };
  const detail::CsvDocument doc = detail::parse_table_csv(
      read_file(path), path, has_all,
      "a header with beta_deg, gamma_deg, alpha_x_N_m3, alpha_z_N_m3, alpha_x_err_N_m3 and alpha_z_err_N_m3");
  std::size_t col[6];
  for (std::size_t c = 0; c < 6; ++c)
    col[c] = static_cast<std::size_t>(std::find(doc.header.begin(), doc.header.end(), need[c]) - doc.header.begin());
  std::vector<GenericRow> out;
  for (const auto& r : doc.rows) {
    const auto& v = r.values;
    if (std::abs(v[col[0]]) > 90.0 || std::abs(v[col[1]]) > 90.0 || v[col[4]] < 0.0 || v[col[5]] < 0.0)
      throw InputError(path + ":" + std::to_string(r.line) +
                       ": beta_deg and gamma_deg must be in [-90, 90] and the errors >= 0");
    out.push_back({v[col[0]], v[col[1]], v[col[2]], v[col[3]], v[col[4]], v[col[5]]});
  }
  if (out.empty()) throw InputError(path + ": no rows");
  return out;
}

GenericTable GenericTable::read_csv(const std::string& path, GenericFace face, GenericInterpolant interpolant) {
  return parse_csv(read_file(path), path, face, interpolant);
}

GenericTable GenericTable::from_li2013(const Li2013& law, double step_deg) {
  require_positive(step_deg, "generic table step_deg");
  const long n = std::lround(90.0 / step_deg);
  if (n < 1 || std::abs(90.0 / step_deg - static_cast<double>(n)) > 1e-9 * static_cast<double>(n))
    throw InputError("generic table step_deg " + format_double(step_deg) + " must divide 90 degrees into whole steps");
  std::vector<GenericRow> rows;
  const double nan = std::nan("");
  for (long j = -n; j <= n; ++j)
    for (long i = -n; i <= n; ++i) {
      const double bd = 90.0 * static_cast<double>(i) / static_cast<double>(n);
      const double gd = 90.0 * static_cast<double>(j) / static_cast<double>(n);
      const auto a = law.generic(deg2rad(bd), deg2rad(gd));
      rows.push_back({bd, gd, law.zeta() * a[0], law.zeta() * a[1], nan, nan});
    }
  // Li's fit honours the folds; sin and cos at +-90 degrees round, so make the fold lines exact.
  const std::size_t nb = static_cast<std::size_t>(2 * n + 1);
  const auto at = [&](std::size_t i, std::size_t j) -> GenericRow& { return rows[j * nb + i]; };
  for (std::size_t j = 0; j < nb; ++j) {
    at(0, j).alpha_x = at(nb - 1, j).alpha_x;
    at(0, j).alpha_z = at(nb - 1, j).alpha_z;
  }
  for (const std::size_t j : {std::size_t(0), nb - 1}) {
    for (std::size_t i = 0; i < nb / 2; ++i) {
      at(i, j).alpha_z = at(nb - 1 - i, j).alpha_z;
      at(i, j).alpha_x = -at(nb - 1 - i, j).alpha_x;
    }
    at(nb / 2, j).alpha_x = at(0, j).alpha_x = at(nb - 1, j).alpha_x = 0.0;  // their own mirrors
  }
  TableMetadata m;
  m.set("source", "li2013");
  m.set("model", "Li, Zhang & Goldman 2013 generic coefficients times zeta");
  m.set("zeta_N_m3", format_double(law.zeta()));
  m.set("step_deg", format_double(step_deg));
  return GenericTable(std::move(rows), std::move(m));
}

std::string GenericTable::to_csv() const {
  std::ostringstream s;
  for (const auto& kv : impl_->meta.entries()) s << "# " << kv.first << ": " << kv.second << '\n';
  s << "beta_deg,gamma_deg,alpha_x_N_m3,alpha_z_N_m3" << (impl_->has_errors ? ",alpha_x_err_N_m3,alpha_z_err_N_m3" : "")
    << '\n';
  for (const auto& r : impl_->rows) {
    s << format_double(r.beta_deg) << ',' << format_double(r.gamma_deg) << ',' << format_double(r.alpha_x) << ','
      << format_double(r.alpha_z);
    if (impl_->has_errors) s << ',' << format_double(r.alpha_x_err) << ',' << format_double(r.alpha_z_err);
    s << '\n';
  }
  return s.str();
}

void GenericTable::write_csv(const std::string& path) const {
  const std::string text = to_csv();
  write_file_atomic(path, [&](std::ostream& o) { o << text; });
}

const std::vector<GenericRow>& GenericTable::rows() const { return impl_->rows; }
const std::vector<double>& GenericTable::betas_deg() const { return impl_->beta; }
const std::vector<double>& GenericTable::gammas_deg() const { return impl_->gamma; }
const TableMetadata& GenericTable::metadata() const { return impl_->meta; }
bool GenericTable::has_errors() const { return impl_->has_errors; }
GenericInterpolant GenericTable::interpolant() const { return impl_->interpolant; }
double GenericTable::default_underside_weight() const { return impl_->underside_default; }
GenericTable GenericTable::with_interpolant(GenericInterpolant interpolant) const {
  return GenericTable(impl_->rows, impl_->meta, interpolant);
}

}  // namespace grft
