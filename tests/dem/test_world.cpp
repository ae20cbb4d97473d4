// The DEM world: conservation laws, static load, friction, neighbour search, periodic seam,
// and the checks that stop a run.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "dem_fixtures.hpp"
#include "grft/dem/world.hpp"
#include "grft/plane/section.hpp"

using namespace grft::dem;
using grft::test::world_of;

namespace {
const GrainSpec kSpec;

// Random non-overlapping grains in the middle of the small box.
Grains random_gas(int n, unsigned seed, double speed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  Grains g;
  const Box b = grft::test::small_box();
  while (static_cast<int>(g.size()) < n) {
    const double r = U(rng) < 0.5 ? 1.5e-3 : 1.7e-3;
    const double x = 0.03 + 0.04 * U(rng), y = b.ly * U(rng), z = 0.01 + 0.02 * U(rng);
    bool ok = true;
    for (std::size_t j = 0; j < g.size() && ok; ++j) {
      double dy = g.y[j] - y;
      dy -= b.ly * std::round(dy / b.ly);
      const double d = std::hypot(g.x[j] - x, dy, g.z[j] - z);
      ok = d > g.r[j] + r + 1e-5;
    }
    if (!ok) continue;
    g.add(x, y, z, r, kSpec.mass(2 * r));
    const std::size_t i = g.size() - 1;
    g.vx[i] = speed * (2 * U(rng) - 1);
    g.vy[i] = speed * (2 * U(rng) - 1);
    g.vz[i] = speed * (2 * U(rng) - 1);
    g.wx[i] = 50 * (2 * U(rng) - 1);
  }
  return g;
}

// A gas of grains at up to ~1 m/s relative speed (and falling 2 cm) overlaps up to ~2%.
Numerics loose() {
  Numerics n;
  n.max_overlap = 0.04;
  return n;
}

std::vector<std::pair<int, int>> brute_force_contacts(const World& w) {
  const Grains& g = w.grains();
  const double ly = w.box().ly;
  std::vector<std::pair<int, int>> out;
  for (std::size_t i = 0; i < g.size(); ++i)
    for (std::size_t j = i + 1; j < g.size(); ++j) {
      double dy = g.y[j] - g.y[i];
      dy -= ly * std::round(dy / ly);
      const double d = std::hypot(g.x[j] - g.x[i], dy, g.z[j] - g.z[i]);
      if (d < g.r[i] + g.r[j]) out.emplace_back(std::min(g.id[i], g.id[j]), std::max(g.id[i], g.id[j]));
    }
  std::sort(out.begin(), out.end());
  return out;
}
}  // namespace

TEST_CASE("dem world: energy is conserved without damping and friction", "[dem]") {
  ContactLaw law;
  law.gn = 0;
  law.mu_pp = law.mu_pi = 0;
  World w = world_of(random_gas(60, 3, 0.3), law, loose());
  const double e0 = w.kinetic_energy() + w.potential_energy();
  w.step(20000);  // about 0.07 s: hundreds of collisions with grains, walls and the floor
  const double e1 = w.kinetic_energy() + w.potential_energy();
  // Velocity Verlet is symplectic for the conservative Hertz law: the energy error is
  // O(dt^2) and bounded; measured 1e-5 relative at dt = t_c / 40.
  CHECK(std::abs(e1 - e0) <= 1e-4 * e0);
}

TEST_CASE("dem world: momentum is conserved by the pair forces (friction and rotation on)", "[dem]") {
  World w = world_of(random_gas(60, 4, 0.3), {}, loose());
  w.set_gravity(0.0);
  const Eigen::Vector3d p0 = w.momentum();
  // Long enough for many grain-grain contacts, short enough that no grain reaches a wall.
  w.step(3000);
  const Eigen::Vector3d p1 = w.momentum();
  const double scale = 60 * kSpec.mass(3.4e-3) * 0.3;
  CHECK((p1 - p0).norm() <= 1e-12 * scale);
  CHECK(w.kinetic_energy() > 0);
}

