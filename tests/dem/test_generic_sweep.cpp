// The generic (beta, gamma) sweep: a small plate in the shared small bed (about 600 grains), a
// 3 x 3 grid of six runs, a few seconds in a release build.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "grft/dem/checkpoint.hpp"
#include "grft/dem/generic_sweep.hpp"
#include "grft/error.hpp"
#include "grft/io.hpp"
#include "grft/plane/section.hpp"

using namespace grft::dem;
using grft::GenericFace;
using grft::GenericTable;
using Catch::Contains;

namespace {
// A 2 PD plate 5 PD deep in a bed of 16 x 3.6 x 12 PD (about 800 grains; the shared small bed
// is too short for a drag with the margin behind): 0.5 PD of settling, a 2.2 PD window (enough
// depth change for a slope: kDepthFitGrains).
GenericSweepConfig small_generic() {
  GenericSweepConfig c;
  c.bed.lx = 16 * kPD;
  c.bed.ly = 3.6 * kPD;
  c.bed.depth = 12 * kPD;
  c.bed.seed = 7;
  c.bed.settle_speed = 0.01;
  c.bed.settle_min_time = 0.03;
  c.beta_deg = {-90, 0, 90};
  c.gamma_deg = {-90, 0, 90};
  c.depth = 5 * kPD;
  c.settle_travel = 0.5 * kPD;
  c.window_travel = 2.2 * kPD;
  c.plate_width = 2 * kPD;
  c.length = c.bed.ly;
  return c;
}
const GenericPoint& node(const std::vector<GenericPoint>& p, double b, double g) {
  for (const auto& q : p)
    if (q.beta_deg == b && q.gamma_deg == g) return q;
  FAIL("no node " << b << ", " << g);
  return p.front();
}
}  // namespace

