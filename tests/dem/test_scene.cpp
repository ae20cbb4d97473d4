// Bed preparation, drags, statistics, checkpoints, the sweep and the wedge fit on small scenes.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>

#include "dem_fixtures.hpp"
#include "grft/dem/checkpoint.hpp"
#include "grft/dem/stats.hpp"
#include "grft/dem/sweep.hpp"
#include "grft/dem/wedge_fit.hpp"
#include "grft/io.hpp"
#include "grft/plane/section.hpp"
#include "grft/media/wedge_model.hpp"
#include "grft/angles.hpp"

using namespace grft::dem;
using grft::test::small_bed;

namespace {
using grft::kPi;  // grft/angles.hpp
std::string tmp(const std::string& name) { return std::string(GRFT_TEST_TMP) + "/" + name; }
}  // namespace

TEST_CASE("dem stats: MSER finds the end of a transient, block errors, drift", "[dem]") {
  std::mt19937 rng(5);
  std::normal_distribution<double> N(0.0, 1.0);
  std::vector<double> x(2000);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 10.0 + 20.0 * std::exp(-double(i) / 40.0) + N(rng);
  const std::size_t d = mser_truncation(x);
  // The transient is below the noise after 40 ln 20 = 120 samples; MSER cuts near there.
  CHECK(d >= 60);
  CHECK(d <= 400);
  // i.i.d. noise: the block standard error is sigma / sqrt(n) within the scatter of a
  // 10-block estimate (chi distribution with 9 degrees of freedom: +-50% covers > 95%).
  std::vector<double> iid(10000);
  for (double& v : iid) v = 3.0 + N(rng);
  const BlockMean b = block_mean(iid);
  CHECK(b.mean == Approx(3.0).margin(4.0 / 100.0));
  CHECK(b.stderr_ == Approx(1.0 / 100.0).epsilon(0.5));
  std::vector<double> ramp(101);
  for (std::size_t i = 0; i < ramp.size(); ++i) ramp[i] = 100.0 + 0.1 * double(i);
  CHECK(relative_drift(ramp) == Approx(10.0 / 105.0).epsilon(1e-12));  // +10 over a mean of 105
  CHECK_THROWS_AS(mser_truncation(std::vector<double>(10, 1.0)), grft::InputError);
}

TEST_CASE("dem bed: a small bed reaches the target fraction and settles", "[dem]") {
  const auto& b = small_bed();
  INFO("grains " << b.report.grains << ", bulk fraction " << b.report.bulk_fraction);
  // The paper: 0.62 +- 0.01. A small bed (12 PD) has wall layers that loosen it; measured 0.62.
  CHECK(b.report.bulk_fraction == Approx(0.62).margin(0.015));
  CHECK(b.report.rms_speed < 0.01);
  // Surface: the grain volume spread at the bulk fraction over the box gives nearly the same
  // height (the half-fraction crossing differs by the surface roughness, < 1 PD).
  double vol = 0;
  const auto& g = b.world->grains();
  for (std::size_t i = 0; i < g.size(); ++i) vol += 4.0 / 3.0 * kPi * std::pow(g.r[i], 3);
  const double h_equiv = vol / (b.report.bulk_fraction * b.world->box().lx * b.world->box().ly);
  CHECK(std::abs(b.report.surface_z - h_equiv) < kPD);
  // The bed's largest overlap is within the paper's 0.2% of a diameter... at rest under 12 PD
  // of grains the contact forces are small.
  CHECK(b.world->max_overlap_ratio() < 0.002);
}

