// Speed against error for the 2D engine: mesh sum at N segments per turn against the GSL
// quadrature reference, for the paper's rods and an ellipse, with the shipped wedge table.
// Prints CSV: shape,depth_m,N,edges,rel_err_Fx,rel_err_Fz,Fx_N,Fz_N,ns_per_eval (median of
// kRuns = 7 timed batches),reference_ns_over_eval (the quadrature's time as the baseline
// ratio),runs,machine. Usage: grft_bench_convergence_2d [table.csv]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include <grft/grft.hpp>

#include "timing.hpp"

using grft::bench::median_ns;

int main(int argc, char** argv) {
  using namespace grft;
  const Medium2D m = argc > 1 ? PlateTable::read_csv(argv[1]) : WedgeModel().to_table(1.0);
  const double D = 0.0254;
  struct Case {
    const char* name;
    CrossSection s;
    double depth;
  };
  const Case cases[] = {{"cylinder", CrossSection::cylinder(D), 0.04},
                        {"square", CrossSection::square(D), 0.04},
                        {"cylinder-crossing", CrossSection::cylinder(D), 0.3 * D},
                        {"half-cylinder", CrossSection::half_cylinder(D), 0.04},
                        {"half-cylinder-flipped", CrossSection::half_cylinder(D, false), 0.04},
                        {"ellipse", CrossSection::ellipse(0.04, 0.015), 0.03}};
  std::printf(
      "shape,depth_m,N,edges,rel_err_Fx,rel_err_Fz,Fx_N,Fz_N,ns_per_eval,reference_ns_over_eval,runs,machine\n");
  const std::string mach = grft::bench::machine();
  volatile double sink = 0;
  for (const auto& c : cases) {
    const Placement2D p{c.depth, 0.1};
    const Wrench2D ref = integrate_reference(m, c.s, p);
    const double ref_ns = median_ns([&] { sink = sink + integrate_reference(m, c.s, p).Fz; }, 3);
    for (int n = 16; n <= 4096; n *= 2) {
      const Polygon2 poly = c.s.discretise(n);
      const Wrench2D w = integrate(m, poly, p);
      const double ns = median_ns([&] { sink = sink + integrate(m, poly, p).Fz; }, std::max(1, 200000 / n));
      std::printf("%s,%g,%d,%zu,%.3e,%.3e,%.6f,%.6f,%.0f,%.0f,%d,%s\n", c.name, c.depth, n, poly.vertices.size(),
                  std::abs(w.Fx - ref.Fx) / std::abs(ref.Fx), std::abs(w.Fz - ref.Fz) / std::abs(ref.Fz), w.Fx, w.Fz,
                  ns, ref_ns / ns, grft::bench::kRuns, mach.c_str());
    }
    std::printf("%s,%g,reference,,0,0,%.6f,%.6f,%.0f,1,%d,%s\n", c.name, c.depth, ref.Fx, ref.Fz, ref_ns,
                grft::bench::kRuns, mach.c_str());
  }
  // The wedge model's sigma peak with the paper's parameters.
  const WedgeModel wm;
  double best = 0, at = 0;
  for (int i = 0; i <= 18000; ++i) {
    const double s = wm.sigma(deg2rad(0.01 * i));
    if (s > best) best = s, at = 0.01 * i;
  }
  std::printf("# wedge sigma peak %.1f Pa at %.2f deg\n", best, at);
  WedgeParameters p20 = WedgeParameters::ding2011();
  p20.repose_angle = deg2rad(20);
  std::printf("# repose 20 deg: %s\n", WedgeModel(p20).validity_report().c_str());
  return sink == 12345.678 ? 1 : 0;
}
