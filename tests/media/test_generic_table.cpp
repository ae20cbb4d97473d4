#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "grft/angles.hpp"
#include "grft/error.hpp"
#include "grft/media/generic_table.hpp"
#include "test_common.hpp"
#include "grft/media/li2013.hpp"
#include "grft/media/plate_table.hpp"

using namespace grft;
using Catch::Contains;

namespace {
// The interpolation error bound of the tensor cubic Hermite with three-point slopes on a grid
// of spacing h, for a function whose third and fourth derivatives are at most M3 and M4 along
// beta and G3, G4 along gamma: the Hermite error with exact slopes is at most h^4 M4 / 384; the
// three-point slope is off by at most h^2 M3 / 6 and enters the value with weight at most
// h * 4/27 (the largest of |t (1 - t)^2| and |t^2 (1 - t)|). The beta interpolants feed the gamma
// one through weights whose absolute sum is at most 1.25 (Catmull-Rom's), hence the factor.
double hermite_bound(double h, double M3, double M4, double G3, double G4) {
  const auto along = [h](double m3, double m4) {
    return 4.0 / 27.0 * h * h * h / 6.0 * m3 + h * h * h * h / 384.0 * m4;
  };
  return 1.25 * along(M3, M4) + along(G3, G4);
}

// The same bound for the crease interpolant, a tensor Hermite in (beta, u = beta + gamma): M3,
// M4 bound the derivatives along beta at fixed u, G3, G4 along u. At the crease (u = 0, +-pi)
// the slope is the one-sided parabola's, off by at most h^2 G3 / 3, and the u pass's weights
// then sum to at most 1 + (4/27) (3 + 4 + 1) / 2 + (4/27) (1 + 1) / 2 = 1.75 in absolute value.
double crease_bound(double h, double M3, double M4, double G3, double G4) {
  const double beta = 4.0 / 27.0 * h * h * h / 6.0 * M3 + h * h * h * h / 384.0 * M4;
  const double u = 4.0 / 27.0 * h * h * h / 3.0 * G3 + h * h * h * h / 384.0 * G4;
  return 1.75 * beta + u;
}

// A table with a crease along gamma = -beta and the folds' symmetries (180-periodic in beta;
// alpha_z even and alpha_x odd under (beta, gamma) -> (-beta, pi - gamma)): alpha_z = |sin u| +
// 0.3 sin gamma + 0.2 cos 2 beta, alpha_x = (0.5 |sin u| + 0.1) sin 2 beta, u = beta + gamma.
std::array<double, 2> creased(double b, double g) {
  const double k = std::abs(std::sin(b + g));
  return {(0.5 * k + 0.1) * std::sin(2 * b), k + 0.3 * std::sin(g) + 0.2 * std::cos(2 * b)};
}
GenericTable creased_table(double step_deg, GenericInterpolant how) {
  std::vector<GenericRow> rows;
  const int n = static_cast<int>(std::lround(180.0 / step_deg));
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double b = -90.0 + i * step_deg, g = -90.0 + j * step_deg;
      const auto a = creased(deg2rad(b), deg2rad(g));  // honours the fold lines to rounding
      rows.push_back({b, g, a[0], a[1], std::nan(""), std::nan("")});
    }
  TableMetadata m;
  m.set("source", "file");
  return GenericTable(rows, m, how);
}

// A CSV with a 3 x 3 grid (beta, gamma in {-90, 0, 90}) of values that honour the folds
// (beta = +-90 equal; alpha_x odd and alpha_z even in beta at gamma = +-90); with `lead`, the
// leading-face columns too (alpha_z there 7, alpha_x as the whole plate's).
std::string small_csv(bool lead = false) {
  std::ostringstream s;
  s << (lead ? "# source: dem\n" : "# source: file\n") << "beta_deg,gamma_deg,alpha_x_N_m3,alpha_z_N_m3"
    << (lead ? ",lead_alpha_x_N_m3,lead_alpha_z_N_m3\n" : "\n");
  for (int g : {-90, 0, 90})
    for (int b : {-90, 0, 90}) {
      const int ax = g == 0 ? (b == 0 ? 20 : 11) : 0, az = 100 + g + (b == 0 ? 5 : 0);
      s << b << ',' << g << ',' << ax << ',' << az;
      if (lead) s << ',' << ax << ",7";
      s << '\n';
    }
  return s.str();
}
}  // namespace