TEST_CASE("dem generic sweep: a plate pushed down, pulled up and dragged, the reduction, and a resumed run", "[dem]") {
  const std::string dir = std::string(GRFT_TEST_TMP) + "/generic", out = dir + "/g.csv";
  const std::string bed = out + ".parts/bed.grftdem";  // prepared by the sweep
  std::system(("rm -rf '" + dir + "' && mkdir -p '" + dir + "'").c_str());
  const GenericSweepConfig c = small_generic();
  const auto pts = generic_sweep(c, out);
  REQUIRE(pts.size() == 9);
  // The beta = -90 nodes are the beta = 90 plate, returned filled.
  CHECK(node(pts, -90, 0).ax == node(pts, 90, 0).ax);
  CHECK(node(pts, -90, 90).az == node(pts, 90, 90).az);
  const GenericPoint &down = node(pts, 0, 90), &up = node(pts, 0, -90), &drag = node(pts, 90, 0);
  INFO("down " << down.az << " +- " << down.az_err << ", up " << up.az << " +- " << up.az_err << ", drag " << drag.ax
               << " +- " << drag.ax_err << " N/m^3");
  // Pushed down, the medium lifts the plate; pulled up, it holds it down; and far less (Li's fit:
  // 1.0 against -0.25 zeta): there is no symmetry (beta, gamma) -> (-beta, -gamma) under gravity.
  CHECK(down.az > 3 * down.az_err);
  CHECK(up.az < -3 * up.az_err);
  CHECK(down.az > 2.0 * std::abs(up.az));
  // A vertical plate dragged: alpha_x > 0 opposes the motion in Li's frame; most of it on the
  // leading face.
  CHECK(drag.ax > 3 * drag.ax_err);
  CHECK(drag.lead_ax > 0.5 * drag.ax);
  // Pushed down, the leading face is the bottom one, which carries most of the lift.
  CHECK(down.lead_az > 0.5 * down.az);
  // The window is centred on the reference depth; slopes only where the depth moved.
  CHECK(0.5 * (down.depth_from + down.depth_to) == Approx(c.depth).margin(0.1 * kPD));
  CHECK(down.depth_to - down.depth_from == Approx(c.window_travel).margin(0.1 * kPD));
  CHECK(std::isfinite(down.slope_az));
  CHECK(std::isnan(drag.slope_az));

  // The reduction, recomputed from the series of the same (deterministic) run in the same bed:
  // at gamma = 0 the depth is constant, so alpha_x is minus the window's mean F_x over w l z.
  {
    BedInfo info;
    const World w = read_checkpoint(bed, info, c.bed.numerics.threads);
    const IntrusionResult r =
        intrude(w, info.surface_z, grft::CrossSection::plate(c.plate_width, c.plate_thickness, M_PI / 2),
                generic_motion(c, 90, 0));
    const SegmentSummary& win = r.segments.at(1);
    std::vector<double> fx;
    for (std::size_t s = win.first; s < win.end; ++s) fx.push_back(-r.fx_at(s));
    const BlockMean m = block_mean(fx);  // the sweep's estimator: 10 block means
    const double scale = c.plate_width * c.length * r.depth[win.first];
    CHECK(drag.ax == Approx(m.mean / scale).epsilon(1e-9));
    CHECK(drag.ax_err == Approx(m.stderr_ / scale).epsilon(1e-9));
    CHECK(drag.samples == win.end - win.first);
  }

  // Li's zeta in one run (calibrate_zeta) in the same bed: the pushed-down node's alpha_z, to
  // the bit (the same deterministic run); unsymmetrised, so the raw node.
  {
    GenericSweepConfig cc = c;
    cc.bed_file = bed;
    const Calibration z = calibrate_zeta(cc);
    CHECK(z.zeta == down.az);
    CHECK(z.zeta_err == down.az_err);
    CHECK(z.node.ax == down.ax);
  }

  // The table: read back with both faces; the fold lines hold exactly.
  const GenericTable whole = GenericTable::read_csv(out, GenericFace::whole),
                     lead = GenericTable::read_csv(out, GenericFace::leading);
  CHECK(GenericTable::read_csv(out).metadata().get("columns_read") ==
        "whole");  // the default, by evidence (docs/model_error.md)
  CHECK(whole.alpha(0.0, M_PI / 2)[1] == Approx(down.az));
  CHECK(lead.alpha(M_PI / 2, 0.0)[0] == Approx(drag.lead_ax));
  CHECK(whole.metadata().get("source") == "dem");
  CHECK(whole.metadata().has("mirror_check_alpha_x_sigmas"));

  // A probe off the grid: run in the sweep's bed, set against the table's interpolation there,
  // written to g.csv.probes.csv; a second call keeps it.
  GenericPoint probe;
  {
    const auto pr = probe_generic(c, out, {{90.0, 45.0}});
    REQUIRE(pr.size() == 1);
    probe = pr[0].node;
    const auto a = whole.alpha(M_PI / 2, M_PI / 4);
    CHECK(pr[0].table_az == a[1]);
    CHECK(pr[0].sigmas_z == Approx((a[1] - pr[0].node.az) / pr[0].node.az_err));
    CHECK(pr[0].node.az > 0.0);  // pushed down and forward: lifted
    CHECK(std::ifstream(out + ".probes.csv").good());
    const auto again = probe_generic(c, out, {{90.0, 45.0}});
    CHECK(again[0].node.az == pr[0].node.az);
    CHECK_THROWS_WITH(probe_generic(c, out, {{100.0, 0.0}}), Contains("[-90, 90]"));
  }

  // Run again: every node is kept from its part file, and the table is the same.
  const std::string first = grft::read_file(out);
  int kept = 0;
  generic_sweep(c, out, [&](double, const std::string& s) { kept += s.find("kept from") != std::string::npos; });
  CHECK(kept == 6);
  CHECK(grft::read_file(out) == first);
  // A work directory from before the grid left its identity (its parameters.txt names the grid)
  // still resumes. A different grid in the same bed reuses every node run there, the probe
  // included: gamma = 45 added runs only beta = 0 there, and the beta = 90 row is the probe's.
  grft::write_file_atomic(out + ".parts/parameters.txt", [&](std::ostream& o) { o << generic_identity(c, true); });
  {
    GenericSweepConfig refined = c;
    refined.beta_deg = {-90, 0, 90};
    refined.gamma_deg = {-90, 0, 45, 90};
    const std::string out2 = dir + "/refined.csv";
    std::system(("cp -r '" + out + ".parts' '" + out2 + ".parts'").c_str());
    int ran = 0;
    const auto rp = generic_sweep(refined, out2, [&](double, const std::string& s) {
      ran += s.find("alpha = (") != std::string::npos;  // the line of a node just run
    });
    CHECK(ran == 1);
    REQUIRE(rp.size() == 12);
    CHECK(node(rp, 90, 45).az == probe.az);
    CHECK(node(rp, 90, 45).ax_err == probe.ax_err);
    CHECK(node(rp, 90, 90).az == node(pts, 90, 90).az);
    CHECK(GenericTable::read_csv(out2).metadata().get("gamma_deg") == "-90 0 45 90");
  }
  CHECK(generic_sweep(c, out).size() == 9);  // the migrated directory resumes
  // Other parameters in the same work directory are refused.
  GenericSweepConfig other = c;
  other.speed = 0.05;
  CHECK_THROWS_WITH(generic_sweep(other, out), Contains("other parameters"));
}

