// The contact law and binary collisions: the DEM's step against an independent integration.
#include <catch2/catch.hpp>

#include <cmath>

#include "dem_fixtures.hpp"
#include "grft/dem/contact.hpp"

using namespace grft::dem;

namespace {
const GrainSpec kSpec;
const double kMs = kSpec.mass(kSpec.d_small), kMl = kSpec.mass(kSpec.d_large);
struct Pair { const char* name; double m_eff; double r1, r2; bool wall; };
const Pair kPairs[] = {{"small-small", kMs / 2, 1.5e-3, 1.5e-3, false},
                       {"small-large", kMs * kMl / (kMs + kMl), 1.5e-3, 1.7e-3, false},
                       {"large-large", kMl / 2, 1.7e-3, 1.7e-3, false},
                       {"small-wall", kMs, 1.5e-3, 0, true},
                       {"large-wall", kMl, 1.7e-3, 0, true}};

// Head-on collision of real grains in a World (no gravity): restitution from the velocities.
double world_restitution(const Pair& p, double v, const ContactLaw& law = {}) {
  Grains g;
  if (p.wall) {
    g.add(0.05, 0.006, p.r1 + 1e-9, p.r1, kSpec.mass(2 * p.r1));
    g.vz[0] = -v;
  } else {
    g.add(0.05, 0.006, 0.02, p.r1, kSpec.mass(2 * p.r1));
    g.add(0.05, 0.006, 0.02 + p.r1 + p.r2 + 1e-9, p.r2, kSpec.mass(2 * p.r2));
    // Equal and opposite momenta: approach speed v.
    const double m1 = g.m[0], m2 = g.m[1];
    g.vz[0] = v * m2 / (m1 + m2);
    g.vz[1] = -v * m1 / (m1 + m2);
  }
  Numerics num;
  num.max_overlap = 0.02;  // a 1 m/s small-small impact reaches 1.01% of d_small
  World w = grft::test::world_of(std::move(g), law, num);
  w.set_gravity(0.0);
  const long n = std::lround(20 * undamped_collision(law, law.k, p.m_eff, v).duration / w.dt());
  w.step(n);
  const auto& s = w.grains();
  if (p.wall) return s.vz[0] / v;
  // The grains may have been re-ordered by the neighbour build: use ids.
  const int a = s.id[0] == 0 ? 0 : 1, b = 1 - a;
  return (s.vz[b] - s.vz[a]) / v;
}
}  // namespace

TEST_CASE("dem contact: normal force is Hertz plus damping, never attractive", "[dem]") {
  const ContactLaw law;
  CHECK(normal_force(law, 0.0, 1.0) == 0.0);
  CHECK(normal_force(law, -1e-6, 1.0) == 0.0);
  const double d = 4e-6;
  CHECK(normal_force(law, d, 0.0) == Approx(2e6 * std::pow(d, 1.5)).epsilon(1e-14));
  CHECK(normal_force(law, d, 0.1) == Approx(2e6 * std::pow(d, 1.5) + 15 * 0.1 * std::sqrt(d)).epsilon(1e-14));
  // Separating fast: the damping term would pull; clamped at 0.
  CHECK(normal_force(law, d, -10.0) == 0.0);
  CHECK_THROWS_WITH(ContactLaw{-1.0}.validate(), Catch::Contains("k"));
  ContactLaw z;
  z.slip_speed = 0;
  CHECK_THROWS_WITH(z.validate(), Catch::Contains("slip_speed"));
}

TEST_CASE("dem contact: undamped Hertz closed form against the ODE", "[dem]") {
  ContactLaw law;
  law.gn = 0;
  for (double v : {0.1, 0.4, 1.0}) {
    const HertzCollision h = hertz_collision(law.k, kMs / 2, v);
    const CollisionResult o = collide_ode(law, kMs / 2, v);
    // ODE tolerances 1e-12; bisection to 60 halvings: agreement to 1e-8 relative.
    CHECK(o.duration == Approx(h.duration).epsilon(1e-8));
    CHECK(o.max_overlap == Approx(h.max_overlap).epsilon(1e-4));  // sampled on 2000 output steps
    CHECK(o.restitution == Approx(1.0).epsilon(1e-8));
  }
}