TEST_CASE("generic table: Li 2013's own formula sampled into a table reproduces Li2013 everywhere", "[generic]") {
  const Li2013 li(Li2013::kZetaGlassBeads);
  const Li2013Coefficients& c = li.coefficients();
  for (const double step : {15.0, 10.0})
  for (const GenericInterpolant how : {GenericInterpolant::tensor, GenericInterpolant::crease}) {
    const GenericTable t = GenericTable::from_li2013(li, step).with_interpolant(how);
    // Derivative bounds of Li's series, per unit zeta: terms in 2 beta pick up 2^k per k-th
    // beta derivative, terms in gamma 1.
    const double b2 = std::abs(c.A10) + std::abs(c.B11) + std::abs(c.Bm11) + std::abs(c.C11) + std::abs(c.Cm11) +
                      std::abs(c.D10);
    const double g1 = std::abs(c.B11) + std::abs(c.B01) + std::abs(c.Bm11) + std::abs(c.C11) + std::abs(c.C01) +
                      std::abs(c.Cm11);
    // Along beta at fixed u = beta + gamma a term in (2m beta + n gamma) turns at 2m - n, at
    // most 3 (m, n in {-1, 0, 1}): 3^k times every coefficient's size.
    const double all = b2 + g1;
    const double bound =
        li.zeta() * (how == GenericInterpolant::tensor ? hermite_bound(deg2rad(step), 8 * b2, 16 * b2, g1, g1)
                                                        : crease_bound(deg2rad(step), 27 * all, 81 * all, g1, g1));
    INFO("step " << step << " deg, " << (how == GenericInterpolant::tensor ? "tensor" : "crease") << ": bound "
                 << bound << " N/m^3 (" << bound / li.zeta() << " zeta)");
    double worst = 0.0;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-2.0 * kPi, 2.0 * kPi);  // folds included
    for (int k = 0; k < 20000; ++k) {
      const double b = u(rng), g = u(rng);
      const auto a = t.alpha(b, g), e = li.generic(b, g);
      worst = std::max({worst, std::abs(a[0] - li.zeta() * e[0]), std::abs(a[1] - li.zeta() * e[1])});
    }
    INFO("largest error " << worst << " N/m^3");
    CHECK(worst <= bound);
    CHECK(worst > 0.0);  // an interpolant, not the formula
    // Exact at the nodes (to rounding of the angles).
    for (const auto& r : t.rows()) {
      const auto a = t.alpha(deg2rad(r.beta_deg), deg2rad(r.gamma_deg));
      CHECK(a[0] == Approx(r.alpha_x).margin(1e-9 * li.zeta()));
      CHECK(a[1] == Approx(r.alpha_z).margin(1e-9 * li.zeta()));
    }
  }
}

TEST_CASE("generic table: the folds are exact and the interpolant is C1 across them", "[generic]") {
  const GenericTable t = GenericTable::from_li2013(Li2013(1.0), 15.0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-kPi / 2, kPi / 2);
  for (int k = 0; k < 200; ++k) {
    const double b = u(rng), g = u(rng);
    const auto a = t.alpha(b, g), p = t.alpha(b + kPi, g), m = t.alpha(-b, kPi - g);
    CHECK(p[0] == Approx(a[0]).margin(1e-12));
    CHECK(p[1] == Approx(a[1]).margin(1e-12));
    CHECK(m[0] == Approx(-a[0]).margin(1e-12));
    CHECK(m[1] == Approx(a[1]).margin(1e-12));
  }
  // One-sided difference quotients at the fold lines gamma = 90 deg (the mirror) and beta = 90
  // deg (the period) agree: h = 1e-5 rad, the quotients differ by O(h) times the second
  // derivative (|f''| < 10 per unit zeta here), so a tolerance of 1e-3.
  const double h = 1e-5;
  for (const double b : {-1.2, -0.3, 0.0, 0.5, 1.1}) {
    for (int c = 0; c < 2; ++c) {
      const double f0 = t.alpha(b, kPi / 2)[c];
      const double in = (f0 - t.alpha(b, kPi / 2 - h)[c]) / h, out = (t.alpha(b, kPi / 2 + h)[c] - f0) / h;
      CHECK(in == Approx(out).margin(1e-3));
      const double g = b;  // reuse the values as gammas for the beta fold
      const double fb = t.alpha(kPi / 2, g)[c];
      const double bin = (fb - t.alpha(kPi / 2 - h, g)[c]) / h, bout = (t.alpha(kPi / 2 + h, g)[c] - fb) / h;
      CHECK(bin == Approx(bout).margin(1e-3));
    }
  }
}

