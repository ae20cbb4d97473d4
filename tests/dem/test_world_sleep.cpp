// Sleeping grains (dem/world.hpp, SleepRule): the forces with sleeping grains equal the full
// computation, a sleeping bed under gravity stays put, a grain hit by a falling one wakes, and
// the rule's limits are refused with a reason.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>

#include "dem_fixtures.hpp"
#include "grft/dem/world.hpp"
#include "grft/plane/section.hpp"

using namespace grft::dem;

namespace {
// The small settled bed's grains in a world of its own, with the rule.
World sleepy(const SleepRule& rule, Grains g, int threads = 1) {
  const World& bed = *grft::test::small_bed().world;
  Numerics num = bed.numerics();
  num.threads = threads;
  World w(bed.box(), bed.spec(), bed.law(), num, std::move(g));
  w.set_gravity(bed.gravity());
  w.set_sleep(rule);
  return w;
}

double top_of(const Grains& g) {
  double z = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) z = std::max(z, g.z[i] + g.r[i]);
  return z;
}
}  // namespace

TEST_CASE("dem sleep: the forces with sleeping and woken grains equal the full computation", "[dem]") {
  // A grain dropped onto the small bed while the bed sleeps, with a low wake threshold: at the
  // impact grains wake between builds (their pairs with sleeping grains then run as extra
  // pairs), the others sleep with their frozen pairs out of the list. The forces of that state
  // must equal those of a world without sleeping holding the same grains (sleeping ones at
  // rest): the frozen forces are the pairs' elastic forces at rest, kept from the build.
  // Tolerance: the same pair forces summed in another order (frozen sums, extra pairs, the
  // vector loop), rounding of a few ulps of the largest contact force per term: 1e-11 of the
  // largest force on any grain.
  SleepRule rule;
  rule.speed = 0.02;
  rule.force = 3.0;
  rule.check_steps = 5000;  // long: the wakes of the impact stay extra pairs until the next build
  Grains g = grft::test::small_bed().world->grains();
  const double top = top_of(g), r = 1.6e-3;
  g.add(6 * kPD, 1.8 * kPD, top + 0.015, r, GrainSpec{}.mass(2 * r));
  for (int threads : {1, 2}) {
    World w = sleepy(rule, g, threads);
    w.step(16200);  // the grain lands after about 15,800 steps
    const std::size_t n = w.grains().size(), asleep = w.asleep_count();
    INFO("threads " << threads << ": " << asleep << " of " << n << " grains asleep, " << w.wakes() << " wakes");
    REQUIRE(asleep > n / 2);  // not vacuous: many sleep, some are awake, grains woke
    REQUIRE(asleep < n);
    REQUIRE(w.wakes() > 0);
    const auto got = w.forces_now(false);
    World ref(w.box(), w.spec(), w.law(), w.numerics(), w.grains());
    ref.set_gravity(w.gravity());
    const auto want = ref.forces_now(false);
    std::map<std::int32_t, std::size_t> at;
    for (std::size_t i = 0; i < n; ++i) at[ref.grains().id[i]] = i;
    double scale = 0.0, worst = 0.0;
    for (const auto& c : want)
      for (double v : c) scale = std::max(scale, std::abs(v));
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t k = at.at(w.grains().id[i]);
      for (int c = 0; c < 6; ++c) worst = std::max(worst, std::abs(got[c][i] - want[c][k]));
    }
    INFO("largest difference " << worst << " of largest force " << scale);
    CHECK(worst <= 1e-11 * scale);
    // The contact list sees the frozen pairs too.
    CHECK(w.contact_pairs_by_id() == ref.contact_pairs_by_id());
  }
}

TEST_CASE("dem sleep: a sleeping bed under gravity stays put", "[dem]") {
  // The settled small bed (rms speed below 1 cm/s) with a threshold above its grains' speeds:
  // after the quiet time the grains sleep, but for a few at the surface, which the paper's law
  // (no friction at rest) lets roll on; from then on the sleeping grains do not move at all,
  // hardly any wakes (each one may move), and nothing collapses. Measured: 584 of 607 asleep,
  // 4 wake-ups in the second phase, 581 asleep throughout, the largest move 0.6 mm (a surface
  // grain); the bounds (95%, 2%, 0.5 PD) leave room for another bed's surface.
  SleepRule rule;
  rule.speed = 0.02;
  rule.time = 0.002;  // the rule makes it 2 speed / g = 4.1 ms
  rule.check_steps = 50;
  World w = sleepy(rule, grft::test::small_bed().world->grains());
  w.step(3000);  // 10 ms
  const std::size_t n = w.grains().size();
  CHECK(w.asleep_count() >= n - n / 20);
  const Grains before = w.grains();
  std::map<std::int32_t, bool> slept;
  for (std::size_t i = 0; i < n; ++i) slept[before.id[i]] = w.asleep(i);
  const long wakes = w.wakes();
  w.step(3000);
  CHECK(w.wakes() - wakes <= static_cast<long>(n / 50));
  std::map<std::int32_t, std::size_t> at;
  for (std::size_t i = 0; i < n; ++i) at[w.grains().id[i]] = i;
  double moved = 0.0;
  std::size_t kept = 0, kept_moved = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = at.at(before.id[i]);
    const Grains& g = w.grains();
    double dy = g.y[k] - before.y[i];
    dy -= w.box().ly * std::round(dy / w.box().ly);  // across the periodic seam
    const double d = std::hypot(g.x[k] - before.x[i], dy, g.z[k] - before.z[i]);
    moved = std::max(moved, d);
    if (slept[before.id[i]] && w.asleep(k)) {
      kept_moved += d > 0.0;  // only a grain woken and asleep again in between may have moved
      ++kept;
    }
  }
  CHECK(kept >= n - n / 20);
  CHECK(kept_moved <= static_cast<std::size_t>(w.wakes() - wakes));
  CHECK(moved < 0.5 * kPD);
}

