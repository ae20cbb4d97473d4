// Rolling resistance (dem/contact.hpp, ContactLaw::mu_roll: the constant directional torque
// model, regularised): the torque of a touching pair against the model's closed form, a sphere
// rolling on a plate (section and mesh) decelerating at (5/7) mu_r g, and its refusals and
// provenance; and grains without rotation (ContactLaw::grain_rotation), which slide to rest.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <memory>

#include "dem_fixtures.hpp"
#include "grft/body/trimesh.hpp"
#include "grft/dem/checkpoint.hpp"
#include "grft/dem/medium.hpp"
#include "grft/dem/mesh_intruder.hpp"
#include "grft/dem/sweep.hpp"
#include "grft/dem/world.hpp"
#include "grft/error.hpp"
#include "grft/io.hpp"
#include "grft/plane/section.hpp"

using namespace grft::dem;
using Catch::Matchers::Contains;

namespace {
const GrainSpec kSpec;

// Two grains touching along x with overlap delta, without gravity; grain 0 turning at w0, grain
// 1 at w1. Returns the torques on both (T_x, T_y, T_z of grain 0, then of grain 1) with the law.
std::array<double, 6> pair_torques(ContactLaw law, Eigen::Vector3d w0, Eigen::Vector3d w1, double delta) {
  const double r0 = 1.5e-3, r1 = 1.7e-3;
  Grains g;
  g.add(0.04, 0.006, 0.02, r0, kSpec.mass(2 * r0));
  g.add(0.04 + r0 + r1 - delta, 0.006, 0.02, r1, kSpec.mass(2 * r1));
  g.wx[0] = w0.x(); g.wy[0] = w0.y(); g.wz[0] = w0.z();
  g.wx[1] = w1.x(); g.wy[1] = w1.y(); g.wz[1] = w1.z();
  World w = grft::test::world_of(std::move(g), law);
  w.set_gravity(0.0);
  const auto f = w.forces_now(false);
  std::array<double, 6> t{};
  for (std::size_t i = 0; i < 2; ++i) {
    const std::size_t k = w.grains().id[i] == 0 ? 0 : 3;
    t[k] = f[3][i]; t[k + 1] = f[4][i]; t[k + 2] = f[5][i];
  }
  return t;
}
}  // namespace

TEST_CASE("dem rolling resistance: a touching pair's torque is the model's closed form", "[dem]") {
  // The law's torques with mu_roll minus those without (the sliding friction's are the same in
  // both): -mu_r R* k delta^{3/2} w_t / |w_t| on grain 0, the opposite on grain 1; the twisting
  // part of w (along the normal, x) is not resisted; below the rolling speed R* |w_t| = v_reg
  // the torque is viscous. Tolerance: one pair's torque evaluated in two ways, 1e-12 relative.
  ContactLaw with, without;
  with.mu_roll = 0.05;
  const double delta = 2e-5, r0 = 1.5e-3, r1 = 1.7e-3, rstar = r0 * r1 / (r0 + r1);
  const double fe = with.k * delta * std::sqrt(delta), full = with.mu_roll * rstar * fe;
  auto diff = [&](Eigen::Vector3d w0, Eigen::Vector3d w1) {
    const auto a = pair_torques(with, w0, w1, delta), b = pair_torques(without, w0, w1, delta);
    std::array<double, 6> d{};
    for (int c = 0; c < 6; ++c) d[c] = a[c] - b[c];
    return d;
  };
  const double tol = 1e-12 * full;
  SECTION("rolling fast: the full torque, against the relative rotation, equal and opposite") {
    const auto d = diff({0, 40, 0}, {0, -10, 0});  // R* |w_t| = 0.04 m/s > v_reg = 5 mm/s
    CHECK(d[1] == Approx(-full).margin(tol));
    CHECK(d[4] == Approx(full).margin(tol));
    CHECK(std::abs(d[0]) + std::abs(d[2]) + std::abs(d[3]) + std::abs(d[5]) <= 4 * tol);
    CHECK(d[1] * (40 - (-10)) < 0.0);  // it dissipates: power M . (w_0 - w_1) < 0
  }
  SECTION("twisting is not resisted; a rolling and twisting pair feels only the rolling part") {
    const auto t = diff({300, 0, 0}, {0, 0, 0});
    for (double v : t) CHECK(std::abs(v) <= tol);
    const auto m = diff({300, 0, 40}, {0, 0, 0});  // w_t = (0, 0, 40)
    CHECK(m[2] == Approx(-full).margin(tol));
    CHECK(std::abs(m[0]) + std::abs(m[1]) <= 2 * tol);
  }
  SECTION("turning together, no torque; rolling slowly, the viscous part") {
    for (double v : diff({0, 25, 7}, {0, 25, 7})) CHECK(std::abs(v) <= tol);
    const double slow = 0.25 * with.slip_speed / rstar;  // R* w = v_reg / 4
    const auto s = diff({0, 0, slow}, {0, 0, 0});
    CHECK(s[2] == Approx(-0.25 * full).margin(tol));
    CHECK(s[5] == Approx(0.25 * full).margin(tol));
  }
}