TEST_CASE("generic table: CSV round trip, the leading-face columns, and refusals that name the row", "[generic]") {
  const GenericTable t = GenericTable::from_li2013(Li2013(2e5), 30.0);
  const GenericTable back = GenericTable::parse_csv(t.to_csv(), "t.csv");
  for (const double b : {-1.0, 0.2, 1.3})
    for (const double g : {-0.7, 0.1, 1.5}) {
      CHECK(back.alpha(b, g)[0] == t.alpha(b, g)[0]);
      CHECK(back.alpha(b, g)[1] == t.alpha(b, g)[1]);
    }
  CHECK(back.metadata().get("source") == "li2013");
  CHECK_THROWS_AS(t.alpha(std::nan(""), 0.0), InputError);
  CHECK_THROWS_AS(t.alpha(0.0, std::numeric_limits<double>::infinity()), InputError);

  // A DEM-style file: the whole plate and the leading face; face picks the columns.
  const std::string dem = small_csv(true);
  const GenericTable whole = GenericTable::parse_csv(dem, "d.csv", GenericFace::whole),
                     lead = GenericTable::parse_csv(dem, "d.csv", GenericFace::leading);
  // The default reads the whole plate (decided by docs/model_error.md).
  CHECK(GenericTable::parse_csv(dem, "d.csv").alpha(0, 0)[1] == Approx(105.0));
  CHECK(GenericTable::parse_csv(dem, "d.csv").metadata().get("columns_read") == "whole");
  CHECK(GenericTable::parse_csv(small_csv(), "s.csv").metadata().get("columns_read") == "whole");
  CHECK(whole.alpha(0, 0)[1] == Approx(105.0));
  CHECK(lead.alpha(0, 0)[1] == Approx(7.0));
  CHECK(lead.alpha(0, 0)[0] == Approx(whole.alpha(0, 0)[0]));
  CHECK_THROWS_WITH(GenericTable::parse_csv(small_csv(), "s.csv", GenericFace::leading), Contains("lead_alpha_x_N_m3"));

  const auto refuse = [](const std::string& from, const std::string& to, const std::string& says) {
    std::string text = small_csv();
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
    INFO(text);
    CHECK_THROWS_WITH(GenericTable::parse_csv(text, "bad.csv"), Contains("bad.csv:") && Contains(says));
  };
  refuse("0,0,20,105\n", "", "hole");                              // a node missing
  refuse("0,0,20,105\n90,0,11,100\n", "90,0,11,100\n0,0,20,105\n", "beta must increase");  // not monotone
  refuse("0,90,0,195\n", "0,90,0,195\n0,90,0,195\n", "given twice");
  refuse("90,90,0,190\n", "95,90,0,190\n", "outside [-90, 90]");
  refuse("-90,0,11,100\n", "-90,0,12,100\n", "same plate");         // beta = -90 differs from 90
  refuse("0,90,0,195\n", "0,90,3,195\n", "mirror");                // alpha_x not odd at gamma = 90
  refuse("0,0,20,105\n", "0,0,x,105\n", "not a number");
  refuse("alpha_z_N_m3", "alpha_zz_N_m3", "alpha_zz_N_m3");          // an unknown column
  refuse("# source: file\n", "", "source");
  // The row named is the file's line (header on line 2; the hole is found at the row after it).
  std::string text = small_csv();
  text.replace(text.find("0,0,20,105\n"), 11, "");
  CHECK_THROWS_WITH(GenericTable::parse_csv(text, "bad.csv"), Contains("bad.csv:7: row 5"));
}

