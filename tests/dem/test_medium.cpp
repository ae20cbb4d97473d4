// The medium file: the preset is the paper's law to the bit, fractions and restitution convert
// by their closed forms and the ODE reference, and every malformed file is refused by name.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "dem_fixtures.hpp"
#include "grft/dem/medium.hpp"
#include "grft/error.hpp"
#include "grft/angles.hpp"

using namespace grft::dem;
using Catch::Contains;

namespace {
using grft::kPi;  // grft/angles.hpp
const std::string kGood = R"({"name": "n", "source": "s",
  "grains": {"diameters_m": [0.003, 0.0034], "number_fractions": [0.5, 0.5], "density_kg_m3": 2470},
  "contact": {"stiffness_k": 2e6, "damping_gn": 15, "friction_grain_grain": 0.1, "friction_grain_intruder": 0.27}})";

std::string with(const std::string& from, const std::string& to) {
  std::string s = kGood;
  const auto at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}
}  // namespace

TEST_CASE("dem medium: the glass-bead preset is today's defaults exactly", "[dem]") {
  const DemMedium m = read_medium(std::string(GRFT_SOURCE_DIR) + "/data/media/glass_ding2011.json");
  const GrainSpec g;
  const ContactLaw l;
  CHECK(m.grains.d_small == g.d_small);
  CHECK(m.grains.d_large == g.d_large);
  CHECK(m.grains.density == g.density);
  CHECK(m.grains.fraction_small == g.fraction_small);
  CHECK(m.grains.uniform == g.uniform);
  CHECK(m.law.k == l.k);
  CHECK(m.law.gn == l.gn);
  CHECK(m.law.mu_pp == l.mu_pp);
  CHECK(m.law.mu_pi == l.mu_pi);
  CHECK(m.law.slip_speed == l.slip_speed);
  CHECK(m.gravity == 9.81);
  CHECK_THAT(m.provenance(), Contains("medium_source: Ding, Gravish & Goldman"));
  CHECK_THAT(m.provenance(), Contains("glass_ding2011.json"));
}

TEST_CASE("dem medium: the rolling-resistance preset is the paper's glass beads plus mu_r 0.2", "[dem]") {
  const DemMedium lit = read_medium(std::string(GRFT_SOURCE_DIR) + "/data/media/glass_ding2011.json");
  const DemMedium rol = read_medium(std::string(GRFT_SOURCE_DIR) + "/data/media/glass_ding2011_rolling.json");
  CHECK(rol.law.mu_roll == 0.2);
  CHECK(lit.law.mu_roll == 0.0);
  CHECK(rol.grains.d_small == lit.grains.d_small);
  CHECK(rol.grains.d_large == lit.grains.d_large);
  CHECK(rol.grains.fraction_small == lit.grains.fraction_small);
  CHECK(rol.grains.density == lit.grains.density);
  CHECK(rol.law.k == lit.law.k);
  CHECK(rol.law.gn == lit.law.gn);
  CHECK(rol.law.mu_pp == lit.law.mu_pp);
  CHECK(rol.law.mu_pi == lit.law.mu_pi);
  CHECK(rol.law.slip_speed == lit.law.slip_speed);
  CHECK(rol.gravity == lit.gravity);
  CHECK_THAT(rol.source, Contains("Not a published parameter set"));
}

TEST_CASE("dem medium: mass fractions, one size and a uniform range", "[dem]") {
  // Mass fractions 1:1 of 3.0 and 3.4 mm: by number n_k proportional to 1 / d_k^3.
  const DemMedium m = parse_medium(with("number_fractions", "mass_fractions"), "t");
  const double a = 1 / std::pow(3.0, 3), b = 1 / std::pow(3.4, 3);
  CHECK(m.grains.fraction_small == Approx(a / (a + b)).epsilon(1e-14));
  const DemMedium one = parse_medium(
      with(R"("diameters_m": [0.003, 0.0034], "number_fractions": [0.5, 0.5])", R"("diameters_m": [0.002])"), "t");
  CHECK(one.grains.d_small == 0.002);
  CHECK(one.grains.d_large == 0.002);
  CHECK(one.grains.mean_diameter() == 0.002);
  const DemMedium u = parse_medium(with(R"("diameters_m": [0.003, 0.0034], "number_fractions": [0.5, 0.5])",
                                        R"("diameter_range_m": [0.002, 0.004])"),
                                   "t");
  REQUIRE(u.grains.uniform);
  // Closed forms over d uniform in [2, 4] mm: mean d^3 = (4^4 - 2^4) / (4 * 2) mm^3 = 30 mm^3.
  CHECK(u.grains.mean_volume() == Approx(kPi / 6 * 30e-9).epsilon(1e-12));
  CHECK(u.grains.mean_diameter() == Approx(0.003).epsilon(1e-15));
  // Stratified sizes: the first and last of 1000 half a step inside the range.
  CHECK(u.grains.diameter_of(0, 1000) == Approx(0.002 + 0.5e-3 * 0.002).epsilon(1e-12));
  CHECK(u.grains.diameter_of(999, 1000) == Approx(0.004 - 0.5e-3 * 0.002).epsilon(1e-12));
}

