// Speed against error for the table's angular resolution: a plate table sampled every `step`
// degrees (a subset of the rows of the 1-degree wedge table) and interpolated by Steffen's
// method, against the full 1-degree table, on the paper's three rods at 12.5 PD (mesh sum,
// 1024 segments per turn for both, so only the table differs). Prints CSV:
//   step_deg,rows,shape,rel_err_Fx,rel_err_Fz,ns_per_eval,runs,machine
// ns_per_eval is the median of 7 timed batches. Usage: grft_bench_table_resolution
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include <grft/grft.hpp>

#include "timing.hpp"

using grft::bench::median_ns;

int main() {
  using namespace grft;
  const PlateTable full = WedgeModel().to_table(1.0);
  const double D = 0.0254;
  struct Rod {
    const char* name;
    Polygon2 poly;
  };
  const Rod rods[] = {{"cylinder", CrossSection::cylinder(D).discretise(1024)},
                      {"square", CrossSection::square(D).discretise(1024)},
                      {"half-cylinder", CrossSection::half_cylinder(D).discretise(1024)}};
  const Placement2D at{0.04, 0.1};
  std::printf("step_deg,rows,shape,rel_err_Fx,rel_err_Fz,ns_per_eval,runs,machine\n");
  const std::string mach = grft::bench::machine();
  volatile double sink = 0;
  for (int step : {1, 2, 3, 5, 10, 15, 20, 30, 45}) {
    std::vector<PlateRow> rows;
    for (const auto& r : full.rows())
      if (static_cast<int>(std::lround(r.alpha_deg)) % step == 0) rows.push_back(r);
    const Medium2D coarse = PlateTable(rows, full.metadata());
    for (const auto& rod : rods) {
      const Wrench2D ref = integrate(Medium2D(full), rod.poly, at);
      const Wrench2D w = integrate(coarse, rod.poly, at);
      const double ns = median_ns([&] { sink = sink + integrate(coarse, rod.poly, at).Fz; }, 400);
      std::printf("%d,%zu,%s,%.3e,%.3e,%.0f,%d,%s\n", step, rows.size(), rod.name,
                  std::abs(w.Fx - ref.Fx) / std::abs(ref.Fx), std::abs(w.Fz - ref.Fz) / std::abs(ref.Fz), ns,
                  grft::bench::kRuns, mach.c_str());
    }
  }
  return 0;
}