namespace {
// Li's form with coefficients of our own, sampled every step degrees, with Gaussian noise of
// sd `noise` (N/m^3) on the independent nodes (the fold copies follow them) and that sd as the
// errors.
GenericTable noisy_table(const Li2013& law, double step, double noise, unsigned seed) {
  const GenericTable clean = GenericTable::from_li2013(law, step);
  std::vector<GenericRow> rows = clean.rows();
  const std::size_t nb = clean.betas_deg().size(), ng = clean.gammas_deg().size();
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  const auto at = [&](std::size_t i, std::size_t j) -> GenericRow& { return rows[j * nb + i]; };
  for (std::size_t j = 0; j < ng; ++j)
    for (std::size_t i = 1; i < nb; ++i) {
      GenericRow& r = at(i, j);
      r.alpha_x_err = r.alpha_z_err = noise;
      const bool edge = j == 0 || j == ng - 1;
      if (edge && r.beta_deg < 0.0) continue;
      r.alpha_z += n(rng);
      r.alpha_x = edge && (r.beta_deg == 0.0 || r.beta_deg == 90.0) ? 0.0 : r.alpha_x + n(rng);
    }
  for (std::size_t j = 0; j < ng; ++j) {
    if (j == 0 || j == ng - 1)
      for (std::size_t i = 1; i < nb / 2; ++i) {
        at(i, j).alpha_z = at(nb - 1 - i, j).alpha_z;
        at(i, j).alpha_x = -at(nb - 1 - i, j).alpha_x;
      }
    at(0, j) = at(nb - 1, j);
    at(0, j).beta_deg = -90.0;
  }
  TableMetadata m;
  m.set("source", "file");
  return GenericTable(rows, m);
}
}  // namespace