TEST_CASE("dem rolling resistance: a sphere rolling on a plate decelerates at (5/7) mu_r g", "[dem]") {
  // The sliding sphere of test_world.cpp: after it has begun to roll, rolling resistance
  // M = mu_r r m g (R* = r on the intruder) and the friction that keeps it rolling give
  // m a = F, (2/5) m r^2 a / r = -r F - M, so a = -(5/7) mu_r g, while it rolls faster than
  // v_reg. Once on a plate section through the periodic slab, once on a mesh box in a walled
  // bed (the two intruder paths). Tolerance 1%: the regularised friction's small slip and the
  // normal load's brief oscillation.
  const double r = 1.7e-3, v0 = 0.2, mu_r = 0.05, m = kSpec.mass(2 * r);
  ContactLaw law;
  law.mu_roll = mu_r;
  const double rest = std::pow(m * 9.81 / 2e6, 2.0 / 3.0);
  const double t_slide = 2.0 * v0 / (7.0 * law.mu_pi * 9.81);
  auto run = [&](World& w, double turn_sign) {
    w.step(std::lround(1.5 * t_slide / w.dt()));  // rolling by now
    const double t1 = w.time(), v1 = w.grains().vx[0];
    w.step(std::lround(0.15 / w.dt()));
    const double a = (w.grains().vx[0] - v1) / (w.time() - t1);
    INFO("v " << v1 << " -> " << w.grains().vx[0] << " m/s");
    CHECK(a == Approx(-5.0 / 7.0 * mu_r * 9.81).epsilon(0.01));
    CHECK(turn_sign * w.grains().wy[0] * r == Approx(w.grains().vx[0]).epsilon(0.01));  // still rolling
    // The body feels the opposite of the grain's rolling torque (about y, against the roll).
    return w.load().torque3.y();
  };
  SECTION("on a plate section") {
    auto plate = std::make_unique<Intruder>(grft::CrossSection::plate(0.08, 1e-3, 0.0));
    plate->position = {0.05, 0.01};
    Grains g;
    g.add(0.02, 0.006, 0.01 + 0.5e-3 + r - rest, r, m);
    g.vx[0] = v0;
    World w = grft::test::world_of(std::move(g), law);
    w.set_intruder(std::move(plate));
    run(w, 1.0);
  }
  SECTION("on a mesh box") {
    auto box = std::make_unique<MeshIntruder>(grft::primitives::box(0.08, 0.016, 1e-3, 0.01), "slab");
    box->position = {0.05, 0.01, 0.01};
    Grains g;
    g.add(0.02, 0.01, 0.01 + 0.5e-3 + r - rest, r, m);
    g.vx[0] = v0;
    World w = grft::test::world_of(std::move(g), law, Numerics{}, Box{0.1, 0.02, false});
    w.set_mesh_intruder(std::move(box));
    run(w, 1.0);
  }
}

