// Model choice on the same body and motion: the plate table from the DEM sweep
// (data/tables/dem_glass_ding2011.csv), the plate table from the wedge model, Li 2013 (via
// Treers, zeta 0.33 N/cm^3 for glass beads) and the 3D-RFT (rho_c 1530 kg/m^3, mu 0.36,
// mu_surface 0.27), all through the same 3D evaluator at the same resolution, on the paper's
// three rods (2.54 cm, 10 cm long, centre 4 cm = 12.5 PD deep), a sphere (R 2 cm, 5 cm deep)
// and a box moving along its long axis (where the leading rule at n . v = 0 decides), each
// moving +x at 0.1 m/s. The spread between models is the modelling uncertainty a user takes
// on by picking one; the time is what each costs.
// Prints CSV: body,model,elements,Fx_N,Fy_N,Fz_N,ns_per_eval,runs,machine.
// Usage: grft_bench_model_choice [DEM_TABLE.csv]
#include <cstdio>
#include <memory>
#include <string>

#include <grft/grft.hpp>

#include "timing.hpp"

using namespace grft;
using Eigen::Vector3d;

int main(int argc, char** argv) {
  const std::string dem_path = argc > 1 ? argv[1] : GRFT_SOURCE_DIR "/data/tables/dem_glass_ding2011.csv";
  const PlateTable dem = PlateTable::read_csv(dem_path);
  const PlateTable wedge = WedgeModel().to_table(1.0);
  const struct {
    const char* name;
    Medium3D law;
  } models[] = {{"table-dem", PlateTable3D(dem)},
                {"table-wedge", PlateTable3D(wedge)},
                {"li2013", Li3D()},
                {"rft3d", Rft3D()}};
  const double D = 0.0254, L = 0.1;
  const struct {
    const char* name;
    TriMesh mesh;
    double depth;
  } bodies[] = {{"cylinder", primitives::cylinder(D, L, 256), 0.04},
                {"square", primitives::extrude(CrossSection::square(D), L, 256), 0.04},
                {"half-cylinder", primitives::half_cylinder(D, L, 256), 0.04},
                {"sphere", primitives::sphere(0.02, 128, 65), 0.05},
                {"box-along-axis", primitives::box(0.1, 0.03, 0.02, 0.0025), 0.05}};
  const std::string mach = bench::machine();
  std::printf("body,model,elements,Fx_N,Fy_N,Fz_N,ns_per_eval,runs,machine\n");
  volatile double sink = 0;
  for (const auto& b : bodies) {
    const auto surface = std::make_shared<const Surface>(b.mesh);
    for (const auto& m : models) {
      const Evaluator ev(surface, m.law);
      auto ws = ev.make_workspace();
      Pose X;
      X.p_WB = Vector3d(0, 0, -b.depth);
      Twist V;
      V.v_WB = Vector3d(0.1, 0, 0);
      const Wrench3D w = ev.evaluate(X, V, {}, ws);
      const double ns = bench::median_ns([&] { sink = sink + ev.evaluate(X, V, {}, ws).F.x(); }, 300);
      std::printf("%s,%s,%zu,%.5f,%.5f,%.5f,%.0f,%d,%s\n", b.name, m.name, b.mesh.faces.size(), w.F.x(), w.F.y(),
                  w.F.z(), ns, bench::kRuns, mach.c_str());
    }
  }
  return 0;
}