TEST_CASE("dem world: a grain resting on the floor has the static Hertz overlap", "[dem]") {
  Grains g;
  g.add(0.05, 0.006, 1.5e-3, 1.5e-3, kSpec.mass(3e-3));
  World w = world_of(std::move(g));
  w.step(40000);  // damped oscillation decays in a few milliseconds
  const double m = kSpec.mass(3e-3);
  const double expect = std::pow(m * 9.81 / 2e6, 2.0 / 3.0);  // k delta^{3/2} = m g
  CHECK(1.5e-3 - w.grains().z[0] == Approx(expect).epsilon(1e-6));
}

TEST_CASE("dem world: a sphere sliding on a plate decelerates at mu g, then rolls at 5/7 v0", "[dem]") {
  // A wide horizontal plate (the kinematic intruder, at rest); the grain slides along +x.
  auto plate = std::make_unique<Intruder>(grft::CrossSection::plate(0.08, 1e-3, 0.0));
  plate->position = {0.05, 0.01};
  const double r = 1.7e-3, v0 = 0.2;
  Grains g;
  const double m = kSpec.mass(2 * r);
  const double rest = std::pow(m * 9.81 / 2e6, 2.0 / 3.0);
  g.add(0.02, 0.006, 0.01 + 0.5e-3 + r - rest, r, m);
  g.vx[0] = v0;
  World w = world_of(std::move(g));
  w.set_intruder(std::move(plate));
  const double mu = w.law().mu_pi, t_slide = 2.0 * v0 / (7.0 * mu * 9.81);
  w.step(std::lround(0.5 * t_slide / w.dt()));
  const double t1 = w.time(), v1 = w.grains().vx[0];
  CHECK((v0 - v1) / t1 == Approx(mu * 9.81).epsilon(0.01));  // 1%: the normal load oscillates briefly
  w.step(std::lround(1.0 * t_slide / w.dt()));
  // Rolling without slip: v = 5/7 v0 and w = v / r.
  CHECK(w.grains().vx[0] == Approx(5.0 / 7.0 * v0).epsilon(0.01));
  CHECK(w.grains().wy[0] * r == Approx(w.grains().vx[0]).epsilon(0.01));
}

TEST_CASE("dem world: the Verlet list finds every contact a brute-force search finds", "[dem]") {
  for (unsigned seed : {1u, 2u, 3u}) {
    World w = world_of(random_gas(80, seed, 0.5), {}, loose());
    w.set_gravity(0.0);
    for (int k = 0; k < 10; ++k) {
      w.step(300);  // between rebuilds the list is stale; it must still hold every contact
      CHECK(w.contact_pairs_by_id() == brute_force_contacts(w));
    }
    CHECK(w.rebuilds() > 1);
  }
  // With 2 and 3 threads (the build's pair search runs in parts, one per thread, joined in grain
  // order): the same contacts at the first build and after a few. Few steps: more threads than
  // this machine's cores make the spinning team slow, and the list is what is checked.
  for (const int threads : {2, 3})
    for (unsigned seed : {1u, 2u}) {
      Numerics num = loose();
      num.threads = threads;
      World w = world_of(random_gas(80, seed, 0.5), {}, num);
      w.set_gravity(0.0);
      INFO("threads " << threads << ", seed " << seed);
      CHECK(w.contact_pairs_by_id() == brute_force_contacts(w));
      w.step(100);
      CHECK(w.contact_pairs_by_id() == brute_force_contacts(w));
    }
}

