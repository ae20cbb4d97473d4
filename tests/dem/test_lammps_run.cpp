// Slow-labelled (kept out of the default ctest run; `ctest --preset slow` runs it): exports the
// small scene, runs it with LAMMPS through the exported run-lammps script (1 MPI rank, 2,760
// steps, about a second), imports the force series and checks it physically.
#include <catch2/catch.hpp>

#include <cstdlib>

#include "grft/dem/lammps.hpp"
#include "lammps_scene.hpp"

using namespace grft;
using namespace grft::dem;

TEST_CASE("LAMMPS runs the exported scene and its force has the right sign and magnitude", "[dem][lammps][slow]") {
  const auto& bed = test::small_bed();
  const SweepConfig cfg = test::lammps_scene({90});
  const std::string dir = test::fresh_dir("lammps_run");
  const BedInfo info = test::small_bed_info();
  export_lammps(*bed.world, info, cfg, dir);
  REQUIRE(std::system(("'" + dir + "/run-lammps' 1").c_str()) == 0);
  const auto got = import_lammps(dir);
  REQUIRE(got.size() == 1);
  const LammpsAngle& a = got[0];
  INFO("sigma " << a.stress.sigma << " +- " << a.stress.sigma_err << " Pa, tau " << a.stress.tau << ", Fx "
                << a.result.fx.mean << " N, " << a.particle_steps_per_second << " particle-steps/s");
  // A vertical plate pushed along +x: the grains push back (F_x < 0) and press its leading face.
  CHECK(a.result.fx.mean < 0);
  CHECK(a.result.lead_x.mean < 0);
  CHECK(a.stress.sigma > 0);
  // Magnitude: the lithostatic pressure at the plate's depth, phi rho g d, within a factor of
  // 10 either way (the plate has only started to move: 0.3 PD; the steady value is larger).
  const double p = info.bulk_fraction * bed.world->spec().density * 9.81 * cfg.drag.depth;
  CHECK(a.stress.sigma > 0.1 * p);
  CHECK(a.stress.sigma < 10 * p);
  CHECK(a.procs == 1);
  CHECK(a.particle_steps_per_second > 0);
}

TEST_CASE("LAMMPS runs an exported cylinder and it feels drag", "[dem][lammps][slow]") {
  const auto& bed = test::small_bed();
  const SweepConfig cfg = test::lammps_scene({});
  const std::string dir = test::fresh_dir("lammps_run_rod");
  const BedInfo info = test::small_bed_info();
  const LammpsRod rod{"cylinder", 4 * kPD};
  export_lammps(*bed.world, info, cfg, dir, 0.0, &rod);
  REQUIRE(std::system(("'" + dir + "/run-lammps' 1").c_str()) == 0);
  const auto got = import_lammps(dir);
  REQUIRE(got.size() == 1);
  INFO("Fx " << got[0].result.fx.mean << " +- " << got[0].result.fx.stderr_ << " N");
  CHECK(got[0].result.fx.mean < 0);
  CHECK(got[0].result.fx.mean + 2 * got[0].result.fx.stderr_ < 0);
}