TEST_CASE("dem contact: binary collisions in the DEM match the ODE to 1e-3", "[dem]") {
  const ContactLaw law;
  // The DEM's time step: Hertz time of the lightest pair at 0.5 m/s over 40.
  const double dt = hertz_collision(law.k, kMs / 2, 0.5).duration / 40.0;
  for (const auto& p : kPairs)
    for (double v : {0.1, 0.4, 1.0}) {
      INFO(p.name << " at " << v << " m/s");
      const CollisionResult ode = collide_ode(law, p.m_eff, v);
      const CollisionResult dem = collide_verlet(law, p.m_eff, v, dt);
      CHECK(std::abs(dem.restitution - ode.restitution) <= 1e-3 * ode.restitution);
      CHECK(std::abs(dem.duration - ode.duration) <= 1e-3 * ode.duration);
      // The World (pair loop, wall forces, re-ordering) gives the restitution of the
      // one-degree-of-freedom integration of the same law: the grains touch at another phase
      // of the first step (they start 1 nm apart), which moves e by O(dt^2): 1e-4.
      CHECK(world_restitution(p, v) == Approx(dem.restitution).epsilon(1e-4));
    }
}

TEST_CASE("dem contact: restitution at 0.4 m/s beside the paper's 0.92 +- 0.05", "[dem]") {
  // The independent integration of the paper's law: about 0.83 (small-small) to 0.885
  // (large grain on a wall). The paper's claim that G_n matches e = 0.92 +- 0.05 holds only
  // at the edge of its error bar; grft keeps the paper's constants (docs/dem.md).
  const ContactLaw law;
  CHECK(collide_ode(law, kMs / 2, 0.4).restitution == Approx(0.831).margin(2e-3));
  CHECK(collide_ode(law, kMl, 0.4).restitution == Approx(0.885).margin(2e-3));
}

TEST_CASE("dem contact: Hertz from the material, per pair, against the closed form", "[dem]") {
  // Two grains of radii 1.5 and 1.7 mm overlapping by 1 um at rest, and one on the floor:
  // F = (4/3) E* sqrt(R*) delta^{3/2}, E* = E / (2 (1 - nu^2)) between grains, E / (1 - nu^2)
  // on the rigid floor (R* = r). The time step follows the small-small pair's stiffness.
  ContactLaw law;
  law.youngs_modulus = 5e7;
  law.poisson_ratio = 0.25;
  REQUIRE_NOTHROW(law.validate());
  const double e1 = 5e7 / (1 - 0.0625), r1 = 1.5e-3, r2 = 1.7e-3, delta = 1e-6;
  const GrainSpec spec;
  Grains g;
  g.add(0.05, 0.006, 0.02, r1, spec.mass(2 * r1));
  g.add(0.05 + r1 + r2 - delta, 0.006, 0.02, r2, spec.mass(2 * r2));
  g.add(0.03, 0.006, r1 - delta, r1, spec.mass(2 * r1));
  World w(grft::test::small_box(), spec, law, Numerics{}, std::move(g));
  w.set_gravity(0.0);
  const auto f = w.forces_now(false);
  // Closed forms; 1e-12: the overlap 1 um is the difference of 1e-2 m coordinates (rounding 1e-18 m).
  const double pair = 4.0 / 3.0 * 0.5 * e1 * std::sqrt(r1 * r2 / (r1 + r2)) * std::pow(delta, 1.5);
  const double wall = 4.0 / 3.0 * e1 * std::sqrt(r1) * std::pow(delta, 1.5);
  const Grains& G = w.grains();  // the build reorders grains: identify them by position
  for (std::size_t i = 0; i < G.size(); ++i) {
    if (G.z[i] < 0.01) CHECK(f[2][i] == Approx(wall).epsilon(1e-9));
    else if (G.x[i] < 0.051) CHECK(f[0][i] == Approx(-pair).epsilon(1e-9));
    else CHECK(f[0][i] == Approx(pair).epsilon(1e-9));
  }
  const double m_eff = 0.5 * spec.mass(spec.d_small);
  const double k_ss = 4.0 / 3.0 * 0.5 * e1 * std::sqrt(0.25 * spec.d_small);
  CHECK(w.collision_time() == Approx(hertz_collision(k_ss, m_eff, Numerics{}.impact_speed).duration).epsilon(1e-14));
  ContactLaw bad = law;
  bad.poisson_ratio = 0.5;
  CHECK_THROWS_WITH(bad.validate(), Catch::Contains("Poisson"));
  bad = law;
  bad.youngs_modulus = -1;
  CHECK_THROWS_WITH(bad.validate(), Catch::Contains("Young"));
}