TEST_CASE("dem medium: more than two sizes (a sieve analysis) by number and by mass", "[dem]") {
  // Four classes, given out of order with mass fractions: by number n_k proportional to
  // m_k / d_k^3, sorted by diameter; the mean diameter and volume, and the counts of a bed of
  // 1000 grains (class k for round(F_{k-1} n) <= i < round(F_k n)), against those closed forms.
  const DemMedium m = parse_medium(
      with(R"("diameters_m": [0.003, 0.0034], "number_fractions": [0.5, 0.5])",
           R"("diameters_m": [0.004, 0.002, 0.003, 0.0025], "mass_fractions": [0.4, 0.1, 0.3, 0.2])"),
      "t");
  const GrainSpec& g = m.grains;
  REQUIRE(g.classes());
  const std::vector<double> d = {0.002, 0.0025, 0.003, 0.004}, mass = {0.1, 0.2, 0.3, 0.4};
  std::vector<double> f(4);
  double t = 0.0;
  for (int k = 0; k < 4; ++k) t += mass[k] / std::pow(d[k], 3);
  double mean_d = 0.0, mean_v = 0.0;
  for (int k = 0; k < 4; ++k) {
    f[k] = mass[k] / std::pow(d[k], 3) / t;
    CHECK(g.class_diameters[k] == d[k]);
    CHECK(g.class_fractions[k] == Approx(f[k]).epsilon(1e-14));
    mean_d += f[k] * d[k];
    mean_v += f[k] * kPi / 6 * std::pow(d[k], 3);
  }
  CHECK(g.d_small == 0.002);
  CHECK(g.d_large == 0.004);
  CHECK(g.mean_diameter() == Approx(mean_d).epsilon(1e-14));
  CHECK(g.mean_volume() == Approx(mean_v).epsilon(1e-14));
  std::vector<int> count(4, 0);
  for (std::size_t i = 0; i < 1000; ++i)
    for (int k = 0; k < 4; ++k) count[k] += g.diameter_of(i, 1000) == d[k];
  double cum = 0.0;
  long before = 0;
  for (int k = 0; k < 4; ++k) {
    cum += f[k];
    const long upto = k == 3 ? 1000 : std::lround(cum * 1000);
    CHECK(count[k] == upto - before);
    before = upto;
  }
  // The spec's own checks: fractions that do not sum to 1, d_small not the smallest class.
  GrainSpec bad = g;
  bad.class_fractions[0] += 0.1;
  CHECK_THROWS_WITH(bad.validate(), Contains("sum to 1"));
  bad = g;
  bad.d_small = 0.001;
  CHECK_THROWS_WITH(bad.validate(), Contains("smallest"));
}

TEST_CASE("dem medium: a material law from Young's modulus and Poisson's ratio", "[dem]") {
  // k reports the small-small pair's (4/3) E* sqrt(R*); a restitution is solved for the mean pair.
  const DemMedium m = parse_medium(
      with(R"("stiffness_k": 2e6, "damping_gn": 15)",
           R"("youngs_modulus_Pa": 1e8, "poisson_ratio": 0.3, "restitution": {"value": 0.8, "at_speed_m_s": 0.4})"),
      "t");
  REQUIRE(m.law.material());
  const double e_star = 1e8 / (2 * (1 - 0.09));
  CHECK(m.law.k == Approx(4.0 / 3.0 * e_star * std::sqrt(0.25 * 0.003)).epsilon(1e-14));
  ContactLaw mean = m.law;
  const double dm = m.grains.mean_diameter();
  mean.k = m.law.pair_k(0.5 * dm, 0.5 * dm);
  CHECK(collide_ode(mean, 0.5 * m.grains.mass(dm), 0.4).restitution == Approx(0.8).margin(2e-6));
  // The history spring of a material takes Mindlin's ratio 2 (1 - nu) / (2 - nu) unless given.
  const DemMedium h = parse_medium(
      with(R"("stiffness_k": 2e6, "damping_gn": 15)",
           R"("youngs_modulus_Pa": 1e8, "poisson_ratio": 0.3, "damping_gn": 15, "tangential": "history-spring")"),
      "t");
  CHECK(h.law.history);
  CHECK(h.law.tangential_ratio == Approx(2 * 0.7 / 1.7).epsilon(1e-15));
}

