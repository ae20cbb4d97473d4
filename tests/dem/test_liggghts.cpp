// The LIGGGHTS export of a mesh scene and its import (dem/liggghts.hpp): the law mapped term by
// term against grft's own contact law, the files an export writes, the refusals, and an import
// of a series that pairs the engine's forces with grft's own kinematics of the body. Running
// LIGGGHTS itself is the slow test test_liggghts_run.cpp.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <sstream>

#include "dem_fixtures.hpp"
#include "grft/body/trimesh.hpp"
#include "grft/dem/contact.hpp"
#include "grft/dem/liggghts.hpp"
#include "grft/dem/medium.hpp"
#include "grft/error.hpp"
#include "grft/io.hpp"
#include "lammps_scene.hpp"

using namespace grft;
using namespace grft::dem;

namespace {
// Mapping tolerance: the coefficients are closed forms of the same constants, so LIGGGHTS's
// force from them equals grft's to rounding (a few ulps of each product).
constexpr double kMapTol = 1e-13;

double mass(double r) { return GrainSpec{}.mass(2 * r); }

// LIGGGHTS's hertz/stiffness normal force for a pair (its normal_model_hertz_stiffness.h):
// F_n = kn sqrt(R delta) delta - gamman m sqrt(R delta) v_n, with v_n = -delta_dot.
double liggghts_fn(const LiggghtsPair& c, double R, double m, double delta, double delta_dot) {
  const double p = std::sqrt(R * delta);
  return std::max(0.0, c.kn * p * delta + c.gamman * m * p * delta_dot);
}

// A small mesh scene in the small 3D bed: a 3 PD sphere dragged 0.3 PD and then turned in place.
MeshIntrusionConfig small_scene(const World& bed) {
  MeshIntrusionConfig c;
  c.depth = 3 * kPD;
  c.start_x = 0.4 * bed.box().lx;
  const double t = 0.3 * kPD / 0.1;
  c.motion = {{{0.1, 0.0, 0.0}, {0.0, 0.0, 0.0}, t}, {{0.02, 0.0, -0.01}, {0.0, 6.0, 2.0}, 0.5 * t}};
  c.sample_steps = std::lround(t / bed.dt() / 10);
  return c;
}

std::string slurp(const std::string& p) { return read_file(p); }
}  // namespace

TEST_CASE("LIGGGHTS hertz/stiffness coefficients give grft's contact law term by term", "[dem][liggghts]") {
  ContactLaw paper;                 // the paper's law: one k, regularised Coulomb
  ContactLaw material = paper;      // Hertz per pair from the material, with the history spring
  material.youngs_modulus = 6.3e10;
  material.poisson_ratio = 0.23;
  material.history = true;
  material.tangential_ratio = 2 * (1 - 0.23) / (2 - 0.23);
  const double r1 = 1.5e-3, r2 = 1.7e-3, dref = 2e-6;
  for (const ContactLaw* law : {&paper, &material}) {
    for (const auto& [ri, rj] : {std::pair{r1, r1}, std::pair{r1, r2}, std::pair{r2, 0.0}}) {
      const double mi = mass(ri), mj = rj > 0 ? mass(rj) : 0.0;
      const double R = rj > 0 ? ri * rj / (ri + rj) : ri, m = rj > 0 ? mi * mj / (mi + mj) : mi;
      const double mu = rj > 0 ? law->mu_pp : law->mu_pi;
      const LiggghtsPair c = liggghts_pair(*law, mu, ri, mi, rj, mj, dref);
      const double k = law->pair_k(ri, rj);
      INFO("material " << law->material() << ", r_i " << ri << ", r_j " << rj);
      for (const double delta : {1e-7, 2e-6, 3e-5})
        for (const double rate : {0.0, 0.05, -0.02}) {
          const double want = normal_force(k, law->gn, delta, rate);
          CHECK(liggghts_fn(c, R, m, delta, rate) == Approx(want).epsilon(kMapTol).margin(1e-300));
          if (law->history) {
            // the spring k_t = ratio (3/2) k sqrt(delta) and the damping G_n sqrt(delta)
            CHECK(c.kt * std::sqrt(R * delta) ==
                  Approx(law->tangential_ratio * 1.5 * k * std::sqrt(delta)).epsilon(kMapTol));
            CHECK(c.gammat * m * std::sqrt(R * delta) == Approx(law->gn * std::sqrt(delta)).epsilon(kMapTol));
          }
        }
      if (!law->history) {
        // the viscous regime's slope equals grft's mu k delta^{3/2} / v_reg at delta_ref only
        CHECK(c.gammat * m * std::sqrt(R * dref) ==
              Approx(mu * k * std::pow(dref, 1.5) / law->slip_speed).epsilon(kMapTol));
        CHECK(c.gammat * m * std::sqrt(R * 4 * dref) !=
              Approx(mu * k * std::pow(4 * dref, 1.5) / law->slip_speed).epsilon(0.1));
      }
      CHECK(c.mu == mu);
    }
  }
}

