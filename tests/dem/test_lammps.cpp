#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <sys/stat.h>

#include "dem_fixtures.hpp"
#include "grft/dem/lammps.hpp"
#include "grft/io.hpp"
#include "grft/plane/section.hpp"
#include "lammps_scene.hpp"

using namespace grft;
using namespace grft::dem;
using Catch::Contains;

TEST_CASE("LAMMPS coefficients reproduce the paper's normal law term by term", "[dem][lammps]") {
  // LAMMPS hertz + damping viscoelastic: F = k_n sqrt(R) d^1.5 + eta_n0 sqrt(R d) m_eff d'.
  // With the mapped k_n, eta_n0 this is k d^1.5 + G_n d' d^0.5 for every pair and the walls,
  // to rounding (1e-12 relative).
  const ContactLaw law;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(0, 1);
  for (int c = 0; c < 200; ++c) {
    const double ri = 1e-3 + 2e-3 * U(rng), rj = c % 4 == 0 ? 0.0 : 1e-3 + 2e-3 * U(rng);
    const double mi = 2470 * 4.18879 * ri * ri * ri, mj = rj > 0 ? 2470 * 4.18879 * rj * rj * rj : 0.0;
    const double d = 1e-7 + 3e-5 * U(rng), dd = 0.3 * U(rng);
    const LammpsCoeff k = lammps_coeff(law, law.mu_pp, ri, mi, rj, mj, 2e-6);
    const double R = rj > 0 ? ri * rj / (ri + rj) : ri, m = mj > 0 ? mi * mj / (mi + mj) : mi;
    const double lammps = k.kn * std::sqrt(R) * std::pow(d, 1.5) + k.eta_n0 * std::sqrt(R * d) * m * dd;
    CHECK(lammps == Approx(normal_force(law, d, dd)).epsilon(1e-12));
    // The tangential viscous slope x_gamma_t eta_n equals grft's mu F_n / v_reg at the matching
    // overlap (elastic part: d' = 0), and only there.
    const double eta_n = k.eta_n0 * std::sqrt(R * 2e-6) * m;
    CHECK(k.x_gamma_t * eta_n == Approx(law.mu_pp * normal_force(law, 2e-6, 0) / law.slip_speed).epsilon(1e-12));
  }
  // Frictionless walls get no tangential damping; bad inputs are refused.
  CHECK(lammps_coeff(law, 0.0, 1e-3, 1e-5, 0, 0, 1e-6).x_gamma_t == 0.0);
  CHECK_THROWS_AS(lammps_coeff(law, 0.1, 0.0, 1e-5, 0, 0, 1e-6), InputError);
  CHECK_THROWS_AS(lammps_coeff(law, 0.1, 1e-3, 1e-5, 0, 0, 0.0), InputError);
}

TEST_CASE("LAMMPS coefficients reproduce the Hookean normal law: hooke with damping velocity", "[dem][lammps]") {
  // LAMMPS hooke + damping velocity: F = k_n d + eta_n0 d' for every pair and the walls; the
  // viscous tangential slope x_gamma_t eta_n0 is grft's mu k d / v_reg at the matching overlap.
  ContactLaw law;
  law.hooke = true;
  law.k = 2.6e4;
  law.gn = 0.06;
  for (const double rj : {1.5e-3, 0.0}) {
    const LammpsCoeff k = lammps_coeff(law, law.mu_pp, 1.6e-3, 4.3e-5, rj, rj > 0 ? 3.5e-5 : 0.0, 2e-6);
    CHECK(k.hooke);
    for (const double d : {1e-7, 3e-5})
      CHECK(k.kn * d + k.eta_n0 * 0.2 == Approx(normal_force(law, d, 0.2)).epsilon(1e-14));
    CHECK(k.x_gamma_t * k.eta_n0 == Approx(law.mu_pp * law.k * 2e-6 / law.slip_speed).epsilon(1e-14));
  }
}