TEST_CASE("dem drag: a plate dragged through a small bed feels drag against the motion", "[dem]") {
  const auto& b = small_bed();
  DragConfig c = grft::test::small_drag(1.5);
  c.length = 31.3 * kPD;
  c.flow_field = true;
  c.snapshot_vtk = tmp("drag_grains.vtk");
  std::remove(c.snapshot_vtk.c_str());
  const double alpha = kPi / 2;
  const auto plate = grft::CrossSection::plate(3 * kPD, 0.1 * kPD, alpha);
  const DragResult r = drag(*b.world, b.report.surface_z, plate, {std::sin(alpha), -std::cos(alpha)}, c);
  CHECK(r.fx.mean < 0);
  CHECK(r.lead_x.mean < 0);
  // The snapshot: a legacy-VTK point cloud with one point per grain left after insertion.
  const std::string vtk = grft::read_file(c.snapshot_vtk);
  CHECK(vtk.rfind("# vtk DataFile Version 3.0", 0) == 0);
  CHECK(vtk.find("POINTS " + std::to_string(r.grains) + " double") != std::string::npos);
  CHECK(vtk.find("VECTORS angular_velocity double") != std::string::npos);
  // A vertical plate's leading side carries the drag; the trailing side nearly nothing.
  double trail = 0;
  for (std::size_t s = r.steady_from; s < r.trail_fx.size(); ++s) trail += r.trail_fx[s];
  trail /= double(r.trail_fx.size() - r.steady_from);
  CHECK(std::abs(trail) < 0.2 * std::abs(r.lead_x.mean));
  const PlateStress ps = plate_stress(r, alpha, 3 * kPD, c.length);
  CHECK(ps.sigma > 0);
  CHECK(ps.sigma == Approx(-r.lead_x.mean / (3 * kPD * c.length)).epsilon(1e-9));  // n = +x at 90 deg
  // Grains ahead move forward and up: an up-flow region exists.
  CHECK(r.flow.area > 0);
  CHECK(r.flow.psi > 0);
  CHECK(r.flow.psi < kPi / 2);
  // Edge-on (alpha = 0) the leading face is the bottom face, sliding backwards over the
  // grains: tau < 0. Every face contact has the face's normal, so Coulomb bounds the face's
  // stress exactly: |tau| <= mu_pi sigma. Contacts on the thin front end (the edge-on drag,
  // normal along -x, i.e. along -t) are not the face's: counted there, tau / sigma was -0.55.
  const auto flat = grft::CrossSection::plate(3 * kPD, 0.1 * kPD, 0.0);
  DragConfig c0 = c;
  c0.flow_field = false;
  const DragResult r0 = drag(*b.world, b.report.surface_z, flat, {0.0, -1.0}, c0);
  const PlateStress p0 = plate_stress(r0, 0.0, 3 * kPD, c.length);
  CHECK(p0.sigma > 0);
  CHECK(p0.tau < 0);
  CHECK(p0.tau / p0.sigma >= -0.27 * (1 + 1e-6));
  // Refusals: the intruder must fit in the bed.
  DragConfig deep = c;
  deep.depth = 20 * kPD;
  CHECK_THROWS_WITH(drag(*b.world, b.report.surface_z, plate, {1, 0}, deep), Catch::Contains("floor"));
}

TEST_CASE("dem drag: local surface stress of a cylinder, binned by alpha", "[dem]") {
  const auto& b = small_bed();
  DragConfig c = grft::test::small_drag(1.0);
  c.flow_field = false;
  c.surface_bins = 18;
  const double D = 4 * kPD;
  const DragResult r = drag(*b.world, b.report.surface_z, grft::CrossSection::cylinder(D), {0, 0}, c);
  REQUIRE(r.surface.alpha_deg.size() == 18);
  // The leading half (n_x >= 0) of the circle, split into 18 bins of 10 degrees of tangent
  // angle: each bin holds an arc of D/2 * 10 deg (128 chords of a 4608-gon: 1e-7 short).
  for (std::size_t k = 0; k < 18; ++k) {
    CHECK(r.surface.area[k] == Approx(0.5 * D * kPi / 18 * b.world->box().ly).epsilon(1e-6));
    CHECK(std::isfinite(r.surface.sigma[k]));
  }
  // The front of the cylinder (alpha near 90) pushes the grains: compressive normal stress.
  // Per contact, the normal force pushes the cylinder inwards (-f.n = F_n >= 0) and the
  // friction is at most mu_pi F_n; the depth correction is a positive factor. So, exactly,
  // every bin has sigma >= 0 and |tau| <= mu_pi sigma (a tiny scene: some bins see no grain).
  double total = 0;
  for (std::size_t k = 0; k < 18; ++k) {
    CHECK(r.surface.sigma[k] >= 0);
    CHECK(std::abs(r.surface.tau[k]) <= 0.27 * r.surface.sigma[k] * (1 + 1e-12) + 1e-12);
    total += r.surface.sigma[k];
  }
  CHECK(total > 0);
}