TEST_CASE("dem contact: the history spring sticks, then slides at the Coulomb cap", "[dem]") {
  // Two grains of 1e6 kg (the contact forces move them by nothing) overlapping by 10 um along x;
  // the second slides along z at u = 1e-3 m/s. Reference, closed form: the spring stretches by
  // u dt per step, F_t = k_t u t + g_t u with k_t = ratio (3/2) k sqrt(delta), g_t = G_n sqrt(delta),
  // until it reaches mu F_n (F_n = k delta^{3/2}); from then on F_t = mu F_n.
  ContactLaw law;
  law.history = true;
  const double r = 1.5e-3, delta = 1e-5, u = 1e-3, M = 1e6;
  Grains g;
  g.add(0.05, 0.006, 0.02, r, M);
  g.add(0.05 + 2 * r - delta, 0.006, 0.02, r, M);
  g.vz[1] = u;
  World w(grft::test::small_box(), GrainSpec{}, law, Numerics{}, std::move(g));
  w.set_gravity(0.0);
  const double s = std::sqrt(delta), fn = law.k * delta * s, kt = law.tangential_ratio * 1.5 * law.k * s,
               gt = law.gn * s;
  const double dt = w.dt();
  w.step(0);  // the evaluation at t = 0 reads the (empty) spring and stores nothing
  int stuck = 0, slid = 0;
  for (int k = 1; k <= 1500; ++k) {
    w.step(1);
    // After k steps the spring holds k steps of slip; forces_now's evaluation adds the next one
    // to its force (and stores nothing): k + 1 steps of stretch.
    const auto f = w.forces_now(false);
    const Grains& G = w.grains();
    const std::size_t b = G.x[0] > G.x[1] ? 0 : 1, a = 1 - b;  // the moving grain, the other
    // The friction on it (opposing +z): its force less the normal part along the contact normal,
    // which turns as the grain slides.
    const double nx = G.x[b] - G.x[a], nz = G.z[b] - G.z[a], nn = std::hypot(nx, nz);
    const double fnorm = (f[0][b] * nx + f[2][b] * nz) / nn;
    const double ft = -(f[2][b] - fnorm * nz / nn);
    // Sliding, the cap is mu times the normal force at the overlap of the moment (the slide
    // opens the contact by dz^2 / 2 dx, 5e-4 of the overlap by the end).
    const double expect = std::min(kt * u * dt * (k + 1) + gt * u, law.mu_pp * fnorm);
    INFO("step " << k);
    // 1e-4: the grain slides 5 um over the run, turning the contact normal by up to 2e-3 rad;
    // the spring's projection and the friction's direction change by its square, 3e-6.
    REQUIRE(ft == Approx(expect).epsilon(1e-4));
    (expect < law.mu_pp * fnorm ? stuck : slid)++;
    CHECK(fnorm == Approx(fn).epsilon(1e-3));  // k delta^{3/2}, the overlap opening by up to 5e-4
  }
  CHECK(stuck > 100);  // both regimes were run
  CHECK(slid > 100);
}