TEST_CASE("dem medium: damping from a restitution reproduces it, and the paper's G_n", "[dem]") {
  // Reference: the ODE collision (collide_ode). The paper's G_n = 15 gives some e at 0.4 m/s for
  // two grains of the mean diameter; asking for that e must give back G_n = 15.
  const GrainSpec g;
  const double m_eff = 0.5 * g.mass(g.mean_diameter());
  const ContactLaw paper;
  const double e = collide_ode(paper, m_eff, 0.4).restitution;
  const DemMedium m = parse_medium(with(R"("damping_gn": 15)", R"("restitution": {"value": )" + std::to_string(e) +
                                                                   R"(, "at_speed_m_s": 0.4})"),
                                   "t");
  // e is given to 6 digits (std::to_string) and solved to 1e-6: G_n within 1e-3 of 15.
  CHECK(m.law.gn == Approx(15.0).epsilon(1e-3));
  ContactLaw l = paper;
  l.gn = m.law.gn;
  CHECK(collide_ode(l, m_eff, 0.4).restitution == Approx(e).margin(2e-6));
  CHECK_THAT(m.provenance(), Contains("solved for restitution"));
  CHECK(damping_for_restitution(paper, m_eff, 1.0, 0.4) == 0.0);
  CHECK_THROWS_WITH(damping_for_restitution(paper, m_eff, 1.2, 0.4), Contains("(0, 1]"));
}

TEST_CASE("dem medium: malformed files are refused with the key and what was expected", "[dem]") {
  auto refused = [](const std::string& text, const std::string& says) {
    INFO(text);
    CHECK_THROWS_WITH(parse_medium(text, "m.json"), Contains("m.json") && Contains(says));
  };
  refused("{", "not valid JSON");
  refused(with(R"("name": "n", )", ""), "needs 'name' and 'source'");
  refused(with(R"("density_kg_m3": 2470)", R"("density_kg_m3": 2470, "colour": "red")"), "unknown key 'colour'");
  refused(with("[0.003, 0.0034]", "[0.003, 0.0034, 0.004]"), "3 fractions >= 0 summing to 1");
  refused(with(R"("diameters_m": [0.003, 0.0034], "number_fractions": [0.5, 0.5])",
               R"("diameters_m": [0.003, 0.003, 0.004], "number_fractions": [0.2, 0.3, 0.5])"), "strictly ascending");
  refused(with(R"("number_fractions": [0.5, 0.5])", R"("number_fractions": [0.5, 0.5, 0.1])"), "two fractions");
  refused(with("[0.5, 0.5]", "[0.5, 0.6]"), "summing to 1");
  refused(with("2470", "-1"), "density");
  refused(with("2470", R"("heavy")"), "must be a number");
  refused(with(R"("damping_gn": 15)", R"("damping_gn": 15, "restitution": {"value": 0.9, "at_speed_m_s": 0.4})"),
          "either 'damping_gn' or 'restitution'");
  refused(with(R"("damping_gn": 15)", R"("damping_gn": 15, "tangential": "mindlin")"), "not a tangential law");
  refused(with(R"("damping_gn": 15)", R"("damping_gn": 15, "tangential_stiffness_ratio": 0.8)"), "history-spring");
  refused(with(R"("damping_gn": 15)",
               R"("damping_gn": 15, "tangential": "history-spring", "tangential_stiffness_ratio": 3)"),
          "tangential_ratio");
  refused(with(R"("damping_gn": 15)", R"("damping_gn": 15, "slip_speed_m_s": 0)"), "slip_speed");
  refused(with(R"("stiffness_k": 2e6, )", ""), "either 'stiffness_k'");
  refused(with(R"("stiffness_k": 2e6, )", R"("stiffness_k": 2e6, "youngs_modulus_Pa": 1e8, )"), "either 'stiffness_k'");
  refused(with(R"("stiffness_k": 2e6, )", R"("youngs_modulus_Pa": 1e8, )"), "missing 'poisson_ratio'");
  refused(with(R"("stiffness_k": 2e6, )", R"("youngs_modulus_Pa": 1e8, "poisson_ratio": 0.7, )"), "Poisson");
  CHECK_THROWS_WITH(read_medium("/nonexistent/medium.json"), Contains("/nonexistent/medium.json"));
}