TEST_CASE("export writes the same grains and a complete deck, and refuses another scene there", "[dem][lammps]") {
  const auto& bed = test::small_bed();
  const SweepConfig cfg = test::lammps_scene({45, 90});
  const std::string dir = test::fresh_dir("lammps_export");
  const BedInfo info = test::small_bed_info();
  const LammpsExportReport r = export_lammps(*bed.world, info, cfg, dir);
  REQUIRE(r.decks.size() == 2);
  CHECK(r.overlap_ref > 0);
  CHECK(r.overlap_ref < 0.01 * bed.world->spec().d_small);  // a settled bed: overlaps well below 1%
  for (double a : {45.0, 90.0}) {
    std::ostringstream ad;
    ad << dir << "/alpha_" << std::fixed;
    ad.precision(3);
    ad << a;
    const std::string deck = read_file(ad.str() + "/in.drag"), data = read_file(ad.str() + "/data.grains");
    // The grains the plate does not overlap, counted independently of the export.
    World w = copy_world(*bed.world);
    Intruder plate(CrossSection::plate(cfg.plate_width, cfg.plate_thickness, a * 3.141592653589793 / 180));
    plate.position = Eigen::Vector2d(cfg.drag.start_gap - plate.lo().x(), info.surface_z - cfg.drag.depth);
    const std::size_t kept = w.grains().size() - remove_overlapping(w.grains_mut(), plate);
    CHECK_THAT(data, Contains(std::to_string(kept) + " atoms"));
    CHECK_THAT(data, Contains("2 atom types"));
    for (const char* must : {"pair_coeff 1 1 hertz", "pair_coeff 1 2 hertz", "pair_coeff 2 2 hertz", "limit_damping",
                             "boundary f p fm", "region plate block", "wall/gran/region", "reduce/region lead_face",
                             "xplane 0", "zplane 0 NULL", "fix gravity all gravity"})
      CHECK_THAT(deck, Contains(must));
    // One run of the whole drag: per_sample x samples steps, as grft's drag() takes.
    const long per = std::lround(cfg.drag.sample_travel / cfg.drag.speed / bed.world->dt());
    const long n =
        static_cast<long>(std::floor(cfg.drag.travel / (static_cast<double>(per) * bed.world->dt() * cfg.drag.speed)));
    CHECK_THAT(deck, Contains("\nrun " + std::to_string(per * n) + "\n"));
  }
  // The same scene again is fine; another scene in the same directory is refused.
  CHECK_NOTHROW(export_lammps(*bed.world, info, cfg, dir));
  SweepConfig other = cfg;
  other.drag.travel *= 0.9;
  CHECK_THROWS_WITH(export_lammps(*bed.world, info, other, dir), Contains("other parameters"));
}

TEST_CASE("import applies the built-in DEM's summary to a LAMMPS series", "[dem][lammps]") {
  const auto& bed = test::small_bed();
  const SweepConfig cfg = test::lammps_scene({45});
  const std::string dir = test::fresh_dir("lammps_import");
  const BedInfo info = test::small_bed_info();
  export_lammps(*bed.world, info, cfg, dir);
  const std::string ad = dir + "/alpha_45.000";
  // A synthetic series in LAMMPS's format: step, force on the grains (x, z per size) for the
  // leading face, the trailing face and all contacts. The expected result is what grft's own
  // summary gives for the same series built directly.
  const double ly = bed.world->box().ly, scale = cfg.drag.length / ly, dt = bed.world->dt();
  const long per = std::lround(cfg.drag.sample_travel / cfg.drag.speed / dt);
  DragResult expect;
  std::ostringstream f;
  f << "# Time-averaged data for fix forces\n# TimeStep c_lead[1] ...\n";
  std::mt19937 rng(5);
  std::normal_distribution<double> N(0, 0.02);
  for (int s = 1; s <= 30; ++s) {
    const double lx1 = -0.30 + N(rng), lz1 = 0.12 + N(rng), lx2 = -0.25 + N(rng), lz2 = 0.10 + N(rng);
    const double tx = 0.05 + N(rng), tz = -0.01 + N(rng), ex = -0.02 + N(rng), ez = 0.005 + N(rng);
    // grains feel minus the plate's force; split the trail and edge parts over the two sizes
    f.precision(17);
    f << s * per << ' ' << -lx1 << ' ' << -lz1 << ' ' << -lx2 << ' ' << -lz2 << ' ' << -tx / 2 << ' ' << -tz / 2 << ' '
      << -tx / 2 << ' ' << -tz / 2 << ' ' << -(lx1 + tx / 2 + ex) << ' ' << -(lz1 + tz / 2 + ez) << ' '
      << -(lx2 + tx / 2) << ' ' << -(lz2 + tz / 2) << '\n';
    expect.travel.push_back(cfg.drag.speed * double(s * per) * dt);
    expect.lead_fx.push_back((lx1 + lx2) * scale);
    expect.lead_fz.push_back((lz1 + lz2) * scale);
    expect.trail_fx.push_back(tx * scale);
    expect.trail_fz.push_back(tz * scale);
    expect.edge_fx.push_back(ex * scale);
    expect.edge_fz.push_back(ez * scale);
  }
  write_file_atomic(ad + "/forces.txt", [&](std::ostream& o) { o << f.str(); });
  summarise_series(expect);
  const PlateStress ps = plate_stress(expect, 3.141592653589793 / 4, cfg.plate_width, cfg.drag.length);
  std::vector<double> missing;
  const auto got = import_lammps(dir, &missing);
  REQUIRE(got.size() == 1);
  CHECK(missing.empty());
  CHECK(got[0].result.steady_from == expect.steady_from);
  CHECK(got[0].stress.sigma == Approx(ps.sigma).epsilon(1e-9));
  CHECK(got[0].stress.tau == Approx(ps.tau).epsilon(1e-9));
  CHECK(got[0].stress.sigma_err == Approx(ps.sigma_err).epsilon(1e-9));
  CHECK(got[0].result.fx.mean == Approx(expect.fx.mean).epsilon(1e-9));
  CHECK(std::abs(got[0].result.edge_fz[3] - expect.edge_fz[3]) < 1e-12);
  // One angle is no table; broken files are refused with the file and line.
  CHECK_THROWS_WITH(lammps_table(dir, got), Contains("span 0 to 180"));
  write_file_atomic(ad + "/forces.txt", [&](std::ostream& o) { o << f.str() << "99 1 2 3\n"; });
  CHECK_THROWS_WITH(import_lammps(dir), Contains("forces.txt:33: expected 13 columns"));
  write_file_atomic(ad + "/forces.txt", [&](std::ostream& o) { o << "# nothing\n459 nan 0 0 0 0 0 0 0 0 0 0 0\n"; });
  CHECK_THROWS_WITH(import_lammps(dir), Contains("not a finite number"));
  write_file_atomic(ad + "/forces.txt", [&](std::ostream& o) { o << "459 0 0 0 0 0 0 0 0 0 0 0 0\n"; });
  CHECK_THROWS_WITH(import_lammps(dir), Contains("at least 20 are needed"));
  CHECK_THROWS_WITH(import_lammps(dir + "/nowhere"), Contains("not a directory written by grft dem export-lammps"));
}

