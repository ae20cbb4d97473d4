#include <catch2/catch.hpp>

#include <cmath>

#include "grft/angles.hpp"
#include "grft/plane/integrate2d.hpp"
#include "grft/plane/reference2d.hpp"
#include "grft/media/medium.hpp"
#include "test_common.hpp"

using namespace grft;

namespace {
const PlateTable& wedge_table() {
  static const PlateTable t = PlateTable::read_csv(test::source_path("data/tables/wedge_ding2011.csv"));
  return t;
}
// The quadrature is asked for 1e-10 relative; allow two orders for the error estimate's slack.
constexpr double kQuadTol = 1e-8;

struct Study {
  double order_fx, order_fz, err_fx, err_fz;  // observed orders over the last doubling; errors at Nmax
};

// Mesh sum at N = 64 ... 1024 against the quadrature over the exact outline.
Study converge(const Medium2D& m, const CrossSection& s, const Placement2D& p) {
  const Wrench2D ref = integrate_reference(m, s, p);
  const double scale = std::abs(ref.Fx) + std::abs(ref.Fz);
  double ex[5], ez[5];
  int i = 0;
  for (int n = 64; n <= 1024; n *= 2, ++i) {
    const Wrench2D w = integrate(m, s.discretise(n), p);
    ex[i] = std::abs(w.Fx - ref.Fx) / scale;
    ez[i] = std::abs(w.Fz - ref.Fz) / scale;
  }
  // Least-squares slope of log(error) against log(N) over the five resolutions.
  const auto slope = [](const double* e) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int k = 0; k < 5; ++k) {
      const double x = std::log(64.0 * (1 << k)), y = std::log(std::max(e[k], 1e-300));
      sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    return -(5 * sxy - sx * sy) / (5 * sxx - sx * sx);
  };
  return {slope(ex), slope(ez), ex[4], ez[4]};
}
}  // namespace

TEST_CASE("reference: the mesh sum converges to the quadrature at second order", "[reference2d][convergence]") {
  // Li as published (smooth in the plate angle) and with the default tension rule, whose
  // clip leaves a kink (C0) where the law's normal stress changes sign: the segment holding it
  // errs by O(h^2) with a sign and size set by where the kink falls, so the observed order
  // wanders between 1.2 and 2 (measured); the floor for it is 1.0, and the error at 1024
  // segments the same 2e-5.
  const Medium2D table = wedge_table();
  const Medium2D li = test::li_published(), clipped = Li2013();
  const double D = 0.0254;
  struct Case {
    const char* what;
    CrossSection s;
    double depth;
  };
  const Case cases[] = {
      {"cylinder, submerged", CrossSection::cylinder(D), 0.04},
      {"cylinder, crossing the surface", CrossSection::cylinder(D), 0.3 * D},
      {"half cylinder", CrossSection::half_cylinder(D), 0.04},
      {"half cylinder flipped", CrossSection::half_cylinder(D, false), 0.04},
      {"ellipse", CrossSection::ellipse(0.04, 0.015), 0.03},
  };
  for (const Medium2D* m : {&table, &li, &clipped})
    for (const auto& c : cases) {
      INFO(c.what << " (" << describe(*m) << ")");
      const Study st = converge(*m, c.s, {c.depth, 0.1});
      // Inscribed polygons with midpoint-normal edges: O(N^-2) for a smooth integrand.
      // The surface cut and the table's C1 kinks may cost a little; 1.8 is the floor.
      const double floor = m == &clipped ? 1.0 : 1.8;
      CHECK(st.order_fx > floor);
      CHECK(st.order_fz > floor);
      CHECK(st.err_fx < 2e-5);
      CHECK(st.err_fz < 2e-5);
    }
}

TEST_CASE("reference: polygonal shapes are exact in the mesh sum", "[reference2d]") {
  const Medium2D m = wedge_table();
  const CrossSection shapes[] = {CrossSection::square(0.0254), CrossSection::plate(0.025, 0.002, deg2rad(35)),
                                 CrossSection::plate(0.025, 0.0, deg2rad(120)),
                                 CrossSection::polygon({{0, 0}, {0.02, -0.01}, {0.03, 0.01}, {0.01, 0.02}})};
  for (const auto& s : shapes)
    for (double depth : {0.04, 0.005, 0.0}) {
      INFO(s.name() << " at depth " << depth);
      const Placement2D p{depth, 0.1};
      const Wrench2D a = integrate(m, s.discretise(16), p), b = integrate_reference(m, s, p);
      const double scale = std::abs(b.Fx) + std::abs(b.Fz);
      CHECK(std::abs(a.Fx - b.Fx) <= kQuadTol * scale);
      CHECK(std::abs(a.Fz - b.Fz) <= kQuadTol * scale);
      CHECK(std::abs(a.My - b.My) <= kQuadTol * scale * 0.03);  // lever arms are ~3 cm
    }
}

TEST_CASE("reference: torque converges too, and matches the shift rule", "[reference2d]") {
  const Medium2D m = wedge_table();
  const CrossSection s = CrossSection::half_cylinder(0.0254);
  const Placement2D p{0.02, 0.1};
  const Wrench2D ref = integrate_reference(m, s, p);
  const Wrench2D fine = integrate(m, s.discretise(2048), p);
  const double scale = (std::abs(ref.Fx) + std::abs(ref.Fz)) * 0.0254;
  CHECK(std::abs(fine.My - ref.My) < 1e-5 * scale);
  Options2D o;
  o.moment_point = Eigen::Vector2d(0.1, 0.05);
  const Wrench2D refq = integrate_reference(m, s, p, o);
  CHECK(std::abs(refq.My - ref.about(*o.moment_point).My) < kQuadTol * scale * 10);
}
