#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "grft/angles.hpp"
#include "grft/error.hpp"
#include "grft/media/wedge_model.hpp"
#include "test_common.hpp"

using namespace grft;
using Catch::Contains;

TEST_CASE("wedge model: the paper's parameters give sigma peaking between 40 and 60 degrees", "[wedge]") {
  const WedgeModel m;
  REQUIRE(m.invalid_intervals().empty());
  double best = -1, at = -1;
  for (int i = 0; i <= 1800; ++i) {
    const double a = deg2rad(0.1 * i), s = m.sigma(a);
    REQUIRE(std::isfinite(s));
    REQUIRE(s >= 0.0);
    if (s > best) best = s, at = 0.1 * i;
  }
  CHECK(at > 40.0);
  CHECK(at < 60.0);
  CHECK(m.sigma(0.0) == 0.0);  // W = c sin(alpha) vanishes at both ends
  CHECK(m.sigma(kPi) == 0.0);
}

TEST_CASE("wedge model: the paper's friction statements and the square rod's lift", "[wedge][convention]") {
  const WedgeModel m;
  const double mu_pi = m.parameters().mu_pi;
  CHECK(m.tau(deg2rad(1)) / m.sigma(deg2rad(1)) == Approx(-mu_pi).margin(0.005));
  CHECK(m.tau(deg2rad(60)) == Approx(0.0).margin(1e-9));
  for (double a : {136.0, 150.0, 179.0}) CHECK(m.tau(deg2rad(a)) / m.sigma(deg2rad(a)) == Approx(mu_pi));
  const PlateTable t = m.to_table();
  CHECK(t.fz(kPi / 2) > 0.0);  // positive f_z at 90 degrees: the square rod's small lift
  CHECK(t.fz(deg2rad(45)) > 0.0);
  CHECK(t.fz(deg2rad(150)) < 0.0);
}

TEST_CASE("wedge model: closed forms in each regime", "[wedge]") {
  const WedgeParameters p = WedgeParameters::ding2011();
  const WedgeModel m(p);
  const double psi = p.flow_angle, g = p.repose_angle, lw = p.plate_length_m * p.plate_width_m;
  const auto beta = [&](double a) { return std::atan(default_mu_eff(a, p.mu_pi)); };
  // P: alpha = 120 deg
  const double a = deg2rad(120);
  const double sp = p.c_N * std::sin(a) / lw * std::cos(beta(a)) * std::sin(psi + g) / std::sin(a - beta(a) - psi - g);
  CHECK(m.sigma(a) == Approx(sp).epsilon(1e-13));
  CHECK(m.regime(a) == WedgeModel::Regime::P);
  // VP: alpha = 45 deg
  const double b = deg2rad(45), bp = beta(p.alpha_vp);
  const double sv = p.c_N * std::sin(b) / lw * std::cos(beta(b)) * std::sin(psi + g) /
                    std::sin(p.alpha_vp - bp - psi - g) * std::sin(p.alpha_vp - bp - g) / std::sin(b - beta(b) - g);
  CHECK(m.sigma(b) == Approx(sv).epsilon(1e-13));
  CHECK(m.regime(b) == WedgeModel::Regime::VP);
}

TEST_CASE("wedge model: continuous at alpha_vp", "[wedge]") {
  const WedgeModel m;
  const double vp = m.parameters().alpha_vp;
  const double left = m.sigma(std::nextafter(vp, 0.0)), right = m.sigma(vp);
  CHECK(m.regime(std::nextafter(vp, 0.0)) == WedgeModel::Regime::VP);
  // |d sigma/d alpha| < 1e5 Pa/rad here, times one ulp of alpha (~2e-16): far below 1e-9 relative.
  CHECK(left == Approx(right).epsilon(1e-9));
}

TEST_CASE("wedge model: default mu_eff curve is monotone and meets the paper's statements", "[wedge]") {
  const double mu = 0.27;
  CHECK(default_mu_eff(0.0, mu) == -mu);
  CHECK(default_mu_eff(deg2rad(60), mu) == Approx(0.0).margin(1e-15));
  CHECK(default_mu_eff(deg2rad(135), mu) == Approx(mu));
  CHECK(default_mu_eff(deg2rad(170), mu) == mu);
  double prev = -1;
  for (int i = 0; i <= 1800; ++i) {
    const double v = default_mu_eff(deg2rad(0.1 * i), mu);
    REQUIRE(v >= prev - 1e-15);
    prev = v;
  }
}