TEST_CASE("rod scenes: a cylinder region, total forces only, and the half cylinder refused", "[dem][lammps]") {
  const auto& bed = test::small_bed();
  SweepConfig cfg = test::lammps_scene({});
  const std::string dir = test::fresh_dir("lammps_rod");
  const BedInfo info = test::small_bed_info();
  const LammpsRod rod{"cylinder", 4 * kPD};
  const LammpsExportReport r = export_lammps(*bed.world, info, cfg, dir, 0.0, &rod);
  REQUIRE(r.decks.size() == 1);
  const std::string deck = read_file(dir + "/rod_cylinder/in.drag");
  CHECK_THAT(deck, Contains("region plate cylinder y"));
  CHECK_THAT(deck, !Contains("reduce/region"));
  CHECK_THAT(read_file(dir + "/run-lammps"), Contains("rod_*/"));
  // A synthetic series: step, then (x, z) per grain size, all contacts; the rod feels minus it.
  const double scale = cfg.drag.length / bed.world->box().ly, dt = bed.world->dt();
  const long per = std::lround(cfg.drag.sample_travel / cfg.drag.speed / dt);
  DragResult expect;
  std::ostringstream f;
  f.precision(17);
  for (int s = 1; s <= 25; ++s) {
    const double fx = -0.4 - 0.01 * (s % 3), fz = 0.1 + 0.005 * (s % 4);
    f << s * per << ' ' << -0.6 * fx << ' ' << -0.6 * fz << ' ' << -0.4 * fx << ' ' << -0.4 * fz << '\n';
    expect.travel.push_back(cfg.drag.speed * double(s * per) * dt);
    expect.lead_fx.push_back(fx * scale);
    expect.lead_fz.push_back(fz * scale);
    for (auto* v : {&expect.trail_fx, &expect.trail_fz, &expect.edge_fx, &expect.edge_fz}) v->push_back(0.0);
  }
  write_file_atomic(dir + "/rod_cylinder/forces.txt", [&](std::ostream& o) { o << f.str(); });
  summarise_series(expect);
  const auto got = import_lammps(dir);
  REQUIRE(got.size() == 1);
  CHECK(got[0].rod == "cylinder");
  CHECK(got[0].result.fx.mean == Approx(expect.fx.mean).epsilon(1e-12));
  CHECK(got[0].result.fz.mean == Approx(expect.fz.mean).epsilon(1e-12));
  CHECK(std::isnan(got[0].stress.sigma));
  CHECK_THROWS_WITH(lammps_table(dir, got), Contains("no plate table"));
  const LammpsRod half{"half-cylinder", 4 * kPD};
  CHECK_THROWS_WITH(export_lammps(*bed.world, info, cfg, test::fresh_dir("lammps_half"), 0.0, &half),
                    Contains("not exported"));
}
