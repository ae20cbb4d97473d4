#include <catch2/catch.hpp>

#include "grft/angles.hpp"
#include "grft/error.hpp"
#include "grft/media/li2013.hpp"

using namespace grft;

// The published values are given to 3 decimals: compare within half a unit of the last digit
// plus rounding of the coefficients themselves.
constexpr double kPublishedTol = 6e-4;

TEST_CASE("Li 2013: generic stresses match the published values", "[li2013]") {
  const Li2013 li(1.0);
  struct Case {
    double beta, gamma, az, ax;
  };
  const Case cases[] = {{0, 0, 0.375, 0.136},         {kPi / 4, 0, 0.363, 0.341},
                        {-kPi / 4, 0, 0.049, 0.165},  {kPi / 2, 0, 0.037, 0.370},
                        {0, kPi / 2, 1.000, 0.000},   {kPi / 4, kPi / 2, 0.564, 0.219},
                        {-kPi / 4, kPi / 2, 0.564, -0.219}};
  for (const auto& c : cases) {
    const auto a = li.generic(c.beta, c.gamma);
    INFO("beta " << c.beta << " gamma " << c.gamma);
    CHECK(a[0] == Approx(c.ax).margin(kPublishedTol));
    CHECK(a[1] == Approx(c.az).margin(kPublishedTol));
  }
}

TEST_CASE("Li 2013: folding is pi-periodic in beta and a mirror in gamma", "[li2013]") {
  const Li2013 li(1.0);
  for (double b = -1.5; b <= 1.5; b += 0.3)
    for (double g = -1.5; g <= 1.5; g += 0.3) {
      const auto a = li.generic(b, g), ap = li.generic(b + kPi, g);
      CHECK(ap[0] == Approx(a[0]).margin(1e-14));
      CHECK(ap[1] == Approx(a[1]).margin(1e-14));
      // Moving the other way horizontally: beta -> -beta, alpha_x -> -alpha_x.
      const auto m = li.generic(-b, kPi - g);
      CHECK(m[0] == Approx(-a[0]).margin(1e-14));
      CHECK(m[1] == Approx(a[1]).margin(1e-14));
    }
}

TEST_CASE("Li 2013: mapped to grft's frame, drag opposes the motion", "[li2013][convention]") {
  const Li2013 li(Li2013::kZetaGlassBeads);
  const auto v = li.horizontal_per_depth(kPi / 2);  // vertical plate moving along +x
  CHECK(v[0] < 0.0);
  CHECK(v[0] == Approx(-0.370 * li.zeta()).epsilon(2e-3));
  for (int i = 0; i <= 180; i += 5) CHECK(li.horizontal_per_depth(deg2rad(i))[0] < 0.0);
  // alpha = 45 (leading face looks down) is Li's beta = +pi/4; alpha = 135 is beta = -pi/4.
  CHECK(li.horizontal_per_depth(deg2rad(45))[1] == Approx(0.363 * li.zeta()).epsilon(2e-3));
  CHECK(li.horizontal_per_depth(deg2rad(135))[1] == Approx(0.049 * li.zeta()).epsilon(1e-2));
}

TEST_CASE("Li 2013: a sampled table reproduces the law at its rows", "[li2013]") {
  const Li2013 li(2.0e5);
  const PlateTable t = li.to_table(0.05, 5.0);
  for (const auto& r : t.rows()) {
    const double a = deg2rad(r.alpha_deg);
    const auto k = li.horizontal_per_depth(a), kt = t.horizontal_per_depth(a);
    CHECK(kt[0] == Approx(k[0]).margin(1e-9 * li.zeta()));
    CHECK(kt[1] == Approx(k[1]).margin(1e-9 * li.zeta()));
  }
  // Li's two-sided plate pushes up on an upward-facing leading face (alpha = pi): as published
  // that pulls the face outward (sigma < 0); the default tension rule removes that normal part
  // (sigma = 0 to rounding) and keeps the tangential one.
  const Li2013 published(2.0e5, Li2013Coefficients::generic(), TensionRule::allowed);
  const PlateTable tp = published.to_table(0.05, 5.0);
  CHECK(tp.sigma(kPi) < 0.0);
  CHECK(t.sigma(kPi) == Approx(0.0).margin(1e-12 * std::abs(tp.sigma(kPi))));
  CHECK(t.tau(kPi) == Approx(tp.tau(kPi)).epsilon(1e-12));
  CHECK(t.metadata().get("tension") == "clipped");
  CHECK_THROWS_AS(Li2013(-1.0), InputError);
}

TEST_CASE("Li 2013: the tension rule removes the outward normal part and keeps the rest", "[li2013][tension]") {
  // Against the published law (TensionRule::allowed) at every 2 degrees of plate angle and 15
  // of direction: where the published stress pushes the face in (f . n <= 0) the two are the
  // same; where it pulls (f . n > 0), the clipped one has f . n = 0 and the same tangential part
  // f . t, to rounding of the published stress's size.
  const Li2013 clipped, published(Li2013::kZetaGlassBeads, Li2013Coefficients::generic(), TensionRule::allowed);
  REQUIRE(clipped.tension() == TensionRule::clipped);
  int pulled = 0;
  for (int a = -180; a < 180; a += 2)
    for (int g = -90; g <= 90; g += 15) {
      const double al = deg2rad(a), ga = deg2rad(g);
      const auto p = published.per_depth(al, ga), c = clipped.per_depth(al, ga);
      const double nx = std::sin(al), nz = -std::cos(al), tol = 1e-12 * std::hypot(p[0], p[1]);
      const double pn = p[0] * nx + p[1] * nz, cn = c[0] * nx + c[1] * nz;
      const double pt = p[0] * -nz + p[1] * nx, ct = c[0] * -nz + c[1] * nx;
      INFO("alpha " << a << " gamma " << g);
      CHECK(std::abs(ct - pt) <= tol);
      if (pn <= 0.0) {
        CHECK(cn == pn);
      } else {
        ++pulled;
        CHECK(std::abs(cn) <= tol);
      }
    }
  // Li's fit pulls on faces over a good part of its domain (the reason for the rule).
  CHECK(pulled > 200);
  // The horizontal form is the same law at gamma = 0.
  for (int a = 0; a <= 180; a += 5)
    CHECK(clipped.horizontal_per_depth(deg2rad(a)) == clipped.per_depth(deg2rad(a), 0.0));
}