TEST_CASE("generic table: Li 2013's form fitted to a table recovers known coefficients and zeta", "[generic][fit]") {
  // Coefficients unlike the published ones (so nothing is assumed), normalised: sum of the
  // alpha_z terms = 1.
  const Li2013Coefficients c{0.25, 0.12, 0.18, 0.40, 0.05, -0.10, 0.30, 0.02, 0.11};
  const Li2013 law(2.1e5, c);
  // Exact data: recovered to rounding.
  const Li2013Fit f = fit_li2013(GenericTable::from_li2013(law, 15.0));
  CHECK(f.zeta == Approx(2.1e5).epsilon(1e-10));
  const double got[] = {f.coefficients.A00, f.coefficients.A10, f.coefficients.B11, f.coefficients.B01,
                        f.coefficients.Bm11, f.coefficients.C11, f.coefficients.C01, f.coefficients.Cm11,
                        f.coefficients.D10};
  const double want[] = {c.A00, c.A10, c.B11, c.B01, c.Bm11, c.C11, c.C01, c.Cm11, c.D10};
  for (int i = 0; i < 9; ++i) CHECK(got[i] == Approx(want[i]).margin(1e-10));
  CHECK(f.rms_z < 1e-6);
  CHECK(std::isnan(f.chi2_dof));  // no errors in the table
  // Noisy data with honest errors: chi^2 per degree of freedom near 1 (for 2 x 127 - 9 degrees
  // of freedom its sd is 0.09: [0.6, 1.4] is beyond 4 sd), every coefficient within 4 of its
  // standard errors, and the fitted law reproduces the noiseless one.
  const double noise = 0.01 * law.zeta();
  const Li2013Fit g = fit_li2013(noisy_table(law, 15.0, noise, 11));
  INFO("chi2/dof " << g.chi2_dof << ", zeta " << g.zeta << " +- " << g.zeta_err);
  CHECK(g.chi2_dof > 0.6);
  CHECK(g.chi2_dof < 1.4);
  CHECK(std::abs(g.zeta - law.zeta()) < 4 * g.zeta_err);
  const double gg[] = {g.coefficients.A00, g.coefficients.A10, g.coefficients.B11, g.coefficients.B01,
                       g.coefficients.Bm11, g.coefficients.C11, g.coefficients.C01, g.coefficients.Cm11,
                       g.coefficients.D10};
  const double ge[] = {g.errors.A00, g.errors.A10, g.errors.B11, g.errors.B01, g.errors.Bm11,
                       g.errors.C11, g.errors.C01, g.errors.Cm11, g.errors.D10};
  for (int i = 0; i < 9; ++i) {
    INFO("coefficient " << i << ": " << gg[i] << " +- " << ge[i] << ", true " << want[i]);
    CHECK(ge[i] > 0.0);
    CHECK(std::abs(gg[i] - want[i]) < 4 * ge[i]);
  }
  CHECK(g.rms_z == Approx(noise).epsilon(0.3));
  // Universality: the table's own zeta is its alpha_z(0, 90 deg); the shape distance to Li's
  // published form is the rms over the independent nodes of the two normalised forms'
  // difference, computed here from the formulas directly; to its own (exact) fit it is 0.
  {
    const GenericTable table = GenericTable::from_li2013(law, 15.0);
    const Li2013Fit u = fit_li2013(table);
    CHECK(u.zeta_table == Approx(law.zeta()).epsilon(1e-12));
    const Li2013 pub(1.0), mine(1.0, c);
    double sum = 0.0;
    int count = 0;
    for (const auto& r : table.rows()) {
      if (!independent_node(r)) continue;
      const auto a = pub.generic(deg2rad(r.beta_deg), deg2rad(r.gamma_deg));
      const auto b = mine.generic(deg2rad(r.beta_deg), deg2rad(r.gamma_deg));
      sum += (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]);
      count += 2;
    }
    CHECK(u.shape_rms_published == Approx(std::sqrt(sum / count)).epsilon(1e-6));
    CHECK(u.shape_rms_published > 0.01);  // the chosen coefficients are not Li's
    CHECK(u.shape_rms_fit < 1e-9);
    // 13 x 13 nodes less the beta = -90 column and the 5 negative betas left in each row gamma = +-90.
    CHECK(count == 2 * (169 - 13 - 10));
  }
  // A zero error (allowed in a table) leaves chi^2 undefined, not infinite.
  {
    std::vector<GenericRow> rows = noisy_table(law, 15.0, noise, 12).rows();
    rows[100].alpha_z_err = 0.0;
    TableMetadata m;
    m.set("source", "file");
    CHECK(std::isnan(fit_li2013(GenericTable(rows, m)).chi2_dof));
  }
  // A 90-degree grid cannot tell D10's sin 2 beta from 0: refused, not fitted with huge errors.
  CHECK_THROWS_WITH(fit_li2013(GenericTable::from_li2013(law, 90.0)), Contains("cannot determine"));
}

TEST_CASE("generic table: its gamma = 0 row is the plate table of the same plate (alpha = beta)", "[generic]") {
  // Li's law as a plate table (sigma(alpha), tau(alpha) at depth d, horizontal drag) and as a
  // generic table: at gamma = 0 the stress per unit depth of a leading element at plate angle
  // alpha in [0, 180] is the same, with beta = alpha folded into [-90, 90] (docs/model.md 5b),
  // to the generic table's interpolation bound at 10 degrees (below 2e-3 zeta; the plate table
  // at 1-degree rows adds its Steffen interpolation, below 1e-4 zeta here). Li as published:
  // a generic table holds Li's alpha_x, alpha_z, not the per-element tension rule.
  const Li2013 li = test::li_published();
  const PlateTable plate = li.to_table(0.04, 1.0);
  const GenericTable generic = GenericTable::from_li2013(li, 10.0);
  for (double a_deg = 0.0; a_deg <= 180.0; a_deg += 2.5) {
    const double a = deg2rad(a_deg);
    const auto p = plate.horizontal_per_depth(a);
    const auto g = generic.horizontal_per_depth(a);
    INFO("alpha " << a_deg << " deg");
    CHECK(std::abs(p[0] - g[0]) < 2e-3 * li.zeta());
    CHECK(std::abs(p[1] - g[1]) < 2e-3 * li.zeta());
  }
}