TEST_CASE("LIGGGHTS hooke/stiffness coefficients give grft's Hookean law term by term", "[dem][liggghts]") {
  // LIGGGHTS hooke/stiffness: F_n = kn delta - gamman m v_n, F_t = -(kt xi + gammat m v_t).
  const DemMedium silbert = read_medium(std::string(GRFT_SOURCE_DIR) + "/data/media/silbert2001_hooke.json");
  const ContactLaw& law = silbert.law;
  REQUIRE(law.hooke);
  const double r = 1.6e-3, mi = mass(r);
  for (const double rj : {r, 0.0}) {
    const double m = rj > 0 ? 0.5 * mi : mi;
    const LiggghtsPair c = liggghts_pair(law, law.mu_pp, r, mi, rj, rj > 0 ? mi : 0.0, 2e-6);
    for (const double delta : {1e-8, 1e-6})
      for (const double rate : {0.0, 0.05, -0.01})
        CHECK(std::max(0.0, c.kn * delta + c.gamman * m * rate) ==
              Approx(normal_force(law, delta, rate)).epsilon(kMapTol).margin(1e-300));
    CHECK(c.kt == Approx(law.tangential_ratio * law.k).epsilon(kMapTol));  // Silbert's 2/7 k_n
    CHECK(c.gammat * m == Approx(law.gn).epsilon(kMapTol));
  }
  // The deck names the model: a few grains on a lattice under the Hookean law, a sphere above.
  Grains g;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) g.add((i + 1.5) * 3.4e-3, (j + 1.5) * 3.4e-3, 1.7e-3, 1.6e-3, mass(1.6e-3));
  const World bed(Box{0.03, 0.03, false}, silbert.grains, law, Numerics{}, std::move(g));
  MeshIntrusionConfig cfg;
  cfg.depth = -0.01;  // above the grains
  cfg.start_x = cfg.start_y = 0.015;
  cfg.wall_margin = 0.0;
  cfg.motion = {{{0.0, 0.0, -0.05}, {0.0, 0.0, 0.0}, 0.02}};
  const std::string dir = test::fresh_dir("liggghts_hooke");
  const EngineExportReport rep =
      export_liggghts(bed, {0.0034, 0.5, 1}, primitives::sphere(3e-3, 12, 6), "sphere", cfg, "silbert", dir);
  const std::string deck = slurp(rep.deck);
  CHECK(deck.find("pair_style gran model hooke/stiffness tangential history limitForce on") != std::string::npos);
  CHECK(deck.find("hertz") == std::string::npos);
  CHECK(rep.overlap_ref == 0.0);  // the history law matches nothing
}

TEST_CASE("LIGGGHTS export refuses a law it cannot take, naming the term and the way forward", "[dem][liggghts]") {
  ContactLaw rolling;
  rolling.mu_roll = 0.2;
  CHECK_THROWS_WITH(check_liggghts_law(rolling), Catch::Contains("rolling") && Catch::Contains("grft dem intruder"));
  ContactLaw still;
  still.grain_rotation = false;
  CHECK_THROWS_WITH(check_liggghts_law(still), Catch::Contains("turning"));
  CHECK_NOTHROW(check_liggghts_law(ContactLaw{}));
  CHECK_THROWS_AS(liggghts_pair(ContactLaw{}, 0.1, -1e-3, 1e-5, 0, 0, 1e-6), InputError);
  CHECK_THROWS_WITH(liggghts_pair(ContactLaw{}, 0.1, 1e-3, 1e-5, 0, 0, 0.0), Catch::Contains("overlap"));
}