TEST_CASE("dem world: grains interact across the periodic seam and wrap", "[dem]") {
  const Box b = grft::test::small_box();
  Grains g;
  // Exactly on the seam (y = 0) and just across it (y = ly - 2.99 mm): 10 um overlap.
  g.add(0.05, 0.0, 0.02, 1.5e-3, kSpec.mass(3e-3));
  g.add(0.05, b.ly - 2.99e-3, 0.02, 1.5e-3, kSpec.mass(3e-3));
  World w = world_of(std::move(g));
  w.set_gravity(0.0);
  CHECK(w.contact_pairs_by_id().size() == 1);
  w.step(2000);
  const auto& s = w.grains();
  const int a = s.id[0] == 0 ? 0 : 1, c = 1 - a;
  // Pushed apart along y through the seam: grain 0 moves +y, grain 1 moves -y.
  CHECK(s.vy[a] > 0);
  CHECK(s.vy[c] < 0);
  CHECK(s.vy[a] == Approx(-s.vy[c]).epsilon(1e-12));
  w.step(20000);
  w.grains_mut();
  w.step(1);  // a rebuild wraps y into [0, ly)
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(w.grains().y[i] >= -0.5 * w.numerics().skin * kSpec.d_small);
    CHECK(w.grains().y[i] < b.ly + 0.5 * w.numerics().skin * kSpec.d_small);
  }
}

TEST_CASE("dem world: zero slip speed gives zero friction, never NaN", "[dem]") {
  // Two grains pressed together with identical velocities: the slip is exactly zero.
  Grains g;
  g.add(0.05, 0.006, 0.02, 1.5e-3, kSpec.mass(3e-3));
  g.add(0.05 + 2.99e-3, 0.006, 0.02, 1.5e-3, kSpec.mass(3e-3));
  World w = world_of(std::move(g));
  w.set_gravity(0.0);
  w.step(1);
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(w.grains().vy[i] == 0.0);
    CHECK(w.grains().vz[i] == 0.0);
    CHECK(w.grains().wy[i] == 0.0);
    CHECK(std::isfinite(w.grains().vx[i]));
  }
}

TEST_CASE("dem world: a run stops with an error naming the failed check", "[dem]") {
  SECTION("overlap bound") {
    Grains g;
    g.add(0.05, 0.006, 0.002, 1.5e-3, kSpec.mass(3e-3));
    g.vz[0] = -8.0;  // far above the impact speed the time step was chosen for
    World w = world_of(std::move(g));
    CHECK_THROWS_AS(w.step(2000), SimulationError);
    Grains g2;
    g2.add(0.05, 0.006, 0.002, 1.5e-3, kSpec.mass(3e-3));
    g2.vz[0] = -8.0;
    World w2 = world_of(std::move(g2));
    CHECK_THROWS_WITH(w2.step(2000), Catch::Contains("largest overlap") && Catch::Contains("max_overlap") &&
                                           Catch::Contains("--max-overlap") && Catch::Contains("a grain and a wall"));
    // Where: two grains thrown at each other in mid-air.
    Grains g3;
    g3.add(0.05, 0.006, 0.02, 1.5e-3, kSpec.mass(3e-3));
    g3.add(0.0531, 0.006, 0.02, 1.5e-3, kSpec.mass(3e-3));
    g3.vx[0] = 5.0;
    g3.vx[1] = -5.0;
    World w3 = world_of(std::move(g3));
    CHECK_THROWS_WITH(w3.step(2000), Catch::Contains("largest overlap") && Catch::Contains("between two grains"));
  }
  SECTION("non-finite state") {
    Grains g;
    g.add(0.05, 0.006, 0.02, 1.5e-3, kSpec.mass(3e-3));
    World w = world_of(g);
    w.step(1);
    w.grains_mut().vx[0] = std::nan("");
    CHECK_THROWS_WITH(w.step(1), Catch::Contains("not finite"));
    g.vz[0] = std::nan("");
    CHECK_THROWS_AS(world_of(g), grft::InputError);
  }
  SECTION("impossible parameters") {
    Grains g;
    g.add(0.05, 0.006, 0.02, 1.5e-3, kSpec.mass(3e-3));
    Numerics n;
    n.dt_safety = 1;
    CHECK_THROWS_WITH(world_of(g, {}, n), Catch::Contains("dt_safety"));
    CHECK_THROWS_WITH(world_of(g, {}, {}, Box{0.1, 0.005}), Catch::Contains("too thin"));
    Grains big;
    big.add(0.05, 0.006, 0.02, 5e-3, kSpec.mass(1e-2));
    CHECK_THROWS_WITH(world_of(big), Catch::Contains("diameter outside"));
  }
}