namespace {
// Silbert et al. 2001's Hertzian law as the paper writes it, in its reduced units (d = m = g =
// 1, so m_eff = 1/2 for two grains): m_eff delta'' = -sqrt(delta) (k_n delta + m_eff gamma_n
// delta'), k_n = 2e5, gamma_n = 50, clamped at 0 as grft clamps every normal force. Integrated
// here by a fixed-step RK4 of its own (h = 1e-7 tau, about 2e5 steps per contact), the separation
// found by linear interpolation: an integrator independent of grft's GSL reference.
struct ReducedCollision {
  double restitution, duration, max_overlap;  // duration in tau = sqrt(d/g), overlap in d
};
ReducedCollision silbert_reduced_collision(double v) {
  const auto accel = [](double x, double u) {
    if (x <= 0.0) return 0.0;
    const double f = std::sqrt(x) * (2e5 * x + 0.5 * 50.0 * u);  // force on the pair, delta > 0 approaching
    return -std::max(f, 0.0) / 0.5;
  };
  const double h = 1e-7;
  double x = 0.0, u = v, t = 0.0, xmax = 0.0;
  for (int step = 0; step < 100000000; ++step) {
    const double k1x = u, k1u = accel(x, u);
    const double k2x = u + 0.5 * h * k1u, k2u = accel(x + 0.5 * h * k1x, u + 0.5 * h * k1u);
    const double k3x = u + 0.5 * h * k2u, k3u = accel(x + 0.5 * h * k2x, u + 0.5 * h * k2u);
    const double k4x = u + h * k3u, k4u = accel(x + h * k3x, u + h * k3u);
    const double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double un = u + h / 6 * (k1u + 2 * k2u + 2 * k3u + k4u);
    if (xn < 0.0 && t > 0.0) {
      const double s = x / (x - xn);  // the crossing within the step, linearly
      return {-(u + s * (un - u)) / v, t + s * h, xmax};
    }
    x = xn;
    u = un;
    t += h;
    xmax = std::max(xmax, x);
  }
  return {NAN, NAN, NAN};
}
}  // namespace

TEST_CASE("dem medium: the Silbert 2001 preset is Silbert's reduced Hertzian model at d = 3.2 mm", "[dem]") {
  const DemMedium m = read_medium(std::string(GRFT_SOURCE_DIR) + "/data/media/silbert2001_hertz.json");
  const double d = 0.0032, g = 9.81, mass = 2500 * kPi / 6 * d * d * d;
  REQUIRE(m.grains.d_small == d);
  REQUIRE(m.grains.d_large == d);
  REQUIRE(m.grains.density == 2500);
  REQUIRE(m.gravity == g);
  CHECK(m.grains.mass(d) == Approx(mass).epsilon(1e-14));
  // The conversion of the reduced parameters (k_n = 2e5 m g / d, gamma_n = 50 sqrt(g / d)) into
  // grft's Hertz law F_n = (k delta + G_n delta') sqrt(delta): k = k_n / sqrt(d), G_n = (m / 2)
  // gamma_n / sqrt(d); the file holds them to 17 digits (1e-14: the rounding of this arithmetic).
  const double kn = 2e5 * mass * g / d, gamma_n = 50 * std::sqrt(g / d);
  CHECK(m.law.k == Approx(kn / std::sqrt(d)).epsilon(1e-14));
  CHECK(m.law.gn == Approx(0.5 * mass * gamma_n / std::sqrt(d)).epsilon(1e-14));
  // The tangential spring: grft's k_t = ratio (3/2) k sqrt(delta) and g_t = G_n sqrt(delta) are
  // Silbert's (2/7) k_n sqrt(delta / d) and m_eff gamma_t sqrt(delta / d) with gamma_t = gamma_n.
  REQUIRE(m.law.history);
  const double delta = 1e-5;
  CHECK(m.law.tangential_ratio * 1.5 * m.law.k * std::sqrt(delta) ==
        Approx(2.0 / 7.0 * kn * std::sqrt(delta / d)).epsilon(1e-14));
  CHECK(m.law.gn * std::sqrt(delta) == Approx(0.5 * mass * gamma_n * std::sqrt(delta / d)).epsilon(1e-14));
  CHECK(m.law.mu_pp == 0.5);
  CHECK(m.law.mu_pi == 0.5);
  CHECK_THAT(m.source, Contains("Phys. Rev. E 64, 051302"));
  // The whole normal law against Silbert's as written: a head-on collision of two grains at two
  // reduced speeds v / sqrt(g d) (the Hertzian restitution depends on it, so a wrong power of d
  // in either constant shifts it), grft's GSL reference in SI against the reduced RK4 above.
  // kCollisionAgreement: measured 1e-10 in e and in the duration, 3e-8 in the peak overlap (the
  // RK4's steps straddle the peak); 1e-6 bounds them with margin; a wrong power of d
  // moves e by 1e-2 or more.
  constexpr double kCollisionAgreement = 1e-6;
  const double tau = std::sqrt(d / g), vunit = std::sqrt(g * d);
  for (const double v : {0.1, 1.0}) {
    const ReducedCollision r = silbert_reduced_collision(v);
    const CollisionResult o = collide_ode(m.law, 0.5 * mass, v * vunit);
    INFO("reduced speed " << v << ": e " << r.restitution << " vs " << o.restitution << ", t_c " << r.duration
                          << " vs " << o.duration / tau << " tau");
    CHECK(r.restitution > 0.5);
    CHECK(r.restitution < 1.0);
    CHECK(o.restitution == Approx(r.restitution).margin(kCollisionAgreement));
    CHECK(o.duration / tau == Approx(r.duration).epsilon(kCollisionAgreement));
    CHECK(o.max_overlap / d == Approx(r.max_overlap).epsilon(kCollisionAgreement));
  }
}