TEST_CASE("generic table: alpha_slopes is the interpolant and its derivatives, inside the domain only", "[generic]") {
  // Reference: central differences of alpha() (step 1e-6 rad). The interpolant is C1, its
  // second derivative jumps at the nodes, so a difference straddling a node errs by about
  // h |jump of f''|; with f'' of order the largest |alpha| per rad^2 (times a few for the DEM
  // table's bends), 1e-4 of that scale per rad bounds truncation and rounding (1e-16 |alpha| /
  // 1e-6) alike. Values: alpha() itself, to the bit (the same pass).
  const GenericTable li = GenericTable::from_li2013(test::li_published(), 15.0);
  for (const GenericTable* t : {&li, &test::dem_generic()}) {
    double scale = 0;
    for (const auto& r : t->rows()) scale = std::max({scale, std::abs(r.alpha_x), std::abs(r.alpha_z)});
    std::mt19937 rng(51);
    std::uniform_real_distribution<double> U(-kPi / 2 + 1e-5, kPi / 2 - 1e-5);
    const double h = 1e-6;
    for (int k = 0; k < 2000; ++k) {
      const double b = U(rng), g = U(rng);
      const auto s = t->alpha_slopes(b, g);
      const auto a = t->alpha(b, g);
      INFO(t->metadata().get("source") << " beta " << b << " gamma " << g);
      CHECK(s[0] == a[0]);
      CHECK(s[1] == a[1]);
      const auto bp = t->alpha(b + h, g), bm = t->alpha(b - h, g), gp = t->alpha(b, g + h), gm = t->alpha(b, g - h);
      for (int c = 0; c < 2; ++c) {
        CHECK(std::abs(s[2 + c] - (bp[c] - bm[c]) / (2 * h)) <= 1e-4 * scale);
        CHECK(std::abs(s[4 + c] - (gp[c] - gm[c]) / (2 * h)) <= 1e-4 * scale);
      }
    }
    // The domain's edges are inside (to rounding of an angle computed there); beyond, refused.
    CHECK_NOTHROW(t->alpha_slopes(kPi / 2, -kPi / 2));
    CHECK_THROWS_AS(t->alpha_slopes(kPi / 2 + 1e-6, 0.0), DomainError);
    CHECK_THROWS_AS(t->alpha_slopes(0.0, -2.0), DomainError);
    CHECK_THROWS_AS(t->alpha_slopes(std::nan(""), 0.0), InputError);
  }
}

namespace {
// Two tables at the nodes both hold: each component's difference over the combined standard
// error sqrt(e_a^2 + e_b^2), its rms and its largest magnitude.
struct CommonNodes {
  int components = 0;
  double rms = 0.0, largest = 0.0;
};
CommonNodes common_nodes(const GenericTable& p, const GenericTable& q) {
  CommonNodes r;
  double sum2 = 0.0;
  for (const GenericRow& c : q.rows())
    for (const GenericRow& f : p.rows()) {
      if (f.beta_deg != c.beta_deg || f.gamma_deg != c.gamma_deg) continue;
      for (const auto& [a, b, ea, eb] : {std::array<double, 4>{f.alpha_x, c.alpha_x, f.alpha_x_err, c.alpha_x_err},
                                         std::array<double, 4>{f.alpha_z, c.alpha_z, f.alpha_z_err, c.alpha_z_err}}) {
        const double z = (a - b) / std::hypot(ea, eb);
        sum2 += z * z;
        r.largest = std::max(r.largest, std::abs(z));
        ++r.components;
      }
    }
  r.rms = r.components > 0 ? std::sqrt(sum2 / r.components) : 0.0;
  return r;
}
}  // namespace

TEST_CASE("generic table: the shipped 15-degree table repeats the 30-degree one at their common nodes", "[generic]") {
  // Two independent DEM sweeps of the same medium and plate (data/tables/generic15_glass_ding2011
  // and generic_glass_ding2011: beds prepared apart, the runs in other code versions, so other
  // trajectories): at the 49 nodes both hold, each component's difference over the combined
  // standard error sqrt(e15^2 + e30^2) is a unit normal if the block errors are honest.
  // Measured: rms 0.93 over 98 components, largest 3.04. Bounds: rms below 1.5 (the mirror
  // checks found the run-to-run scatter up to about twice the block errors for alpha_x) and no
  // component beyond 4.
  const GenericTable fine = GenericTable::read_csv(test::source_path("data/tables/generic15_glass_ding2011.csv"));
  const GenericTable& coarse = test::dem_generic();
  REQUIRE(fine.has_errors());
  REQUIRE(fine.betas_deg().size() == 13);
  REQUIRE(fine.gammas_deg().size() == 13);
  const CommonNodes c = common_nodes(fine, coarse);
  REQUIRE(c.components == 98);
  INFO("rms " << c.rms << ", largest " << c.largest << " combined standard errors");
  CHECK(c.rms < 1.5);
  CHECK(c.largest < 4.0);
}

