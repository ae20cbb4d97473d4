// The private Steffen interpolant (src/media/interp.hpp) against GSL's own evaluation.
#include <catch2/catch.hpp>

#include <gsl/gsl_interp.h>

#include <cmath>
#include <random>

#include "media/interp.hpp"

TEST_CASE("Steffen interpolant: Hermite evaluation equals gsl_interp_eval", "[interp]") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (bool uniform : {true, false}) {
    std::vector<double> x(40), y(40);
    double xi = 0;
    for (int i = 0; i < 40; ++i) {
      x[i] = xi;
      xi += uniform ? 0.1 : 0.02 + 0.2 * u(rng);
      y[i] = std::sin(3 * x[i]) + (u(rng) < 0.2 ? 1.0 : 0.0);  // kinks and steps
    }
    const grft::detail::SteffenInterp f(x, y);
    gsl_interp* g = gsl_interp_alloc(gsl_interp_steffen, x.size());
    gsl_interp_init(g, x.data(), y.data(), x.size());
    for (int k = 0; k <= 4000; ++k) {
      const double t = x.front() + (x.back() - x.front()) * k / 4000.0;
      // Same cubic in another algebraic form: agreement to a few ulps of the data's scale.
      REQUIRE(f(t) == Approx(gsl_interp_eval(g, x.data(), y.data(), t, nullptr)).margin(1e-14));
    }
    // At the nodes: the data, to rounding of t = (x - x_i)/h.
    for (std::size_t i = 0; i < x.size(); ++i) REQUIRE(f(x[i]) == Approx(y[i]).margin(4e-16));
    gsl_interp_free(g);
  }
}