TEST_CASE("dem contact: the Hookean law's collision against its closed form, in the ODE, the step and a World",
          "[dem]") {
  // Silbert et al. 2001's Hookean set on 3.2 mm, 2500 kg/m^3 grains (data/media/silbert2001_hooke.json):
  // k_n = 2e5 m g / d, G_n = m_eff gamma_n with gamma_n = 50 sqrt(g / d).
  const double d = 3.2e-3, m = 2500 * M_PI / 6 * d * d * d;
  ContactLaw law;
  law.hooke = true;
  law.k = 2e5 * m * 9.81 / d;
  law.gn = 0.5 * m * 50 * std::sqrt(9.81 / d);
  law.validate();
  for (double v : {0.1, 1.0}) {
    const grft::test::HookeClosedForm c = grft::test::hooke_closed_form(law.k, law.gn, 0.5 * m, v);
    const CollisionResult o = collide_ode(law, 0.5 * m, v);
    INFO("v = " << v << ": e " << o.restitution << " (closed form " << c.restitution << ")");
    // ODE tolerances 1e-12 and the bisection: 1e-8; the overlap sampled on 2000 output steps.
    CHECK(o.restitution == Approx(c.restitution).epsilon(1e-8));
    CHECK(o.duration == Approx(c.duration).epsilon(1e-8));
    CHECK(o.max_overlap == Approx(c.max_overlap).epsilon(1e-5));
    // Silbert's 0.88 is the restitution of the same law with an attractive tail (ending at
    // delta = 0): exp(-pi a / w_d). The clamp at F_n = 0 gives a little more.
    const double a = law.gn / m, wd = std::sqrt(2 * law.k / m - a * a);
    CHECK(std::exp(-M_PI * a / wd) == Approx(0.88).margin(5e-3));
    CHECK(o.restitution > std::exp(-M_PI * a / wd));
  }
  // A linear law's restitution does not depend on the speed.
  CHECK(collide_ode(law, 0.5 * m, 0.1).restitution == Approx(collide_ode(law, 0.5 * m, 1.0).restitution).epsilon(1e-8));
  // Undamped: a half period of the spring, pi sqrt(m_eff / k), at any speed.
  ContactLaw elastic = law;
  elastic.gn = 0;
  const HertzCollision h = undamped_collision(elastic, elastic.k, 0.5 * m, 0.4);
  CHECK(h.duration == Approx(M_PI * std::sqrt(0.5 * m / law.k)).epsilon(1e-15));
  CHECK(collide_ode(elastic, 0.5 * m, 0.4).duration == Approx(h.duration).epsilon(1e-8));
  CHECK(collide_ode(elastic, 0.5 * m, 0.4).restitution == Approx(1.0).epsilon(1e-8));
  // The DEM's step and the World (pair loop, walls) on the same law, at the World's time step.
  const double dt = undamped_collision(law, law.k, 0.5 * m, 0.5).duration / 40.0;
  const Pair mono[] = {{"pair", 0.5 * m, 0.5 * d, 0.5 * d, false}, {"wall", m, 0.5 * d, 0, true}};
  for (const Pair& p : mono) {
    INFO(p.name);
    const CollisionResult ode = collide_ode(law, p.m_eff, 0.4);
    const CollisionResult dem = collide_verlet(law, p.m_eff, 0.4, dt), half = collide_verlet(law, p.m_eff, 0.4, dt / 2);
    // The dashpot's force jumps to G_n v at first touch, inside a step: a first-order error in
    // e of order (G_n / m_eff) dt (6e-3 here), where Hertz's damping starts from 0 and the step
    // is second order (the 1e-3 of the test above). Halving dt halves it.
    const double first_order = p.m_eff > 0 ? law.gn / p.m_eff * dt : 0.0;
    const double err = std::abs(dem.restitution - ode.restitution), err2 = std::abs(half.restitution - ode.restitution);
    CHECK(err <= first_order);
    CHECK(err / err2 == Approx(2.0).margin(0.4));
    CHECK(std::abs(dem.duration - ode.duration) <= 1e-3 * ode.duration);
  }
  // Real grains in a World (the pair loop and the wall loop): within the same first-order bound
  // of the ODE, at the World's own step (its lightest pair's period over 40).
  const double mw = kSpec.mass(d), dt_world = undamped_collision(law, law.k, kMs / 2, 0.5).duration / 40.0;
  const Pair real[] = {{"pair in a World", 0.5 * mw, 0.5 * d, 0.5 * d, false},
                       {"wall in a World", mw, 0.5 * d, 0, true}};
  for (const Pair& p : real) {
    INFO(p.name);
    CHECK(std::abs(world_restitution(p, 0.4, law) - collide_ode(law, p.m_eff, 0.4).restitution) <=
          law.gn / p.m_eff * dt_world);
  }
  CHECK(normal_force(law, 1e-6, 0.0) == Approx(law.k * 1e-6).epsilon(1e-15));
  CHECK(normal_force(law, 1e-6, 0.01) == Approx(law.k * 1e-6 + law.gn * 0.01).epsilon(1e-15));
  CHECK(normal_force(law, 1e-6, -1.0) == 0.0);
  CHECK(elastic_energy(law.k, 1e-6, true) == Approx(0.5 * law.k * 1e-12).epsilon(1e-15));
  ContactLaw both = law;
  both.youngs_modulus = 6.3e10;
  both.poisson_ratio = 0.2;
  CHECK_THROWS_WITH(both.validate(), Catch::Contains("Hookean"));
}

TEST_CASE("dem contact: a grain at rest on the floor under the Hookean law sinks m g / k", "[dem]") {
  // The wall loop's linear law: the static overlap of the Hookean spring, where Hertz's would be
  // (m g / k)^{2/3}; settled by its own damping over many periods.
  ContactLaw law;
  law.hooke = true;
  law.k = 2.6e4;
  law.gn = 0.06;
  const double r = 1.6e-3, m = GrainSpec{}.mass(2 * r);
  Grains g;
  g.add(0.05, 0.006, r, r, m);
  World w = grft::test::world_of(std::move(g), law);
  w.step(std::lround(400 * M_PI * std::sqrt(m / law.k) / w.dt()));
  const double overlap = r - w.grains().z[0];
  CHECK(overlap == Approx(m * w.gravity() / law.k).epsilon(1e-6));
  CHECK(std::abs(w.grains().vz[0]) < 1e-9);
}