TEST_CASE("dem sleep: a grain hit by a falling one wakes, and the falling one lands on the bed", "[dem]") {
  // One grain dropped from 1.5 cm above the sleeping small bed: the bed sleeps while it falls;
  // at the impact the struck grains wake (their net force changes by many weights) and the
  // dropped grain comes to rest on the surface, not inside it.
  SleepRule rule;
  rule.speed = 0.02;
  rule.time = 0.002;  // the rule makes it 2 speed / g = 4.1 ms
  rule.check_steps = 50;
  rule.margin = 0.0;
  Grains g = grft::test::small_bed().world->grains();
  const double top = top_of(g), r = 1.6e-3;
  const double x = 6 * kPD, y = 1.8 * kPD;
  g.add(x, y, top + 0.015, r, GrainSpec{}.mass(2 * r));
  const std::int32_t dropped = g.id.back();
  World w = sleepy(rule, g);
  auto index_of = [&](std::int32_t id) {
    const auto& ids = w.grains().id;
    return static_cast<std::size_t>(std::find(ids.begin(), ids.end(), id) - ids.begin());
  };
  w.step(12000);  // 42 ms: the bed is asleep, the grain still falling (it lands after 55 ms)
  const std::size_t n = w.grains().size();
  REQUIRE(w.asleep_count() >= n - n / 50);
  REQUIRE(!w.asleep(index_of(dropped)));
  const long wakes = w.wakes();
  const Grains before = w.grains();
  w.step(8000);  // lands and settles
  const Grains& after = w.grains();
  CHECK(w.wakes() > wakes);
  // The struck grains moved: the largest displacement of a bed grain near the impact.
  double moved = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (before.id[i] == dropped) continue;
    const std::size_t k = index_of(before.id[i]);
    if (std::hypot(before.x[i] - x, before.z[i] - top) > 3 * kPD) continue;
    double dy = after.y[k] - before.y[i];
    dy -= w.box().ly * std::round(dy / w.box().ly);  // across the periodic seam
    moved = std::max(moved, std::hypot(after.x[k] - before.x[i], dy, after.z[k] - before.z[i]));
  }
  CHECK(moved > 1e-7);
  const std::size_t d = index_of(dropped);
  INFO("dropped grain at z = " << after.z[d] << ", surface " << top);
  CHECK(after.z[d] > top - 2 * r);  // on the bed, not through it
  CHECK(std::abs(after.vz[d]) < 0.05);
}

TEST_CASE("dem sleep: a bad rule or the history law is refused with the reason", "[dem]") {
  World w = sleepy(SleepRule{}, grft::test::small_bed().world->grains());
  SleepRule bad;
  bad.speed = -1.0;
  CHECK_THROWS_WITH(w.set_sleep(bad), Catch::Contains("sleep speed"));
  bad.speed = 0.01;
  bad.force = 0.0;
  CHECK_THROWS_WITH(w.set_sleep(bad), Catch::Contains("sleep force"));
  bad.force = 30.0;
  bad.time = -1.0;
  CHECK_THROWS_WITH(w.set_sleep(bad), Catch::Contains("sleep time"));
  bad.time = 0.01;
  bad.margin = std::nan("");
  CHECK_THROWS_WITH(w.set_sleep(bad), Catch::Contains("sleep margin"));
  bad.margin = 20.0;
  bad.check_steps = 0;
  CHECK_THROWS_WITH(w.set_sleep(bad), Catch::Contains("check_steps"));
  bad.check_steps = 1000;
  CHECK_NOTHROW(w.set_sleep(bad));
  const World& bed = *grft::test::small_bed().world;
  ContactLaw history = bed.law();
  history.history = true;
  World h(bed.box(), bed.spec(), history, bed.numerics(), bed.grains());
  SleepRule on;
  on.speed = 0.01;
  CHECK_THROWS_WITH(h.set_sleep(on), Catch::Contains("history"));
  CHECK_NOTHROW(h.set_sleep(SleepRule{}));  // off is fine
}