TEST_CASE("dem world: grains exactly on cell boundaries and on the seam find their contacts", "[dem]") {
  // The grid of the neighbour build: cell >= d_large + skin, nx = floor(lx / cell), boundaries
  // at lx k / nx. Grains sit exactly on those boundaries (and on y = 0 and y = ly), each with
  // a partner 2.99 mm away (10 um overlap) in the next cell or across the seam.
  const Box b = grft::test::small_box();
  const double cell = kSpec.d_large + 0.1 * kSpec.d_small;
  const int nx = static_cast<int>(b.lx / cell);
  Grains g;
  for (int k = 1; k + 1 < nx; k += 3) {
    const double xb = b.lx * k / nx;
    g.add(xb, 0.006, 0.02, 1.5e-3, kSpec.mass(3e-3));
    g.add(xb + 2.99e-3, 0.006, 0.02, 1.5e-3, kSpec.mass(3e-3));
  }
  g.add(0.05, b.ly, 0.04, 1.5e-3, kSpec.mass(3e-3));          // exactly on the far seam
  g.add(0.05, 2.99e-3, 0.04, 1.5e-3, kSpec.mass(3e-3));       // its partner through y = 0
  g.add(0.08, 0.0, 0.04, 1.5e-3, kSpec.mass(3e-3));           // exactly on the near seam
  g.add(0.08, b.ly - 2.99e-3, 0.04, 1.5e-3, kSpec.mass(3e-3));
  World w = world_of(std::move(g));
  w.set_gravity(0.0);
  const auto found = w.contact_pairs_by_id();
  CHECK(found == brute_force_contacts(w));
  CHECK(found.size() == w.grains().size() / 2);
}

TEST_CASE("dem world: the vectorised pair loop gives the reference loop's forces", "[dem]") {
  // The small settled bed with random velocities and spins added, so that every term of the
  // law (Hertz, damping, friction in both regimes, rotation) is exercised; 1, 2 and 3 threads
  // (the tiles and the thread ranges cut the list at different places); the paper's law, a
  // material (Hertz per pair) law with the same stiffness scale, the history spring, and
  // rolling resistance with the paper's law and with the history spring.
  // Tolerance: both loops add the same terms in the same order; what may differ is the
  // compiler's fused multiply-adds in the vector and scalar forms, a few ulps of the largest
  // pair force per term, so 1e-12 of the largest force on any grain is generous.
  const World& bed = *grft::test::small_bed().world;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  Grains g = bed.grains();
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.vx[i] = 0.05 * U(rng); g.vy[i] = 0.05 * U(rng); g.vz[i] = 0.05 * U(rng);
    g.wx[i] = 30 * U(rng); g.wy[i] = 30 * U(rng); g.wz[i] = 30 * U(rng);
  }
  ContactLaw material = bed.law();
  material.youngs_modulus = 1e8;
  material.poisson_ratio = 0.3;
  ContactLaw history = bed.law();
  history.history = true;
  // Rolling resistance, a term of both loops: with the paper's law and with the history spring.
  ContactLaw rolling = bed.law();
  rolling.mu_roll = 0.2;
  ContactLaw history_rolling = history;
  history_rolling.mu_roll = 0.2;
  const ContactLaw* laws[5] = {&bed.law(), &material, &history, &rolling, &history_rolling};
  const char* names[5] = {"paper's law", "material law", "history spring", "rolling resistance",
                          "history spring with rolling resistance"};
  for (int run = 0; run < 15; ++run) {
    const int threads = 1 + run % 3, law = run / 3;
    Numerics num = bed.numerics();
    num.threads = threads;
    World w(bed.box(), bed.spec(), *laws[law], num, g);
    if (laws[law]->history) w.step(20);  // springs stretched by 20 steps of slip
    const auto ref = w.forces_now(true);
    const auto fast = w.forces_now(false);
    double scale = 0.0;
    for (const auto& c : ref)
      for (double v : c) scale = std::max(scale, std::abs(v));
    REQUIRE(scale > 0.0);
    double worst = 0.0;
    for (int c = 0; c < 6; ++c) {
      REQUIRE(fast[c].size() == g.size());
      for (std::size_t i = 0; i < g.size(); ++i) worst = std::max(worst, std::abs(fast[c][i] - ref[c][i]));
    }
    INFO("threads " << threads << ", " << names[law] << ": largest difference " << worst
                    << " of largest force " << scale);
    CHECK(worst <= 1e-12 * scale);
    // Not vacuous: most grains of a settled bed are in contact.
    CHECK(w.contact_pairs_by_id().size() > g.size());
  }
}