TEST_CASE("dem checkpoint: exact round trip, corrupted files are refused", "[dem]") {
  const auto& b = small_bed();
  const std::string p = tmp("bed.grftdem");
  write_checkpoint(p, *b.world, {b.report.surface_z, b.report.bulk_fraction, 7});
  BedInfo info;
  const World w = read_checkpoint(p, info, 1);
  CHECK(info.surface_z == b.report.surface_z);
  CHECK(info.seed == 7);
  CHECK(w.grains().x == b.world->grains().x);
  CHECK(w.grains().wz == b.world->grains().wz);
  CHECK(w.grains().id == b.world->grains().id);
  CHECK(w.time() == b.world->time());
  const std::string good = grft::read_file(p);
  auto write = [&](const std::string& bytes) {
    std::ofstream(p, std::ios::binary) << bytes;
  };
  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x40;
  write(flipped);
  CHECK_THROWS_WITH(read_checkpoint(p, info), Catch::Contains("checksum"));
  write(good.substr(0, good.size() - 100));
  CHECK_THROWS_WITH(read_checkpoint(p, info), Catch::Contains("truncated"));
  write("GRFTDEM9" + good.substr(8));
  CHECK_THROWS_WITH(read_checkpoint(p, info), Catch::Contains("version"));
  write("not a checkpoint at all");
  CHECK_THROWS_WITH(read_checkpoint(p, info), Catch::Contains("magic"));
  write("");
  CHECK_THROWS_AS(read_checkpoint(p, info), grft::InputError);
  std::remove(p.c_str());
  CHECK_THROWS_AS(read_checkpoint(p, info), grft::InputError);
}

TEST_CASE("dem sweep: a tiny sweep writes a valid table, resumes, and refuses other parameters", "[dem]") {
  const auto& b = small_bed();
  const std::string bed = tmp("sweep_bed.grftdem"), out = tmp("sweep.csv");
  write_checkpoint(bed, *b.world, {b.report.surface_z, b.report.bulk_fraction, 7});
  std::remove(out.c_str());
  std::system(("rm -rf '" + out + ".parts'").c_str());
  SweepConfig c;
  c.bed.lx = b.world->box().lx;
  c.bed.ly = b.world->box().ly;
  c.bed_file = bed;
  c.drag = grft::test::small_drag(1.0);
  c.drag.flow_field = false;
  c.plate_width = 3 * kPD;
  c.alpha_deg = {0, 90, 180};
  const auto rows = plate_sweep(c, out, {});
  REQUIRE(rows.size() == 3);
  const grft::PlateTable t = grft::PlateTable::read_csv(out);
  CHECK(t.metadata().get("source") == "dem");
  CHECK(t.has_errors());
  CHECK(t.rows()[1].sigma_Pa == Approx(rows[1].stress.sigma));
  CHECK(t.rows()[1].sigma_Pa > 0);
  // Resume: every angle is kept (no DEM run: the rows are read back exactly).
  int kept = 0;
  const auto again =
      plate_sweep(c, out, [&](double, const std::string& s) { kept += s.find("kept") != std::string::npos; });
  CHECK(kept == 3);
  CHECK(again[1].stress.sigma == rows[1].stress.sigma);
  // Other parameters into the same work directory are refused.
  SweepConfig other = c;
  other.drag.speed = 0.2;
  CHECK_THROWS_WITH(plate_sweep(other, out, {}), Catch::Contains("other parameters"));
}

TEST_CASE("dem wedge fit: recovers c and alpha_vp from data made by the wedge model", "[dem]") {
  grft::WedgeParameters p = grft::WedgeParameters::ding2011();
  p.c_N = 4.2;
  p.alpha_vp = 100.0 * kPi / 180;
  const grft::WedgeModel m(p);
  grft::PlateTable t = m.to_table(10.0);
  std::vector<FlowRow> flow;
  for (double a = 10; a < 180; a += 10) flow.push_back({a, m.weight(a * kPi / 180), 44.0});
  const WedgeFit f = fit_wedge(t, flow);
  // Exact data: the least-squares optimum is the generating point, up to the solver's
  // tolerances and the finite-difference Jacobian (1e-6 relative).
  CHECK(f.c_N == Approx(4.2).epsilon(1e-6));
  CHECK(f.alpha_vp * 180 / kPi == Approx(100.0).epsilon(1e-6));
  CHECK(f.sigma_rms < 1e-6 * 4000);
}

