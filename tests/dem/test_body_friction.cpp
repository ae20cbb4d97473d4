// Friction on the intruder's surface under both tangential laws (dem/contact.hpp): a grain that
// does not turn (ContactLaw::grain_rotation off, so it slides or sticks like a block) resting on
// a plate tilted by theta, on a section through the periodic slab and on a mesh box in a walled
// bed. Closed forms:
//   below the friction angle (tan theta < mu_pi) the regularised Coulomb law creeps down the
//   slope at v_reg tan theta / mu_pi (where mu_pi F_n v / v_reg balances m g sin theta); the
//   history spring holds the grain, its spring stretched by m g sin theta / k_t;
//   above it (tan theta > mu_pi) both slide with a = g (sin theta - mu_pi cos theta).
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>

#include "dem_fixtures.hpp"
#include "grft/body/trimesh.hpp"
#include "grft/dem/mesh_intruder.hpp"
#include "grft/dem/world.hpp"
#include "grft/plane/section.hpp"

using namespace grft::dem;

namespace {
const GrainSpec kSpec;
constexpr double kR = 1.7e-3;

// The grain's position along the slope (down it positive) and its speed there, after `time`
// seconds on a plate tilted by theta (its top face's normal (sin theta, cos theta) in x-z).
struct Slope {
  double along = 0, speed = 0, normal_gap = 0;
};

ContactLaw law_of(bool history) {
  ContactLaw law;
  law.history = history;
  law.grain_rotation = false;
  return law;
}

Slope on_section(bool history, double theta, double time) {
  const double m = kSpec.mass(2 * kR), half = 0.5e-3;
  const double rest = std::pow(m * 9.81 * std::cos(theta) / 2e6, 2.0 / 3.0);
  auto plate = std::make_unique<Intruder>(grft::CrossSection::plate(0.08, 2 * half, 0.0));
  plate->position = {0.05, 0.01};
  plate->angle = theta;
  const Eigen::Vector2d up = plate->to_world_dir({0.0, 1.0}), down = plate->to_world_dir({1.0, 0.0});
  const Eigen::Vector2d p0 = plate->position + (half + kR - rest) * up;
  Grains g;
  g.add(p0.x(), 0.006, p0.y(), kR, m);
  World w = grft::test::world_of(std::move(g), law_of(history));
  w.set_intruder(std::move(plate));
  w.step(std::lround(time / w.dt()));
  const Eigen::Vector2d p(w.grains().x[0], w.grains().z[0]), v(w.grains().vx[0], w.grains().vz[0]);
  return {(p - p0).dot(down), v.dot(down), (p - p0).dot(up)};
}

Slope on_mesh(bool history, double theta, double time) {
  const double m = kSpec.mass(2 * kR), half = 0.5e-3;
  const double rest = std::pow(m * 9.81 * std::cos(theta) / 2e6, 2.0 / 3.0);
  auto box = std::make_unique<MeshIntruder>(grft::primitives::box(0.08, 0.016, 2 * half, 0.01), "slab");
  box->position = {0.05, 0.01, 0.01};
  const double c = std::cos(theta), s = std::sin(theta);
  box->rotation << c, 0, s, 0, 1, 0, -s, 0, c;  // about y: the top's normal (sin theta, 0, cos theta)
  const Eigen::Vector3d up = box->rotation.col(2), down = box->rotation.col(0);
  const Eigen::Vector3d p0 = box->position + (half + kR - rest) * up;
  Grains g;
  g.add(p0.x(), p0.y(), p0.z(), kR, m);
  World w = grft::test::world_of(std::move(g), law_of(history), Numerics{}, Box{0.1, 0.02, false});
  w.set_mesh_intruder(std::move(box));
  w.step(std::lround(time / w.dt()));
  const Eigen::Vector3d p(w.grains().x[0], w.grains().y[0], w.grains().z[0]);
  const Eigen::Vector3d v(w.grains().vx[0], w.grains().vy[0], w.grains().vz[0]);
  return {(p - p0).dot(down), v.dot(down), (p - p0).dot(up)};
}
}  // namespace

TEST_CASE("dem intruder friction: below the friction angle the history spring holds, the regularised law creeps",
          "[dem]") {
  // tan theta = mu_pi / 2. The regularised creep speed v_reg tan theta / mu_pi = 2.5 mm/s, to 2%
  // (the normal load's brief settling at the start). The history spring's stretch m g sin theta
  // / k_t is 4e-8 m here (k_t = (3/2) (6/7) k sqrt(delta), about 1.6e3 N/m): the grain must stay
  // within 1e-6 m of its start along the slope after 0.1 s, where the regularised law has
  // crept 2.5e-4 m, and at rest to 1e-4 m/s.
  const ContactLaw law;
  const double theta = std::atan(0.5 * law.mu_pi), creep = law.slip_speed * std::tan(theta) / law.mu_pi;
  for (const bool mesh : {false, true}) {
    INFO((mesh ? "mesh box" : "plate section"));
    const Slope reg = mesh ? on_mesh(false, theta, 0.1) : on_section(false, theta, 0.1);
    const Slope his = mesh ? on_mesh(true, theta, 0.1) : on_section(true, theta, 0.1);
    INFO("regularised: " << reg.along << " m, " << reg.speed << " m/s; history: " << his.along << " m, " << his.speed
                         << " m/s");
    CHECK(reg.speed == Approx(creep).epsilon(0.02));
    CHECK(reg.along > 0.9 * creep * 0.1);
    CHECK(std::abs(his.along) < 1e-6);
    CHECK(std::abs(his.speed) < 1e-4);
    CHECK(std::abs(his.normal_gap) < 1e-6);  // still resting on the face
  }
}

TEST_CASE("dem intruder friction: above the friction angle both laws slide at g (sin theta - mu cos theta)", "[dem]") {
  // tan theta = 2 mu_pi. The history spring reaches its cap mu_pi F_n within a slip of about
  // 1e-7 m, so v = a t to that. The regularised law's friction is mu_pi F_n v / v_reg until the slip
  // reaches v_reg (v' = A - B v, A = g sin theta, B = mu_pi g cos theta / v_reg, which takes
  // t1 = ln 2 / B): the friction impulse it misses is mu_pi g cos theta (1/B - t1) per unit
  // mass, so v = a t + v_reg (1 - ln 2) once t >> t1 (0.7 ms), and the position gains that
  // times t (less a part of v_reg t1, 4e-9 m). Tolerances 0.4% in speed and 0.5% in position:
  // the start's settling of the normal load, and the spring's own build-up (it reaches the cap
  // after some 0.2 ms of slip, missing about mu_pi g cos theta x 0.1 ms = 2e-4 m/s, 0.2%).
  const ContactLaw law;
  const double theta = std::atan(2.0 * law.mu_pi), t = 0.05;
  const double a = 9.81 * (std::sin(theta) - law.mu_pi * std::cos(theta));
  const double lag = law.slip_speed * (1.0 - std::log(2.0));
  for (const bool mesh : {false, true})
    for (const bool history : {false, true}) {
      INFO((mesh ? "mesh box" : "plate section") << (history ? ", history spring" : ", regularised"));
      const Slope s = mesh ? on_mesh(history, theta, t) : on_section(history, theta, t);
      const double extra = history ? 0.0 : lag;
      CHECK(s.speed == Approx(a * t + extra).epsilon(0.004));
      CHECK(s.along == Approx(0.5 * a * t * t + extra * t).epsilon(0.005));
    }
}