TEST_CASE("wedge model: singular parameter sets are found, reported and refused", "[wedge][errors]") {
  SECTION("the experimental repose angle 20 deg makes sin(alpha - beta - gamma) <= 0 at small alpha") {
    WedgeParameters p = WedgeParameters::ding2011();
    p.repose_angle = deg2rad(20);
    const WedgeModel m(p);
    REQUIRE(m.invalid_intervals().size() == 1);
    const auto& iv = m.invalid_intervals()[0];
    CHECK(iv.lo == 0.0);
    // At the interval's upper end the VP denominator is zero (root refined to 1e-12 rad).
    const double beta = std::atan(default_mu_eff(iv.hi, p.mu_pi));
    CHECK(std::abs(std::sin(iv.hi - beta - p.repose_angle)) < 1e-10);
    CHECK(rad2deg(iv.hi) > 1.0);
    CHECK(rad2deg(iv.hi) < 15.0);
    CHECK_FALSE(m.valid_at(deg2rad(1)));
    CHECK(m.valid_at(deg2rad(30)));
    CHECK_THROWS_AS(m.sigma(deg2rad(1)), DomainError);
    CHECK_THROWS_WITH(m.sigma(deg2rad(1)), Contains("not valid") && Contains("sin(alpha - beta - gamma)"));
    CHECK_THROWS_WITH(m.to_table(), Contains("cannot tabulate") && Contains("deg"));
    CHECK(m.sigma(deg2rad(30)) > 0.0);
  }
  SECTION("alpha_vp too small: the whole VP regime and the start of P are invalid") {
    WedgeParameters p = WedgeParameters::ding2011();
    p.alpha_vp = deg2rad(50);
    const WedgeModel m(p);
    REQUIRE(m.invalid_intervals().size() == 2);
    CHECK(m.invalid_intervals()[0].lo == 0.0);
    CHECK(m.invalid_intervals()[0].hi == p.alpha_vp);
    CHECK(m.invalid_intervals()[1].lo == Approx(p.alpha_vp));
    CHECK(m.validity_report().find("regime P") != std::string::npos);
    CHECK_THROWS_AS(m.sigma(deg2rad(45)), DomainError);
    CHECK(m.sigma(deg2rad(120)) > 0.0);
  }
  SECTION("bad parameters name themselves") {
    WedgeParameters p = WedgeParameters::ding2011();
    p.c_N = -1;
    CHECK_THROWS_WITH(WedgeModel(p), Contains("c_N"));
    p = WedgeParameters::ding2011();
    p.flow_angle = deg2rad(95);
    CHECK_THROWS_WITH(WedgeModel(p), Contains("flow_angle"));
    p = WedgeParameters::ding2011();
    p.plate_width_m = std::nan("");
    CHECK_THROWS_WITH(WedgeModel(p), Contains("plate_width_m") && Contains("finite"));
  }
}

TEST_CASE("wedge model: random parameters never give a silent inf, NaN or negative stress", "[wedge][errors]") {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int refused = 0, evaluated = 0;
  for (int k = 0; k < 200; ++k) {
    WedgeParameters p = WedgeParameters::ding2011();
    p.flow_angle = deg2rad(5 + 80 * u(rng));
    p.repose_angle = deg2rad(40 * u(rng));
    p.alpha_vp = deg2rad(1 + 179 * u(rng));
    p.mu_pi = 0.8 * u(rng);
    const WedgeModel m(p);
    for (int i = 0; i <= 360; ++i) {
      const double a = deg2rad(0.5 * i);
      try {
        const double s = m.sigma(a);
        REQUIRE(std::isfinite(s));
        REQUIRE(s >= 0.0);
        REQUIRE(m.valid_at(a));
        ++evaluated;
      } catch (const DomainError&) {
        REQUIRE_FALSE(m.valid_at(a));
        ++refused;
      }
    }
  }
  CHECK(refused > 0);  // the sample does reach singular sets
  CHECK(evaluated > 0);
}

TEST_CASE("wedge model: mu_eff can come from a table", "[wedge]") {
  const PlateTable t = WedgeModel().to_table(5.0);
  const WedgeModel m(WedgeParameters::ding2011(), mu_eff_from_table(t));
  // The table's mu_eff is the default curve sampled every 5 deg: agreement to interpolation error.
  for (double a : {20.0, 60.0, 100.0, 150.0})
    CHECK(m.mu_eff(deg2rad(a)) == Approx(default_mu_eff(deg2rad(a), 0.27)).margin(2e-3));
  CHECK(m.sigma(deg2rad(50)) == Approx(WedgeModel().sigma(deg2rad(50))).epsilon(5e-3));
}