TEST_CASE("dem world: a sparse gas of grains gets the reference forces", "[dem]") {
  // 400 grains placed at random at a volume fraction of 5%: a quarter of a half-list entry per
  // grain, so the 8 entries of a vector belong to grains far apart in the list and the packing
  // pass reads their i with gathers instead of its loads and permute (used when the 8 entries
  // span fewer than 16 grains, as in a dense bed, which the test above covers); some pairs
  // touch, most entries do not. Random velocities and spins; 1 and 2 threads. Tolerance as above.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(0, 1);
  Grains g;
  const Box box = grft::test::small_box();
  for (int k = 0; k < 400; ++k) {
    g.add(0.002 + 0.096 * U(rng), box.ly * U(rng), 0.002 + 0.096 * U(rng), 1.5e-3, kSpec.mass(3e-3));
    const std::size_t i = g.size() - 1;
    g.vx[i] = 0.05 * (2 * U(rng) - 1); g.vz[i] = 0.05 * (2 * U(rng) - 1);
    g.wx[i] = 30 * (2 * U(rng) - 1); g.wy[i] = 30 * (2 * U(rng) - 1);
  }
  for (int threads : {1, 2}) {
    Numerics num;
    num.threads = threads;
    World w(box, kSpec, ContactLaw{}, num, g);
    const auto ref = w.forces_now(true);
    const auto fast = w.forces_now(false);
    const std::size_t pairs = w.contact_pairs_by_id().size();
    REQUIRE(pairs > 20);               // some touch ...
    REQUIRE(pairs < g.size() / 2);     // ... and the gas is sparse
    double scale = 0.0, worst = 0.0;
    for (int c = 0; c < 6; ++c)
      for (std::size_t i = 0; i < g.size(); ++i) {
        scale = std::max(scale, std::abs(ref[c][i]));
        worst = std::max(worst, std::abs(fast[c][i] - ref[c][i]));
      }
    INFO("threads " << threads << ": " << pairs << " pairs in contact; largest difference " << worst << " of "
                    << scale);
    REQUIRE(scale > 0.0);
    CHECK(worst <= 1e-12 * scale);
  }
}

TEST_CASE("dem world: a run is deterministic for a fixed thread count", "[dem]") {
  const World& bed = *grft::test::small_bed().world;
  for (int threads : {1, 2}) {
    Numerics num = bed.numerics();
    num.threads = threads;
    World a(bed.box(), bed.spec(), bed.law(), num, bed.grains());
    World b(bed.box(), bed.spec(), bed.law(), num, bed.grains());
    a.set_gravity(20.0);  // a disturbance, so that the grains move
    b.set_gravity(20.0);
    a.step(400);
    b.step(150);
    b.step(250);  // split calls: the step's fused passes leave the state of a completed step
    const Grains& ga = a.grains();
    const Grains& gb = b.grains();
    bool same = ga.size() == gb.size();
    for (std::size_t i = 0; same && i < ga.size(); ++i)
      same = ga.id[i] == gb.id[i] && ga.x[i] == gb.x[i] && ga.z[i] == gb.z[i] && ga.vx[i] == gb.vx[i] &&
             ga.wy[i] == gb.wy[i];
    INFO("threads " << threads);
    CHECK(same);
  }
}