TEST_CASE("dem generic sweep: grids and paths that cannot make a table are refused before any run", "[dem]") {
  GenericSweepConfig c = small_generic();
  c.beta_deg = {-90, 0, 45, 90};  // not symmetric
  CHECK_THROWS_WITH(c.validate(), Contains("symmetric"));
  c.beta_deg = {-90, 0, 90};
  c.gamma_deg = {0, 45, 90};  // does not start at -90
  CHECK_THROWS_WITH(c.validate(), Contains("[-90, 90]"));
  c.gamma_deg = {-90, 0, 90};
  c.depth = 2 * kPD;  // moving straight down it would start above the surface
  CHECK_THROWS_WITH(c.validate(), Contains("below the surface"));
}

TEST_CASE("dem generic table CSV: fold lines symmetrised and the mirror differences recorded", "[dem]") {
  GenericSweepConfig c = small_generic();
  c.beta_deg = {-90, -45, 0, 45, 90};
  std::vector<GenericPoint> p;
  for (double g : c.gamma_deg)
    for (double b : c.beta_deg) {
      GenericPoint q;
      q.beta_deg = b;
      q.gamma_deg = g;
      q.ax = 10 + b + g;  // not mirror-symmetric: the writer must make it so
      q.az = 100 + 2 * b + g;
      q.ax_err = q.az_err = q.lead_ax_err = q.lead_az_err = 1.0;
      q.lead_ax = 0.5 * q.ax;
      q.lead_az = 0.5 * q.az;
      q.slope_ax = q.slope_az = q.slope_ax_err = q.slope_az_err = std::nan("");
      p.push_back(q);
    }
  BedReport bed;
  const std::string text = generic_table_csv(c, p, bed);
  const GenericTable t = GenericTable::parse_csv(text, "synthetic", GenericFace::whole);
  const auto row = [&](double b, double g) {
    for (const auto& r : t.rows())
      if (r.beta_deg == b && r.gamma_deg == g) return r;
    FAIL("no row");
    return t.rows().front();
  };
  // gamma = 90: (45, 90) and (-45, 90) averaged: alpha_z (100 + 90 +- 90) / 2 each, alpha_x the
  // odd part ((10 + 45 + 90) - (10 - 45 + 90)) / 2 = 45; errors sqrt(2) / 2.
  CHECK(row(45, 90).alpha_z == Approx(190.0));
  CHECK(row(-45, 90).alpha_z == Approx(190.0));
  CHECK(row(45, 90).alpha_x == Approx(45.0));
  CHECK(row(-45, 90).alpha_x == Approx(-45.0));
  CHECK(row(45, 90).alpha_z_err == Approx(std::sqrt(0.5)));
  CHECK(row(0, 90).alpha_x == 0.0);
  // beta = -90 is the beta = 90 plate at every gamma.
  for (double g : c.gamma_deg) {
    CHECK(row(-90, g).alpha_x == row(90, g).alpha_x);
    CHECK(row(-90, g).alpha_z == row(90, g).alpha_z);
  }
  CHECK(row(90, 0).alpha_z == Approx(100 + 180.0));  // inside the domain: untouched
  // The differences of the pairs in units of their combined error: alpha_z (45: 190 - (-90 + 190)) / sqrt 2.
  CHECK_THAT(t.metadata().get("mirror_check_alpha_z_sigmas"), Contains(grft::format_double(180.0 / std::sqrt(2.0))));
}
