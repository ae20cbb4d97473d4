#include <catch2/catch.hpp>

#include <cmath>

#include "grft/plane/adaptive2d.hpp"
#include "grft/plane/reference2d.hpp"
#include "grft/media/wedge_model.hpp"

using namespace grft;

TEST_CASE("tolerance: the error estimate bounds the true error on the primitives", "[adaptive2d]") {
  const Medium2D table = WedgeModel().to_table(1.0);
  const Medium2D li = Li2013();
  const double D = 0.0254;
  const CrossSection shapes[] = {CrossSection::cylinder(D), CrossSection::half_cylinder(D),
                                 CrossSection::half_cylinder(D, false), CrossSection::ellipse(0.04, 0.015)};
  int checked = 0;
  for (const Medium2D* m : {&table, &li})
    for (const auto& s : shapes)
      for (double depth : {0.04, 0.3 * D})
        for (double tol : {1e-2, 1e-3, 1e-4}) {
          INFO(s.name() << " depth " << depth << " tol " << tol);
          const AdaptiveResult2D a = integrate_to_tolerance(*m, s, {depth, 0.1}, tol);
          const Wrench2D ref = integrate_reference(*m, s, {depth, 0.1});
          const double truth = std::hypot(a.wrench.Fx - ref.Fx, a.wrench.Fz - ref.Fz) / std::hypot(ref.Fx, ref.Fz);
          REQUIRE(a.converged);
          CHECK(a.error_estimate <= tol);
          CHECK(truth <= a.error_estimate);  // the estimate is an upper bound
          CHECK(truth <= tol);
          ++checked;
        }
  CHECK(checked == 48);
}

TEST_CASE("tolerance: polygonal sections are exact in one evaluation, bad targets are refused", "[adaptive2d]") {
  const Medium2D m = WedgeModel().to_table(1.0);
  const AdaptiveResult2D a = integrate_to_tolerance(m, CrossSection::square(0.02), {0.04, 0.1}, 1e-6);
  CHECK(a.segments == 0);
  CHECK(a.error_estimate == 0.0);
  CHECK(a.wrench.Fx == integrate(m, CrossSection::square(0.02).discretise(4), {0.04, 0.1}).Fx);
  CHECK_THROWS_WITH(integrate_to_tolerance(m, CrossSection::cylinder(0.02), {0.04, 0.1}, 0.0),
                    Catch::Contains("tolerance"));
  CHECK_THROWS_WITH(integrate_to_tolerance(m, CrossSection::cylinder(0.02), {0.04, 0.1}, 2.0),
                    Catch::Contains("below 1"));
  // An unreachable target within the cap says so instead of pretending.
  const AdaptiveResult2D b = integrate_to_tolerance(m, CrossSection::cylinder(0.02), {0.04, 0.1}, 1e-15, {}, 64);
  CHECK_FALSE(b.converged);
  CHECK(b.error_estimate > 1e-15);
}