TEST_CASE("dem world: a grain with more neighbours than a tile holds gets the reference forces", "[dem]") {
  // A 20 mm grain on the floor under a shell of 2000 half-millimetre grains (the size ratio a
  // general medium may have): the big grain's half list has far more than the tile's 512
  // entries, so the vectorised loop hands it to the one-pair-at-a-time path. Only forces are
  // compared (the shell overlaps itself; nothing is stepped). Tolerance as above.
  GrainSpec spec;
  spec.d_small = 1e-3;
  spec.d_large = 20e-3;
  Grains g;
  const double R = 10e-3, r = 0.5e-3;
  g.add(0.03, 0.03, R, R, spec.mass(2 * R));
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> U(0, 1);
  while (g.size() < 2001) {
    // the upper hemisphere, radius R + 0.2 r .. R + 0.9 r: every small grain touches the big one
    const double ct = U(rng), phi = 6.283185307179586 * U(rng), st = std::sqrt(1 - ct * ct);
    const double rad = R + r * (0.2 + 0.7 * U(rng));
    g.add(0.03 + rad * st * std::cos(phi), 0.03 + rad * st * std::sin(phi), R + rad * ct, r, spec.mass(2 * r));
    const std::size_t i = g.size() - 1;
    g.vx[i] = 0.01 * (2 * U(rng) - 1);
    g.wy[i] = 20 * (2 * U(rng) - 1);
  }
  for (int threads : {1, 2}) {
    Numerics num;
    num.threads = threads;
    World w(Box{0.1, 0.07}, spec, ContactLaw{}, num, g);
    const auto ref = w.forces_now(true);
    const auto fast = w.forces_now(false);
    std::size_t with_big = 0;
    for (const auto& pr : w.contact_pairs_by_id()) with_big += pr.first == 0 ? 1 : 0;
    REQUIRE(with_big > 1000);
    double scale = 0.0, worst = 0.0;
    for (int c = 0; c < 6; ++c)
      for (std::size_t i = 0; i < g.size(); ++i) {
        scale = std::max(scale, std::abs(ref[c][i]));
        worst = std::max(worst, std::abs(fast[c][i] - ref[c][i]));
      }
    INFO("threads " << threads << ": largest difference " << worst << " of largest force " << scale);
    CHECK(worst <= 1e-12 * scale);
  }
}