TEST_CASE("dem: the tables whose grains do not roll reproduce the paper's saturation of tau/sigma at mu_pi",
          "[dem]") {
  // data/tables/dem_glass_ding2011_rolling.csv (the medium data/media/glass_ding2011_rolling.json)
  // and dem_glass_ding2011_norotation.csv (--no-rotation), both in the sweep's bed at 20 PD: the
  // paper says |tau/sigma| saturates to mu_pi = 0.27 at small and large alpha; here within 3
  // standard errors of tau/sigma at 0, 15, 165 and 180 degrees (the literal law's table gives
  // 0.12-0.15 there and would fail). And the Coulomb bound of the face holds exactly.
  const grft::PlateTable rolling =
      grft::PlateTable::read_csv(GRFT_SOURCE_DIR "/data/tables/dem_glass_ding2011_rolling.csv");
  const grft::PlateTable still =
      grft::PlateTable::read_csv(GRFT_SOURCE_DIR "/data/tables/dem_glass_ding2011_norotation.csv");
  CHECK(rolling.metadata().get("mu_roll") == "0.2");
  CHECK(rolling.metadata().get("medium_file") == "data/media/glass_ding2011_rolling.json");
  CHECK(still.metadata().get("grain_rotation") == "off");
  const double mu_pi = 0.27;
  for (const grft::PlateTable* t : {&rolling, &still}) {
    for (const auto& r : t->rows()) {
      INFO((t == &rolling ? "rolling" : "no rotation") << ", alpha " << r.alpha_deg << ": tau/sigma "
                                                       << r.tau_Pa / r.sigma_Pa);
      CHECK(std::abs(r.tau_Pa) <= mu_pi * r.sigma_Pa);
      if (r.alpha_deg <= 15 || r.alpha_deg >= 165) {
        const double ratio = std::abs(r.tau_Pa / r.sigma_Pa);
        const double err = ratio * std::hypot(r.tau_err_Pa / r.tau_Pa, r.sigma_err_Pa / r.sigma_Pa);
        CHECK(std::abs(ratio - mu_pi) < 3 * err + 0.005);  // 0.005: half the last digit the paper gives (0.27)
      }
    }
  }
}

TEST_CASE("dem: the shipped DEM table carries its provenance and obeys the Coulomb bound", "[dem]") {
  const grft::PlateTable t = grft::PlateTable::read_csv(GRFT_SOURCE_DIR "/data/tables/dem_glass_ding2011.csv");
  const auto& m = t.metadata();
  CHECK(m.get("source") == "dem");
  // Made with the defaults of this code: a changed default must come with a new table.
  const ContactLaw law;
  const DragConfig drag;
  const BedConfig bed;
  auto value = [&](const char* key) {
    double v = std::nan("");
    INFO(key);
    REQUIRE(grft::parse_double(m.get(key), v));
    return v;
  };
  CHECK(value("contact_k") == law.k);
  CHECK(value("contact_gn") == law.gn);
  CHECK(value("mu_pi") == law.mu_pi);
  CHECK(value("slip_speed_m_s") == law.slip_speed);
  CHECK(value("speed_m_s") == drag.speed);
  CHECK(value("travel_m") == drag.travel);
  CHECK(value("bed_lx_m") == bed.lx);
  CHECK(value("max_overlap") == bed.numerics.max_overlap);
  CHECK(t.depth() == drag.depth);
  CHECK(m.has("code"));
  CHECK(m.has("grains"));
  CHECK(value("bed_bulk_fraction") == Approx(0.62).margin(0.01));  // the paper's 0.62 +- 0.01
  // Every contact on the leading face has the face's normal and |F_t| <= mu_pi F_n, so the
  // face's mean stresses obey |tau| <= mu_pi sigma exactly; and sigma > 0 at every angle.
  for (const auto& r : t.rows()) {
    INFO("alpha " << r.alpha_deg);
    CHECK(r.sigma_Pa > 0);
    CHECK(std::abs(r.tau_Pa) <= law.mu_pi * r.sigma_Pa);
    CHECK(r.sigma_err_Pa > 0);
  }
}

