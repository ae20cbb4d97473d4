#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <string>

#include "grft/error.hpp"
#include "grft/io.hpp"
#include "grft/mujoco/adapter.hpp"
#include "grft/media/wedge_model.hpp"

using namespace grft;
using Eigen::Vector3d;

namespace {
const double D = 0.0254, L = 0.1, kDepth = 0.04;

// A rod (grft's cylinder primitive, axis along y) on a slide joint along x, driven by a
// velocity servo at 0.1 m/s, centre 4 cm under the surface; no contacts, no gravity effect
// (the joint holds the depth). MuJoCo re-centres and re-orients the mesh: its principal axes
// are not the primitive's, so the geom frame is turned against the body frame.
std::string write_scene(const std::string& dir) {
  const std::string stl = dir + "/grft_mujoco_rod.stl", xml = dir + "/grft_mujoco_drag.xml";
  write_stl(primitives::cylinder(D, L, 64), stl);
  write_file_atomic(xml, [&](std::ostream& o) {
    o << "<mujoco model='grft drag'>\n  <option timestep='2e-4'/>\n  <asset><mesh name='rod' file='" << stl
      << "'/></asset>\n  <worldbody>\n    <body name='intruder' pos='0 0 " << -kDepth << "'>\n"
      << "      <joint name='x' type='slide' axis='1 0 0'/>\n"
      << "      <geom name='rod' type='mesh' mesh='rod' density='8000' contype='0' conaffinity='0'/>\n"
      << "    </body>\n  </worldbody>\n  <actuator><velocity name='drive' joint='x' kv='2000'/></actuator>\n</mujoco>\n";
  });
  return xml;
}

struct Model {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  explicit Model(const std::string& xml) {
    char err[1000] = "";
    m = mj_loadXML(xml.c_str(), nullptr, err, sizeof err);
    if (!m) FAIL("MuJoCo could not load the scene: " << err);
    d = mj_makeData(m);
  }
  ~Model() {
    mj_deleteData(d);
    mj_deleteModel(m);
  }
};
}  // namespace

TEST_CASE("MuJoCo: the applied wrench is grft's on the same state, and the steady drag is grft's", "[mujoco]") {
  // The paper's plate table, and the shipped DEM generic table (any direction of motion).
  const Medium3D media[2] = {PlateTable3D(WedgeModel().to_table(1.0)),
                             Generic3D(GenericTable::read_csv(GRFT_SOURCE_DIR "/data/tables/generic_glass_ding2011.csv"))};
  for (const Medium3D& medium : media) {
    INFO("law " << medium.index());
    Model sim(write_scene(GRFT_TEST_TMP));
    mujoco::Adapter adapter(sim.m, {{"rod", medium}});
    adapter.install();
    sim.d->ctrl[0] = 0.1;
    const Evaluator direct(std::make_shared<const Surface>(mujoco::geom_mesh(sim.m, adapter.state()[0].geom)), medium);
    auto ws = direct.make_workspace();
    for (int step = 0; step < 400; ++step) {
      mj_step(sim.m, sim.d);
      const mujoco::GeomState& s = adapter.state()[0];
      // 1. The adapter's wrench is a direct grft call on the state it read (same mesh, same law).
      const Wrench3D w = direct.evaluate(s.pose, s.twist, adapter.options(), ws);
      REQUIRE((w.F - s.wrench.F).norm() <= 1e-12 * s.wrench.F.norm() + 1e-15);
      REQUIRE((w.M - s.wrench.M).norm() <= 1e-12 * s.wrench.M.norm() + 1e-15);
      // 2. It reached the dynamics: the slide joint's passive force is its x component.
      REQUIRE(sim.d->qfrc_passive[0] == Approx(s.wrench.F.x()).epsilon(1e-12));
    }
    const mujoco::GeomState& s = adapter.state()[0];
    // 3. The state MuJoCo reported is the rod's: geom origin at the body's (the mesh is centred),
    //    moving at the servo's steady speed 0.1 + F_x / kv.
    CHECK(std::abs(s.pose.p_WB.z() + kDepth) < 1e-9);
    // 4. Against grft's own primitive in its own frame at the same place and velocity (not
    //    through MuJoCo's mesh): equal up to MuJoCo's float32 vertices (1e-5 relative) - the
    //    re-centring and re-orientation are accounted for. The caps do not lead (both laws are
    //    strict), so this is also the 2D engine's rod force times L.
    const Evaluator own(std::make_shared<const Surface>(primitives::cylinder(D, L, 64)), medium);
    auto ws2 = own.make_workspace();
    Pose X;
    X.p_WB = s.pose.p_WB;
    Twist V;
    V.v_WB = s.twist.v_WB;
    const Wrench3D ref = own.evaluate(X, V, {}, ws2);
    CHECK((s.wrench.F - ref.F).norm() < 1e-5 * ref.F.norm());
    CHECK(std::abs(s.wrench.M.y() - ref.M.y()) < 1e-5 * ref.F.norm() * D);
    // 5. Steady drag: the servo holds the speed, so its force balances grft's drag (the rod's
    //    acceleration is zero to 1e-6 of the force after 400 steps = 80 servo time constants).
    CHECK(s.twist.v_WB.x() == Approx(0.1 + ref.F.x() / 2000).epsilon(1e-4));
    CHECK(sim.d->actuator_force[0] == Approx(-ref.F.x()).epsilon(1e-4));
    mujoco::Adapter::uninstall();
  }
}

TEST_CASE("MuJoCo: bad geoms are refused with their name", "[mujoco][errors]") {
  Model sim(write_scene(GRFT_TEST_TMP));
  CHECK_THROWS_WITH(mujoco::Adapter(sim.m, {{"nope", Rft3D()}}), Catch::Contains("no geom named 'nope'"));
  CHECK_THROWS_WITH(mujoco::Adapter(sim.m, {}), Catch::Contains("no geoms"));
  CHECK_THROWS_AS(mujoco::geom_mesh(sim.m, 99), InputError);
}