TEST_CASE("dem world: whole runs of the vectorised and the reference pair loop agree under the history law", "[dem]") {
  // The history springs live from step to step in the list entries; the vectorised loop packs
  // the touching entries and stores their springs back by entry, which forces_now() (one
  // evaluation) does not exercise. Here grain B falls on grain A (on the floor; elsewhere D
  // rests on C, so the tile always holds a touching pair) while sliding along x, bounces a few
  // micrometres and lands again some 800 steps later with no neighbour build in between; the
  // whole run is made twice, stepped with each loop. They differ by the loops' rounding only:
  // measured 0 in the native Release build and in the ASan build (its scalar pack), the loops
  // rounding alike on this scene; 1e-9 of B's speed allows for other compilers and targets.
  // Power: storing half of each spring (a mutation of the
  // vectorised loop) fails it. Not observable here, and not claimed: the clearing of an opened
  // contact's spring (a sliding re-contact resets the spring at its Coulomb cap at once).
  auto run = [](bool reference) {
    Grains g;
    g.add(0.05, 0.006, 1.5e-3, 1.5e-3, kSpec.mass(3e-3));         // A, on the floor
    g.add(0.05, 0.006, 4.5e-3 + 2e-6, 1.5e-3, kSpec.mass(3e-3));  // B, just above A
    g.add(0.02, 0.006, 1.5e-3, 1.5e-3, kSpec.mass(3e-3));         // C, on the floor
    g.add(0.02, 0.006, 4.5e-3 - 1e-6, 1.5e-3, kSpec.mass(3e-3));  // D, resting on C
    g.vx[1] = 0.03;
    g.vz[1] = -0.01;
    ContactLaw law;
    law.history = true;
    World w(grft::test::small_box(), kSpec, law, Numerics{}, g);
    w.set_reference_pair_loop(reference);
    auto index_of = [&w](std::int32_t id) {  // grains are re-ordered at each build
      const Grains& s = w.grains();
      for (std::size_t i = 0; i < s.size(); ++i)
        if (s.id[i] == id) return i;
      return std::size_t(0);
    };
    auto a = [&]() { return index_of(0); };
    auto b = [&]() { return index_of(1); };
    auto gap = [&]() {
      const Grains& s = w.grains();
      const std::size_t i = a(), j = b();
      return std::hypot(s.x[j] - s.x[i], s.z[j] - s.z[i]) - (s.r[i] + s.r[j]);
    };
    // Until B is apart from A and rising after an impact; returns the steps taken.
    auto bounce = [&]() {
      bool touched = false;
      long steps = 0;
      while (steps < 20000 && !(touched && gap() > 0.0 && w.grains().vz[b()] > 0.0)) {
        w.step(1);
        ++steps;
        touched = touched || gap() < 0.0;
      }
      REQUIRE(touched);
      REQUIRE(steps < 20000);
      return steps;
    };
    bounce();
    const double spin_after_first = w.grains().wy[b()];
    const long builds = w.rebuilds();
    REQUIRE(bounce() > 50);          // a real flight, not the first contact's chatter
    REQUIRE(w.rebuilds() == builds);  // the springs stayed in one list throughout
    return std::array<double, 4>{w.grains().vx[b()], w.grains().vz[b()], w.grains().wy[b()], spin_after_first};
  };
  const auto fast = run(false), ref = run(true);
  INFO("B after the second impact: vx " << fast[0] << " / " << ref[0] << ", vz " << fast[1] << " / " << ref[1]
                                        << ", spin " << fast[2] << " / " << ref[2] << " (after the first " << fast[3]
                                        << ")");
  REQUIRE(fast[3] != 0.0);  // the first impact's friction turned B: a spring was stretched
  const double speed = std::hypot(ref[0], ref[1]);
  INFO("differences over B's speed: vx " << std::abs(fast[0] - ref[0]) / speed << ", vz "
                                         << std::abs(fast[1] - ref[1]) / speed << ", spin r "
                                         << std::abs(fast[2] - ref[2]) * 1.5e-3 / speed);
  CHECK(std::abs(fast[0] - ref[0]) <= 1e-9 * speed);
  CHECK(std::abs(fast[1] - ref[1]) <= 1e-9 * speed);
  CHECK(std::abs(fast[2] - ref[2]) * 1.5e-3 <= 1e-9 * speed);
}

TEST_CASE("dem world: the history springs survive a neighbour build", "[dem]") {
  // A build renumbers grains and list entries; the springs follow their pairs by the grains'
  // ids: the forces on every grain (matched by id) are the same before and after a forced build.
  const World& bed = *grft::test::small_bed().world;
  ContactLaw law = bed.law();
  law.history = true;
  Grains g = bed.grains();
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> U(-1, 1);
  for (std::size_t i = 0; i < g.size(); ++i) g.vx[i] = 0.02 * U(rng);
  World w(bed.box(), bed.spec(), law, bed.numerics(), g);
  w.step(50);
  auto by_id = [&](const std::array<std::vector<double>, 6>& f) {
    std::vector<double> out(6 * w.grains().size());
    for (std::size_t i = 0; i < w.grains().size(); ++i)
      for (int c = 0; c < 6; ++c) out[6 * static_cast<std::size_t>(w.grains().id[i]) + c] = f[c][i];
    return out;
  };
  const auto before = by_id(w.forces_now(false));
  w.grains_mut();  // invalidates the list: the next evaluation builds a new one
  const auto after = by_id(w.forces_now(false));
  double scale = 0, worst = 0;
  for (std::size_t k = 0; k < before.size(); ++k) {
    scale = std::max(scale, std::abs(before[k]));
    worst = std::max(worst, std::abs(after[k] - before[k]));
  }
  // The pair loop adds the same terms in another order after the renumbering: rounding only.
  CHECK(worst <= 1e-12 * scale);
  CHECK(scale > 0.0);
}
