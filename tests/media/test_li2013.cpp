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
  CHECK(t.sigma(kPi) < 0.0);  // Li's two-sided plate pushes up on an upward-facing leading face
  CHECK_THROWS_AS(Li2013(-1.0), InputError);
}