TEST_CASE("generic table: the shipped 10-degree table repeats the 15-degree one at their common nodes", "[generic]") {
  // data/tables/generic10_glass_ding2011 (sessions 18-19, its own bed) against generic15 (sessions
  // 11-13, another bed), as the test above: at their 49 common nodes (0, +-30, +-60, +-90 on both
  // axes) each component's difference over the combined standard error. Measured: rms 1.09 over
  // 98 components, largest 3.91 (beds differ by a little more than the block errors; docs/dem.md
  // 5c, "the noise floor between beds"). Bounds as above: rms below 1.5, none beyond 4.
  const GenericTable ten = GenericTable::read_csv(test::source_path("data/tables/generic10_glass_ding2011.csv"));
  const GenericTable fifteen = GenericTable::read_csv(test::source_path("data/tables/generic15_glass_ding2011.csv"));
  REQUIRE(ten.has_errors());
  REQUIRE(ten.betas_deg().size() == 19);
  REQUIRE(ten.gammas_deg().size() == 19);
  const CommonNodes c = common_nodes(ten, fifteen);
  REQUIRE(c.components == 98);
  INFO("rms " << c.rms << ", largest " << c.largest << " combined standard errors");
  CHECK(c.rms < 1.5);
  CHECK(c.largest < 4.0);
}

TEST_CASE("generic table: the shipped refined table reads, and its probes file holds its own interpolation",
          "[generic]") {
  // data/tables/generic_refined_glass_ding2011.csv: the 15-degree grid plus +-37.5 and +-52.5
  // degrees on both axes (17 x 17 nodes), and beside it the DEM probes off the grid with the
  // table's interpolation there, as the sweep wrote them. Reading the table and interpolating
  // must give those columns back to the CSV's printed digits (17 significant: 1e-12 relative
  // of the table's largest |alpha| covers the rounding): the two files belong together.
  const GenericTable t = GenericTable::read_csv(test::source_path("data/tables/generic_refined_glass_ding2011.csv"));
  REQUIRE(t.has_errors());
  const std::vector<double> g{-90, -75, -60, -52.5, -45, -37.5, -30, -15, 0, 15, 30, 37.5, 45, 52.5, 60, 75, 90};
  CHECK(t.betas_deg() == g);
  CHECK(t.gammas_deg() == g);
  std::ifstream in(test::source_path("data/tables/generic_refined_glass_ding2011.csv.probes.csv"));
  REQUIRE(in);
  std::string line;
  double largest = 0.0;
  for (const GenericRow& r : t.rows()) largest = std::max({largest, std::abs(r.alpha_x), std::abs(r.alpha_z)});
  int probes = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("beta_deg", 0) == 0) continue;
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::stod(cell));
    REQUIRE(v.size() >= 8);
    const auto a = t.alpha(deg2rad(v[0]), deg2rad(v[1]));
    INFO("probe (" << v[0] << ", " << v[1] << ")");
    CHECK(std::abs(a[0] - v[6]) <= 1e-12 * largest);
    CHECK(std::abs(a[1] - v[7]) <= 1e-12 * largest);
    ++probes;
  }
  CHECK(probes == 4);
}