TEST_CASE("dem rolling resistance: the medium file, the checkpoint and the bed check carry it", "[dem]") {
  ContactLaw bad;
  bad.mu_roll = -0.1;
  CHECK_THROWS_WITH(bad.validate(), Contains("mu_roll"));
  bad.mu_roll = std::nan("");
  CHECK_THROWS_WITH(bad.validate(), Contains("mu_roll"));
  const std::string text = R"({"name": "rolling beads", "source": "test",
    "grains": {"diameters_m": [0.003], "density_kg_m3": 2470},
    "contact": {"stiffness_k": 2e6, "damping_gn": 15, "friction_grain_grain": 0.1,
                "friction_grain_intruder": 0.27, "rolling_resistance": 0.04}})";
  CHECK(parse_medium(text, "rolling.json").law.mu_roll == 0.04);
  std::string worse = text;
  worse.replace(worse.find("0.04"), 4, "1.5");
  CHECK_THROWS_WITH(parse_medium(worse, "rolling.json"), Contains("mu_roll"));
  // Checkpoint version 3 keeps it; a bed check adopts the run's coefficient (a bed at rest is
  // at rest under any) and still compares the rest.
  ContactLaw law;
  law.mu_roll = 0.04;
  Grains g;
  g.add(0.05, 0.006, 0.02, 1.5e-3, kSpec.mass(3e-3));
  const World w = grft::test::world_of(std::move(g), law);
  const std::string path = std::string(GRFT_TEST_TMP) + "/rolling.grftdem";
  write_checkpoint(path, w, {0.03, 0.6, 5});
  BedInfo info;
  World r = read_checkpoint(path, info);
  CHECK(r.law().mu_roll == 0.04);
  const std::string v5 = grft::read_file(path);
  CHECK(v5.substr(0, 8) == "GRFTDEM5");
  // The same file as versions 4 (26 scalars, no normal-law flag), 3 (26 scalars, no grain
  // classes) and 2 (25 scalars, no rolling resistance) wrote it still reads: mu_roll kept, and
  // read as 0.
  auto older = [&](char version, std::size_t from, std::size_t bytes) {
    std::string o = v5.substr(0, v5.size() - 8);
    o[7] = version;
    o.erase(from, bytes);
    const std::uint64_t h = fnv1a64(o.data(), o.size());
    o.append(reinterpret_cast<const char*>(&h), 8);
    BedInfo i2;
    return parse_checkpoint(o, std::string("v") + version, i2);
  };
  const World v4 = older('4', 16 + 26 * 8, 8);
  CHECK(v4.law().mu_roll == 0.04);
  CHECK_FALSE(v4.law().hooke);
  CHECK(v4.grains().x == w.grains().x);
  const World v3 = older('3', 16 + 26 * 8, 16);
  CHECK(v3.law().mu_roll == 0.04);
  CHECK(v3.grains().x == w.grains().x);
  const World v2 = older('2', 16 + 25 * 8, 24);
  CHECK(v2.law().mu_roll == 0.0);
  CHECK(v2.law().mu_pp == w.law().mu_pp);
  CHECK(v2.grains().x == w.grains().x);
  BedConfig c;  // the world's grains, law, numerics and box; mu_roll 0
  c.lx = w.box().lx;
  c.ly = w.box().ly;
  REQUIRE_NOTHROW(require_bed_matches(r, c, path));
  CHECK(r.law().mu_roll == 0.0);
  // The overlap bound is the run's as well (a check, not the bed's state): adopted, not refused.
  c.numerics.max_overlap = 2 * w.numerics().max_overlap;
  REQUIRE_NOTHROW(require_bed_matches(r, c, path));
  CHECK(r.numerics().max_overlap == 2 * w.numerics().max_overlap);
  c.numerics.impact_speed = 2 * w.numerics().impact_speed;  // the time step's numerics are still refused
  CHECK_THROWS_WITH(require_bed_matches(r, c, path), Contains("impact_speed"));
  c.numerics = w.numerics();
  c.law.mu_pp = 0.2;  // any other law parameter is still refused
  CHECK_THROWS_WITH(require_bed_matches(r, c, path), Contains("mu_pp"));
}

TEST_CASE("dem grain rotation off: a sphere launched on a plate slides at mu g to rest, never turning", "[dem]") {
  // The sliding test of test_world.cpp with the grains' rotation off: no rolling phase, the
  // friction mu_pi m g decelerates it to rest at t = v0 / (mu_pi g). Tolerance 1%: the normal
  // load's brief oscillation, and the regularised friction's creep below v_reg at the end.
  const double r = 1.7e-3, v0 = 0.2, m = kSpec.mass(2 * r);
  const double rest = std::pow(m * 9.81 / 2e6, 2.0 / 3.0);
  auto plate = std::make_unique<Intruder>(grft::CrossSection::plate(0.08, 1e-3, 0.0));
  plate->position = {0.05, 0.01};
  Grains g;
  g.add(0.02, 0.006, 0.01 + 0.5e-3 + r - rest, r, m);
  g.vx[0] = v0;
  g.wy[0] = 30.0;  // a spin the bed had: held at 0 from the first step
  ContactLaw law;
  law.grain_rotation = false;
  World w = grft::test::world_of(std::move(g), law);
  w.set_intruder(std::move(plate));
  const double mu = law.mu_pi, t_stop = v0 / (mu * 9.81);
  w.step(std::lround(0.5 * t_stop / w.dt()));
  CHECK((v0 - w.grains().vx[0]) / w.time() == Approx(mu * 9.81).epsilon(0.01));
  CHECK(w.grains().wy[0] == 0.0);
  w.step(std::lround(0.45 * t_stop / w.dt()));  // at 0.95 t_stop: 5% of v0 left
  CHECK(w.grains().vx[0] == Approx(0.05 * v0).epsilon(0.05));
  CHECK(w.grains().wy[0] == 0.0);
  // A bed check adopts it like the rolling resistance.
  World b = grft::test::world_of(Grains{});
  BedConfig c;
  c.law.grain_rotation = false;
  c.lx = b.box().lx;
  c.ly = b.box().ly;
  REQUIRE_NOTHROW(require_bed_matches(b, c, "bed"));
  CHECK_FALSE(b.law().grain_rotation);
  CHECK(bed_identity(c).find("grain_rotation: off") != std::string::npos);
}