TEST_CASE("dem medium: the Silbert 2001 Hookean preset is Silbert's reduced Hookean model at d = 3.2 mm", "[dem]") {
  const DemMedium m = read_medium(std::string(GRFT_SOURCE_DIR) + "/data/media/silbert2001_hooke.json");
  const double d = 0.0032, g = 9.81, mass = 2500 * kPi / 6 * d * d * d;
  REQUIRE(m.grains.d_small == d);
  REQUIRE(m.law.hooke);
  REQUIRE(m.law.history);
  // F_n = k_n delta - m_eff gamma_n v_n: k = k_n = 2e5 m g / d (N/m), G_n = (m / 2) gamma_n with
  // gamma_n = 50 sqrt(g / d) (kg/s); k_t = (2/7) k_n, grft's ratio times the linear law's k.
  const double kn = 2e5 * mass * g / d, gamma_n = 50 * std::sqrt(g / d);
  CHECK(m.law.k == Approx(kn).epsilon(1e-14));
  CHECK(m.law.gn == Approx(0.5 * mass * gamma_n).epsilon(1e-14));
  CHECK(m.law.tangential_ratio * m.law.tangent_factor() * m.law.k == Approx(2.0 / 7.0 * kn).epsilon(1e-14));
  CHECK(m.law.mu_pp == 0.5);
  // Its collision: the closed form of the damped linear law (tests/dem/dem_fixtures.hpp), at any
  // speed; Silbert's 0.88 is that law's restitution with an attractive tail, exp(-pi a / w_d).
  for (const double v : {0.1, 1.0}) {
    const CollisionResult o = collide_ode(m.law, 0.5 * mass, v);
    CHECK(o.restitution ==
          Approx(grft::test::hooke_closed_form(m.law.k, m.law.gn, 0.5 * mass, v).restitution).epsilon(1e-8));
  }
  const double a = gamma_n / 2, wd = std::sqrt(2 * kn / mass - a * a);
  CHECK(std::exp(-kPi * a / wd) == Approx(0.88).margin(5e-3));
}

TEST_CASE("dem medium: the normal law is named, and the Hookean one takes no material", "[dem]") {
  const std::string base = R"({"name": "n", "source": "s", "grains": {"diameters_m": [0.003], "density_kg_m3": 2470},
    "contact": {NORMAL"stiffness_k": 2e4, "damping_gn": 0.05, "friction_grain_grain": 0.1, "friction_grain_intruder": 0.27}})";
  auto with = [&](const std::string& normal) {
    std::string t = base;
    t.replace(t.find("NORMAL"), 6, normal);
    return t;
  };
  CHECK_FALSE(parse_medium(with(""), "hertz.json").law.hooke);
  CHECK(parse_medium(with(R"("normal": "hooke", )"), "hooke.json").law.hooke);
  CHECK_THROWS_WITH(parse_medium(with(R"("normal": "linear", )"), "bad.json"),
                    Contains("contact.normal") && Contains("'hertz'") && Contains("'hooke'"));
  std::string material = with(R"("normal": "hooke", )");
  material.replace(material.find(R"("stiffness_k": 2e4)"), 18, R"("youngs_modulus_Pa": 6e10, "poisson_ratio": 0.2)");
  CHECK_THROWS_WITH(parse_medium(material, "material.json"), Contains("youngs_modulus_Pa") && Contains("Hookean"));
}