TEST_CASE("generic table: the crease interpolant keeps the kink along gamma = -beta that the tensor one smears",
          "[generic]") {
  // creased(): a V across u = beta + gamma = 0 (the plate moving edge-on; the DEM's alpha_z
  // goes from 0.000 to 0.034 N/cm^3 across it, docs/model.md section 6), smooth on each side.
  // The crease interpolant must stay within crease_bound of it everywhere: along beta at fixed u,
  // |d^k/dbeta^k| <= 0.3 + 0.2 2^k for alpha_z and 0.6 2^k for alpha_x; along u, 1.3 and 0.5.
  // The tensor one cannot: across the kink it errs by about h/4 times the jump in slope (2).
  const double step = 15.0, h = deg2rad(step);
  const GenericTable crease = creased_table(step, GenericInterpolant::crease);
  const GenericTable tensor = creased_table(step, GenericInterpolant::tensor);
  CHECK(crease.interpolant() == GenericInterpolant::crease);
  CHECK(tensor.interpolant() == GenericInterpolant::tensor);
  CHECK(creased_table(step, GenericInterpolant::automatic).interpolant() == GenericInterpolant::crease);
  const double bz = crease_bound(h, 0.3 + 1.6, 0.3 + 3.2, 1.3, 1.3), bx = crease_bound(h, 4.8, 9.6, 0.5, 0.5);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> U(-kPi / 2, kPi / 2), near(-h, h);
  double worst_c[2] = {0, 0}, worst_t = 0;
  for (int k = 0; k < 20000; ++k) {
    const double b = U(rng), g = k % 2 ? U(rng) : std::clamp(-b + near(rng), -kPi / 2, kPi / 2);  // half near it
    const auto e = creased(b, g), c = crease.alpha(b, g), t = tensor.alpha(b, g);
    for (int q = 0; q < 2; ++q) worst_c[q] = std::max(worst_c[q], std::abs(c[q] - e[q]));
    worst_t = std::max(worst_t, std::abs(t[1] - e[1]));
  }
  INFO("crease: largest errors " << worst_c[0] << " (bound " << bx << "), " << worst_c[1] << " (bound " << bz
                                 << "); tensor alpha_z " << worst_t);
  CHECK(worst_c[0] <= bx);
  CHECK(worst_c[1] <= bz);
  CHECK(worst_t > 0.05);  // h / 4 * 2 = 0.13 at the worst point: the smear the crease removes
  // On the crease itself the interpolant is the 1D Hermite along it (no smoothing across), and
  // just off it the two sides' slopes differ: one-sided quotients across u = 0 at (0.3, -0.3).
  const double d = 1e-6;
  const double up = (crease.alpha(0.3, -0.3 + d)[1] - crease.alpha(0.3, -0.3)[1]) / d;
  const double down = (crease.alpha(0.3, -0.3)[1] - crease.alpha(0.3, -0.3 - d)[1]) / d;
  CHECK(up == Approx(1.0 + 0.3 * std::cos(-0.3)).margin(0.05));  // d/dgamma of |sin u| is +1 just above
  CHECK(down == Approx(-1.0 + 0.3 * std::cos(-0.3)).margin(0.05));
  // The slopes follow the interpolant here too (central differences away from the crease).
  for (int k = 0; k < 500; ++k) {
    const double b = U(rng) * 0.95, g = U(rng) * 0.95;
    if (std::abs(b + g) < 1e-3) continue;
    const auto s = crease.alpha_slopes(b, g);
    const double e = 1e-6;
    for (int q = 0; q < 2; ++q) {
      CHECK(std::abs(s[2 + q] - (crease.alpha(b + e, g)[q] - crease.alpha(b - e, g)[q]) / (2 * e)) <= 1e-4);
      CHECK(std::abs(s[4 + q] - (crease.alpha(b, g + e)[q] - crease.alpha(b, g - e)[q]) / (2 * e)) <= 1e-4);
    }
  }
  // with_interpolant keeps the rows; crease on a grid that is not uniform alike is refused.
  CHECK(tensor.with_interpolant(GenericInterpolant::crease).alpha(0.4, -0.1) == crease.alpha(0.4, -0.1));
  const GenericTable refined =
      GenericTable::read_csv(test::source_path("data/tables/generic_refined_glass_ding2011.csv"));
  CHECK(refined.interpolant() == GenericInterpolant::tensor);
  CHECK_THROWS_WITH(refined.with_interpolant(GenericInterpolant::crease),
                    Contains("crease interpolant needs a uniform grid with the same step"));
  CHECK(test::dem_generic().interpolant() == GenericInterpolant::crease);  // the shipped default, 30 degrees
}
