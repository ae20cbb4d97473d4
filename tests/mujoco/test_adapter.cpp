#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <string>

#include "grft/error.hpp"
#include "grft/front/model.hpp"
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
// custom: MJCF <custom> content (the XML-declared grft geoms); name: the file's.
std::string write_scene(const std::string& dir, const std::string& custom = "",
                        const std::string& name = "grft_mujoco_drag") {
  const std::string stl = dir + "/grft_mujoco_rod.stl", xml = dir + "/" + name + ".xml";
  write_stl(primitives::cylinder(D, L, 64), stl);
  write_file_atomic(xml, [&](std::ostream& o) {
    o << "<mujoco model='grft drag'>\n  <option timestep='2e-4'/>\n";
    if (!custom.empty()) o << "  <custom>" << custom << "</custom>\n";
    o << "  <asset><mesh name='rod' file='" << stl << "'/></asset>\n  <worldbody>\n    <body name='intruder' pos='0 0 "
      << -kDepth << "'>\n"
      << "      <joint name='x' type='slide' axis='1 0 0'/>\n"
      << "      <geom name='rod' type='mesh' mesh='rod' density='8000' contype='0' conaffinity='0'/>\n"
      << "    </body>\n  </worldbody>\n  <actuator><velocity name='drive' joint='x' "
         "kv='2000'/></actuator>\n</mujoco>\n";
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
  const Medium3D media[2] = {
      PlateTable3D(WedgeModel().to_table(1.0)),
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
  CHECK_THROWS_WITH(mujoco::Adapter(sim.m, std::vector<mujoco::GeomSpec>{}), Catch::Contains("no geoms"));
  // A model that declares none in its XML, asked for its declared geoms.
  CHECK_THROWS_WITH(mujoco::Adapter(sim.m), Catch::Contains("declares no grft geoms"));
  CHECK_THROWS_AS(mujoco::geom_mesh(sim.m, 99), InputError);
}

namespace {
// A user's own passive callback, installed before grft's: it adds a marker force to the first
// degree of freedom of every model it sees, and counts its calls.
int g_user_calls = 0;
constexpr double kMarker = 0.125;  // N: exact in binary, so sums with it are checked exactly
void user_passive(const mjModel*, mjData* d) {
  ++g_user_calls;
  d->qfrc_passive[0] += kMarker;
}
}  // namespace

TEST_CASE("MuJoCo: two models in one process, a user's callback chained, geoms declared in the XML (issue 37)",
          "[mujoco]") {
  // Model A declares its rod in its XML, with a shipped table by name (the front layer's
  // words); model B has the same rod and no grft geoms. A user's callback was there first.
  Model a(write_scene(GRFT_TEST_TMP, "<text name='grft:rod' data='model=generic:tables/generic_glass_ding2011.csv'/>",
                      "grft_mujoco_a"));
  Model b(write_scene(GRFT_TEST_TMP, "", "grft_mujoco_b"));
  mjcb_passive = user_passive;
  {
    mujoco::Adapter adapter(a.m);
    adapter.install();
    REQUIRE(adapter.state().size() == 1);
    a.d->ctrl[0] = b.d->ctrl[0] = 0.1;
    // The direct call: the same spec through the front layer, on the compiled mesh.
    ModelSpec spec;
    spec.model = "generic:tables/generic_glass_ding2011.csv";
    const Evaluator direct(std::make_shared<const Surface>(mujoco::geom_mesh(a.m, adapter.state()[0].geom)),
                           medium_3d(spec));
    auto ws = direct.make_workspace();
    g_user_calls = 0;
    for (int step = 0; step < 200; ++step) {
      mj_step(a.m, a.d);
      mj_step(b.m, b.d);
      const mujoco::GeomState& s = adapter.state()[0];
      const Wrench3D w = direct.evaluate(s.pose, s.twist, adapter.options(), ws);
      // A: the XML-declared rod gets grft's force, to 1e-12 of a direct call, plus the marker.
      REQUIRE((w.F - s.wrench.F).norm() <= 1e-12 * w.F.norm());
      REQUIRE(a.d->qfrc_passive[0] == Approx(kMarker + w.F.x()).epsilon(1e-12));
      // B: no grft geoms, so only the user's callback acts (before: -9.76 N from A's geom ids).
      REQUIRE(b.d->qfrc_passive[0] == kMarker);
    }
    CHECK(adapter.state()[0].wrench.F.x() < -1.0);  // the rod is dragged, the check is not idle
    CHECK(g_user_calls >= 400);                     // the user's callback ran for both models
    CHECK(mjcb_passive != user_passive);            // grft's trampoline sits in front of it
  }
  // The adapter gone, the user's callback is back in place.
  CHECK(mjcb_passive == user_passive);
  mjcb_passive = nullptr;
}

TEST_CASE("MuJoCo: XML-declared laws are read by the front layer, and refused in its words (issue 37)",
          "[mujoco][errors]") {
  const auto refused = [](const std::string& data) {
    Model sim(write_scene(GRFT_TEST_TMP, "<text name='grft:rod' data='" + data + "'/>", "grft_mujoco_bad"));
    try {
      mujoco::Adapter adapter(sim.m);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  CHECK_THAT(refused("model=li2013 gravity=1.62"),
             Catch::Contains("custom text 'grft:rod': gravity is rft3d's parameter"));
  CHECK_THAT(refused("model=li2013 colour=red"), Catch::Contains("unknown key 'colour'"));
  CHECK_THAT(refused("model=li2013 zeta=lots"), Catch::Contains("zeta=lots is not a number"));
  CHECK_THAT(refused("li2013"), Catch::Contains("'li2013' is not key=value"));
  CHECK_THAT(refused("zeta=3e5"), Catch::Contains("no model="));
  Model other(write_scene(GRFT_TEST_TMP, "<text name='grft:wheel' data='model=li2013'/>", "grft_mujoco_bad2"));
  CHECK_THROWS_WITH(mujoco::Adapter(other.m), Catch::Contains("no geom named 'wheel'"));
  // Li with its tension rule, as the command spells it: the law the adapter holds.
  Model li(write_scene(GRFT_TEST_TMP, "<text name='grft:rod' data='model=li2013 zeta=2e5 tension=allowed'/>",
                       "grft_mujoco_li"));
  const auto specs = mujoco::geoms_from_model(li.m);
  REQUIRE(specs.size() == 1);
  const auto& law = std::get<Li3D>(specs[0].medium).law();
  CHECK(law.zeta() == 2e5);
  CHECK(law.tension() == TensionRule::allowed);
}
