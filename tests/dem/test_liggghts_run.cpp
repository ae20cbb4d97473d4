// Slow-labelled (kept out of the default ctest run; `ctest --preset slow` runs it): exports a
// small mesh scene, runs it with LIGGGHTS through the exported run-liggghts script (1 MPI rank,
// a few seconds), imports the series and compares it with grft's own run of the same scene on
// the same bed.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>

#include "dem_fixtures.hpp"
#include "grft/body/trimesh.hpp"
#include "grft/dem/liggghts.hpp"
#include "lammps_scene.hpp"

using namespace grft;
using namespace grft::dem;

TEST_CASE("LIGGGHTS runs an exported mesh scene: a drag, then a turn, as grft's DEM runs it", "[dem][liggghts][slow]") {
  const auto& b = test::small_bed3();
  const World& bed = *b.world;
  const BedInfo info{b.report.surface_z, b.report.bulk_fraction, 3};
  const TriMesh sphere = primitives::sphere(1.5 * kPD, 16, 8);
  MeshIntrusionConfig cfg;
  cfg.depth = 3 * kPD;
  cfg.start_x = 0.35 * bed.box().lx;
  const double t = 1.0 * kPD / 0.1;
  cfg.motion = {{{0.1, 0.0, 0.0}, {0.0, 0.0, 0.0}, t}, {{0.0, 0.0, 0.0}, {0.0, 20.0, 0.0}, t}};
  cfg.sample_steps = std::lround(t / bed.dt() / 25);
  const std::string dir = test::fresh_dir("liggghts_run");
  export_liggghts(bed, info, sphere, "sphere", cfg, "glass", dir);
  REQUIRE(std::system(("'" + dir + "/run-liggghts' 1").c_str()) == 0);
  const EngineImport im = import_liggghts(dir);
  const IntrusionResult own = intrude_mesh(bed, info.surface_z, sphere, "sphere", cfg);
  REQUIRE(im.result.segments.size() == 2);
  // The engine moved the body as grft does: its reference point (the origin) within rounding.
  CHECK(im.max_origin_error < 1e-9);
  CHECK(im.result.particle_steps_per_second > 0);
  CHECK(im.version.find("LIGGGHTS") != std::string::npos);
  const SegmentSummary &drag = im.result.segments[0], &turn = im.result.segments[1];
  const SegmentSummary &own_drag = own.segments[0], &own_turn = own.segments[1];
  REQUIRE(drag.has_stats);
  REQUIRE(turn.has_stats);
  INFO("drag: LIGGGHTS F_x " << drag.fx.mean << " +- " << drag.fx.stderr_ << ", grft " << own_drag.fx.mean << " +- "
                             << own_drag.fx.stderr_ << "; turn: M_y " << turn.torque.mean << " +- "
                             << turn.torque.stderr_ << ", grft " << own_turn.torque.mean << " +- "
                             << own_turn.torque.stderr_);
  // Physics: the grains resist the drag (F_x < 0) and the turn (M_y against omega_y > 0).
  CHECK(drag.fx.mean < -3 * drag.fx.stderr_);
  CHECK(turn.torque.mean < -3 * turn.torque.stderr_);
  // The two engines on the same grains, law and motion: within 4 combined standard errors (a
  // short, unsteady run; 4 keeps a chance failure below 1e-4 per component).
  auto agree = [](const BlockMean& a, const BlockMean& c) {
    return std::abs(a.mean - c.mean) < 4 * std::hypot(a.stderr_, c.stderr_);
  };
  CHECK(agree(drag.fx, own_drag.fx));
  CHECK(agree(drag.fz, own_drag.fz));
  CHECK(agree(turn.torque, own_turn.torque));
}