TEST_CASE("LIGGGHTS export writes the scene, and its import pairs the engine's forces with grft's kinematics",
          "[dem][liggghts]") {
  const auto& b = test::small_bed3();
  const World& bed = *b.world;
  const BedInfo info{b.report.surface_z, b.report.bulk_fraction, 3};
  const TriMesh sphere = primitives::sphere(1.5 * kPD, 16, 8);
  const MeshIntrusionConfig cfg = small_scene(bed);
  const std::string dir = test::fresh_dir("liggghts_export");
  const EngineExportReport rep = export_liggghts(bed, info, sphere, "sphere", cfg, "glass", dir);

  // What place_mesh gives the run here: the same grains, the same start.
  const MeshScene sc = place_mesh(bed, info.surface_z, sphere, "sphere", cfg);
  CHECK(rep.grains == sc.world.grains().size());
  CHECK(rep.removed == sc.removed);
  CHECK(rep.types == 4);  // two grain sizes, the body, the walls
  CHECK(rep.overlap_ref > 0);
  // The scene turns under the regularised law: the report says what that did in the side by
  // side and names the way to compare (session 24's probes); a scene that only translates does not.
  const auto says = [](const EngineExportReport& r, const char* what) {
    for (const std::string& n : r.notes)
      if (n.find(what) != std::string::npos) return true;
    return false;
  };
  CHECK(says(rep, "the body turns"));
  CHECK(says(rep, "silbert2001_hertz.json"));
  MeshIntrusionConfig drag = cfg;
  drag.motion.resize(1);
  const EngineExportReport dr =
      export_liggghts(bed, info, sphere, "sphere", drag, "glass", test::fresh_dir("liggghts_export_drag"));
  CHECK(says(dr, "regularised Coulomb"));
  CHECK_FALSE(says(dr, "the body turns"));
  long steps = 0;
  for (long s : sc.samples) steps += s * sc.per_sample;
  CHECK(rep.steps == steps);

  SECTION("the deck: one run per segment, movers defined linear first and removed in reverse") {
    const std::string deck = slurp(rep.deck);
    std::istringstream in(deck);
    std::string line;
    long run_steps = 0;
    int runs = 0;
    while (std::getline(in, line))
      if (line.rfind("run ", 0) == 0) {
        run_steps += std::stol(line.substr(4));
        ++runs;
      }
    CHECK(runs == 2);
    CHECK(run_steps == steps);
    CHECK(deck.find("fix lin2 all move/mesh mesh body linear") < deck.find("fix rot2 all move/mesh mesh body rotate"));
    CHECK(deck.find("unfix rot2") < deck.find("unfix lin2"));
    CHECK(deck.find("fix rot1") == std::string::npos);  // the first segment does not turn
    CHECK(deck.find("model hertz/stiffness tangential no_history") != std::string::npos);
    CHECK(deck.find("primitive type 4 yplane") != std::string::npos);
    CHECK(slurp(dir + "/data.grains").find(std::to_string(rep.grains) + " atoms\n4 atom types") != std::string::npos);
    // The cluster recipe: its expected core-hours, ranks of several thousand grains, a wall time.
    const std::string slurm = slurp(dir + "/slurm.sh");
    CHECK(slurm.find("core-hours at 2.8e+06 particle-steps per core-second") != std::string::npos);
    CHECK(slurm.find("#SBATCH --ntasks=1\n#SBATCH --time=1:00:00") != std::string::npos);
    CHECK(slurm.find("srun liggghts -in in.liggghts") != std::string::npos);
  }

  SECTION("the body's STL is the mesh at its start pose") {
    std::istringstream in(slurp(dir + "/intruder.stl"));
    std::string word;
    std::vector<Eigen::Vector3d> v;
    while (in >> word)
      if (word == "vertex") {
        Eigen::Vector3d p;
        in >> p.x() >> p.y() >> p.z();
        v.push_back(p);
      }
    REQUIRE(v.size() == 3 * sphere.faces.size());
    for (std::size_t f = 0; f < sphere.faces.size(); f += 17)
      for (int c = 0; c < 3; ++c)
        CHECK((v[3 * f + c] - (sc.start + sc.rotation * sphere.vertices[sphere.faces[f][c]])).norm() < 1e-15);
  }

  SECTION("another scene into the same directory is refused") {
    MeshIntrusionConfig other = cfg;
    other.depth = 2.5 * kPD;
    CHECK_THROWS_WITH(export_liggghts(bed, info, sphere, "sphere", other, "glass", dir),
                      Catch::Contains("other parameters"));
    CHECK_NOTHROW(export_liggghts(bed, info, sphere, "sphere", cfg, "glass", dir));  // the same one is fine
  }

  SECTION("an import of a series: grft's kinematics, the engine's forces, the same statistics") {
    // grft's own run of the scene gives the kinematics the import must reproduce exactly.
    const IntrusionResult own = intrude_mesh(bed, info.surface_z, sphere, "sphere", cfg);
    // A synthetic engine series: the grft run's forces, and the origin the engine would report
    // (the sample's mean; taken from grft-samples.txt's kinematics, which the import checks).
    std::istringstream kin(slurp(dir + "/grft-samples.txt"));
    std::vector<std::array<double, 3>> origin;
    std::string line;
    while (std::getline(kin, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream ls(line);
      std::vector<double> v((std::istream_iterator<double>(ls)), std::istream_iterator<double>());
      REQUIRE(v.size() == 19);
      origin.push_back({v[13], v[14], v[15]});
    }
    REQUIRE(origin.size() == own.time.size());
    {
      std::ofstream f(dir + "/forces.txt");
      f << "# step, force (N), torque about the origin (N m), origin (m)\n" << std::setprecision(17);
      for (std::size_t s = 0; s < own.time.size(); ++s)
        f << (s + 1) * static_cast<std::size_t>(own.per_sample) << ' ' << own.lead_fx[s] << ' ' << own.fy[s] << ' '
          << own.lead_fz[s] << ' ' << own.mx[s] << ' ' << own.torque[s] << ' ' << own.mz[s] << ' ' << origin[s][0]
          << ' ' << origin[s][1] << ' ' << origin[s][2] << '\n';
    }
    const EngineImport im = import_liggghts(dir);
    const IntrusionResult& r = im.result;
    REQUIRE(r.time.size() == own.time.size());
    for (std::size_t s = 0; s < r.time.size(); ++s) {
      CHECK(r.x[s] == own.x[s]);
      CHECK(r.z[s] == own.z[s]);
      CHECK(r.depth[s] == Approx(own.depth[s]).epsilon(1e-12));
      CHECK(r.top_depth[s] == Approx(own.top_depth[s]).epsilon(1e-12));
      CHECK(r.angle[s] == Approx(own.angle[s]).margin(1e-12));
      CHECK(r.time[s] == Approx(own.time[s]).epsilon(1e-12));
      CHECK(r.segment[s] == own.segment[s]);
    }
    CHECK(im.max_origin_error < 1e-15);
    REQUIRE(r.segments.size() == own.segments.size());
    for (std::size_t k = 0; k < r.segments.size(); ++k) {
      CHECK(r.segments[k].first == own.segments[k].first);
      CHECK(r.segments[k].end == own.segments[k].end);
      CHECK(r.segments[k].has_stats == own.segments[k].has_stats);
      CHECK(r.segments[k].fx.mean == Approx(own.segments[k].fx.mean).epsilon(1e-12));
      CHECK(r.segments[k].fz.stderr_ == Approx(own.segments[k].fz.stderr_).epsilon(1e-9));
      CHECK(r.segments[k].torque.mean == Approx(own.segments[k].torque.mean).epsilon(1e-12));
      CHECK(r.segments[k].steady_from == own.segments[k].steady_from);
    }
    CHECK(r.grains == own.grains);
    CHECK(im.dt == bed.dt());

    // A run that stopped early, a malformed cell, a row at the wrong step: named refusals.
    const std::string full = slurp(dir + "/forces.txt");
    auto write = [&](const std::string& text) { std::ofstream(dir + "/forces.txt") << text; };
    write(full.substr(0, full.rfind('\n', full.size() - 2) + 1));
    CHECK_THROWS_WITH(import_liggghts(dir), Catch::Contains("did the LIGGGHTS run finish"));
    std::string bad = full;
    bad.replace(bad.find(' ', bad.find('\n') + 1) + 1, 1, "x");
    write(bad);
    CHECK_THROWS_WITH(import_liggghts(dir), Catch::Contains("forces.txt:2") && Catch::Contains("not a finite number"));
    std::string shifted = full;
    shifted.replace(shifted.find('\n') + 1, std::to_string(own.per_sample).size(), "7");
    write(shifted);
    CHECK_THROWS_WITH(import_liggghts(dir), Catch::Contains("expected " + std::to_string(own.per_sample)));
    // A scene file whose kind or force scale was changed is refused, not read into a scaled force.
    write(full);
    const std::string scene = slurp(dir + "/grft-scene.txt");
    auto scene_with = [&](const std::string& from, const std::string& to) {
      std::string t = scene;
      t.replace(t.find(from), from.size(), to);
      std::ofstream(dir + "/grft-scene.txt") << t;
    };
    scene_with("kind: mesh", "kind: prism");
    CHECK_THROWS_WITH(import_liggghts(dir), Catch::Contains("expected mesh or section"));
    scene_with("force_scale: 1", "force_scale: 2");
    CHECK_THROWS_WITH(import_liggghts(dir), Catch::Contains("force_scale"));
    std::ofstream(dir + "/grft-scene.txt") << scene;
    CHECK_NOTHROW(import_liggghts(dir));
    ::remove((dir + "/forces.txt").c_str());
    CHECK_THROWS_WITH(import_liggghts(dir), Catch::Contains("missing"));
    CHECK_THROWS_WITH(import_liggghts(dir + "/nowhere"), Catch::Contains("not a directory written by"));
  }
}