TEST_CASE("dem checkpoint: version 4 keeps grain classes, and a bed check compares them", "[dem]") {
  GrainSpec spec;
  spec.class_diameters = {0.002, 0.003, 0.004};
  spec.class_fractions = {0.2, 0.5, 0.3};
  spec.d_small = 0.002;
  spec.d_large = 0.004;
  spec.validate();
  Grains g;
  g.add(0.05, 0.006, 0.02, 1.0e-3, spec.mass(2e-3));
  g.add(0.06, 0.006, 0.02, 2.0e-3, spec.mass(4e-3));
  World w(Box{0.1, 0.02}, spec, ContactLaw{}, Numerics{}, std::move(g));
  const std::string path = tmp("classes.grftdem");
  write_checkpoint(path, w, {0.03, 0.6, 5});
  BedInfo info;
  World r = read_checkpoint(path, info);
  CHECK(r.spec().class_diameters == spec.class_diameters);
  CHECK(r.spec().class_fractions == spec.class_fractions);
  CHECK(r.spec().mean_diameter() == spec.mean_diameter());
  {  // a corrupted class count (rehashed, so only the count is wrong) is refused by name
    std::string bytes = grft::read_file(path);
    bytes.resize(bytes.size() - 8);
    const std::uint64_t bad = 5000;
    std::memcpy(&bytes[16 + 27 * 8], &bad, 8);  // after the 27 scalars of version 5
    const std::uint64_t h = fnv1a64(bytes.data(), bytes.size());
    bytes.append(reinterpret_cast<const char*>(&h), 8);
    BedInfo i2;
    CHECK_THROWS_WITH(parse_checkpoint(bytes, "bad", i2), Catch::Contains("grain class count"));
  }
  BedConfig c;
  c.grains = spec;
  c.lx = 0.1;
  c.ly = 0.02;
  CHECK_NOTHROW(require_bed_matches(r, c, path));
  CHECK(bed_identity(c).find("grain_classes: 0.002:0.2 0.003:0.5 0.004:0.3") != std::string::npos);
  c.grains.class_fractions = {0.3, 0.4, 0.3};
  CHECK_THROWS_WITH(require_bed_matches(r, c, path), Catch::Contains("grain classes"));
}

TEST_CASE("dem checkpoint: version 2 keeps a material law and walls in y", "[dem]") {
  ContactLaw law;
  law.youngs_modulus = 2e8;
  law.poisson_ratio = 0.2;
  Grains g;
  g.add(0.05, 0.006, 0.02, 1.5e-3, GrainSpec{}.mass(3e-3));
  World w(Box{0.1, 0.02, false}, GrainSpec{}, law, Numerics{}, std::move(g));
  const std::string path = tmp("material.grftdem");
  write_checkpoint(path, w, {0.03, 0.6, 5});
  BedInfo info;
  const World r = read_checkpoint(path, info);
  CHECK(r.law().youngs_modulus == 2e8);
  CHECK(r.law().poisson_ratio == 0.2);
  CHECK_FALSE(r.box().periodic_y);
  CHECK(r.dt() == w.dt());
}

TEST_CASE("dem checkpoint: version 5 keeps the Hookean normal law, and a bed check compares it", "[dem]") {
  ContactLaw law;
  law.hooke = true;
  law.k = 2.6e4;
  law.gn = 0.06;
  Grains g;
  g.add(0.05, 0.006, 0.02, 1.5e-3, GrainSpec{}.mass(3e-3));
  const World w = grft::test::world_of(std::move(g), law);
  const std::string path = std::string(GRFT_TEST_TMP) + "/hooke.grftdem";
  write_checkpoint(path, w, {0.03, 0.6, 5});
  BedInfo info;
  World r = read_checkpoint(path, info);
  CHECK(r.law().hooke);
  CHECK(r.law().k == law.k);
  CHECK(r.dt() == w.dt());  // the Hookean period sets the step
  BedConfig c;
  c.law = law;
  c.lx = w.box().lx;
  c.ly = w.box().ly;
  CHECK_NOTHROW(require_bed_matches(r, c, path));
  c.law.hooke = false;
  CHECK_THROWS_WITH(require_bed_matches(r, c, path), Catch::Contains("Hookean"));
  CHECK(bed_identity(c).find("contact_normal") == std::string::npos);
  c.law.hooke = true;
  CHECK(bed_identity(c).find("contact_normal: hooke") != std::string::npos);
  // The settling criterion is part of a bed's identity (--settle-speed).
  CHECK(bed_identity(c).find("settle_speed_m_s: 0.005") != std::string::npos);
  c.settle_speed = 0.02;
  CHECK(bed_identity(c).find("settle_speed_m_s: 0.02") != std::string::npos);
}
