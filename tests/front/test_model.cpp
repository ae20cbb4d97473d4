#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>

#include "grft/error.hpp"
#include "grft/front/model.hpp"
#include "grft/body/evaluator.hpp"
#include "grft/body/trimesh.hpp"
#include "grft/plane/integrate2d.hpp"
#include "grft/plane/section.hpp"
#include "grft/media/wedge_model.hpp"
#include "refusal_matrix.hpp"

using namespace grft;
using Catch::Contains;

namespace {

// A case's law and options as the library's spec (the keyword spelling).
ModelSpec spec_of(const nlohmann::json& c) {
  ModelSpec s;
  s.spelling = Spelling::keyword;
  s.model = c.at("model");
  const auto& o = c.at("options");
  const auto num = [&](const char* k) {
    return o.contains(k) ? std::optional<double>(o[k].get<double>()) : std::nullopt;
  };
  s.zeta = num("zeta");
  s.gravity = num("gravity");
  s.finite_body_scale = num("finite_body_scale");
  s.rft_density = num("rft_density");
  s.rft_mu = num("rft_mu");
  s.rft_mu_surface = num("rft_mu_surface");
  if (o.contains("tension")) s.tension = o["tension"].get<std::string>();
  if (o.contains("table")) s.table = o["table"].get<std::string>();
  return s;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST_CASE("front: the refusal matrix through the library door (issue 37)", "[front]") {
  int n = 0;
  for (const auto& c : grft_test::refusal_cases()) {
    if (!grft_test::door_takes(c, "library")) continue;
    INFO(c.at("name").get<std::string>());
    const ModelSpec s = spec_of(c);
    const std::string want = grft_test::expected_refusal(c, Spelling::keyword);
    const auto& o = c.at("options");
    std::string got;
    if (c.contains("polygon")) {
      std::vector<Eigen::Vector2d> v;
      for (const auto& p : c["polygon"]) v.emplace_back(p[0].get<double>(), p[1].get<double>());
      got = message_of([&] { CrossSection::polygon(v); });
    } else if (o.contains("lead_ramp")) {
      got = message_of([&] { checked_lead_ramp(o["lead_ramp"].get<double>(), Spelling::keyword); });
    } else if (o.contains("underside_weight")) {
      got = message_of([&] { checked_underside_weight(o["underside_weight"].get<double>(), Spelling::keyword); });
    } else {
      // The same refusal from the 3D and the 2D builders (rft3d, a 3D law, only in 3D).
      got = message_of([&] { medium_3d(s); });
      if (s.model != "rft3d" && !c.value("three_d_only", false))
        CHECK_THAT(message_of([&] { medium_2d(s); }), Contains(want));
    }
    CHECK_THAT(got, Contains(want));
    ++n;
  }
  CHECK(n == 18);
}

TEST_CASE("front: each name builds the law it names, with the law's own defaults (issue 37)", "[front]") {
  const std::string plate = std::string(GRFT_SOURCE_DIR) + "/data/tables/dem_glass_ding2011.csv";
  const std::string generic = std::string(GRFT_SOURCE_DIR) + "/data/tables/generic_glass_ding2011.csv";
  ModelSpec s;
  // wedge and table without a file: the paper's wedge model, bit for bit.
  const PlateTable w = WedgeModel(WedgeParameters::ding2011()).to_table(1.0);
  for (const char* m : {"wedge", "table"}) {
    s.model = m;
    const auto t = std::get<PlateTable>(medium_2d(s));
    CHECK(t.sigma(0.7) == w.sigma(0.7));
    CHECK(std::get<PlateTable3D>(medium_3d(s)).table().tau(1.1) == w.tau(1.1));
  }
  // A plate table named as a model, as a table of "table", and by its shipped name: the same.
  s.model = plate;
  const double sig = std::get<PlateTable>(medium_2d(s)).sigma(0.3);
  CHECK(sig == PlateTable::read_csv(plate).sigma(0.3));
  s.model = "table";
  s.table = "tables/dem_glass_ding2011.csv";
  CHECK(std::get<PlateTable>(medium_2d(s)).sigma(0.3) == sig);
  s.table.clear();
  s.model = "tables/dem_glass_ding2011.csv";
  CHECK(std::get<PlateTable>(medium_2d(s)).sigma(0.3) == sig);
  // A generic table sniffed by its header, and named with its columns.
  s.model = generic;
  CHECK(parse_model_name(s.model).kind == LawKind::generic);
  CHECK(std::holds_alternative<GenericTable>(medium_2d(s)));
  s.model = "generic-leading:" + generic;
  CHECK(std::get<GenericTable>(medium_2d(s)).metadata().get("columns_read") == "leading");
  // A generic model with the table option: that file, with the model's columns (every front end
  // spells generic + a table file so: Python's table=PATH, C's GRFT_MODEL_GENERIC + table_csv).
  for (const char* m : {"generic", "generic-leading"}) {
    ModelSpec named, split;
    named.model = std::string(m) + ":" + generic;
    split.model = m;
    split.table = generic;
    const auto a = std::get<GenericTable>(medium_2d(named)), b = std::get<GenericTable>(medium_2d(split));
    CHECK(a.alpha(0.3, -0.4) == b.alpha(0.3, -0.4));
    CHECK(a.metadata().get("columns_read") == b.metadata().get("columns_read"));
  }
  {
    ModelSpec g;
    g.model = "generic";
    CHECK_THROWS_WITH(medium_3d(g), Contains("needs its table"));
    g.table = generic;
    g.plate = PlateTable::read_csv(plate);
    CHECK_THROWS_WITH(medium_3d(g), Contains("not a plate table object"));
  }
  // Li and 3D-RFT with nothing given: their published defaults.
  s.model = "li2013";
  const auto li = std::get<Li2013>(medium_2d(s));
  CHECK(li.zeta() == Li2013::kZetaGlassBeads);
  CHECK(li.tension() == TensionRule::clipped);
  s.tension = "allowed";
  CHECK(std::get<Li3D>(medium_3d(s)).law().tension() == TensionRule::allowed);
  s.tension.reset();
  s.model = "rft3d";
  const Rft3D::Parameters d;
  CHECK(std::get<Rft3D>(medium_3d(s)).xi_n() == Rft3D(d).xi_n());
  s.gravity = 1.62;  // the Moon: xi_n scales with g
  CHECK(std::get<Rft3D>(medium_3d(s)).xi_n() == Approx(Rft3D(d).xi_n() * 1.62 / 9.81).epsilon(1e-14));
  // The report names the law and echoes each parameter.
  const ModelReport r = model_report(s, medium_3d(s));
  bool has_g = false, named = false;
  for (const auto& [k, v] : r) {
    if (k == "gravity") has_g = std::get<double>(v) == 1.62;
    if (k == "law") named = std::get<std::string>(v) == "3D-RFT (Agarwal 2023)";
  }
  CHECK(has_g);
  CHECK(named);
}

TEST_CASE("front: shipped data is found by name, first in $GRFT_DATA_DIR (issue 37)", "[front]") {
  const std::string name = "tables/dem_glass_ding2011.csv";
  // From the source tree (this test's build is not installed): a path that opens.
  const std::string found = find_data_file(name);
  CHECK(found != name);
  CHECK(std::ifstream(found).good());
  // A path that exists is taken as given; an absolute path that does not is left alone.
  CHECK(find_data_file(found) == found);
  CHECK(find_data_file("/nonexistent/x.csv") == "/nonexistent/x.csv");
  // $GRFT_DATA_DIR comes first: a folder holding a table of that name wins over the shipped one.
  const std::string dir = std::string(GRFT_TEST_TMP) + "/front_data";
  REQUIRE(std::system(("mkdir -p '" + dir + "/tables'").c_str()) == 0);
  { std::ofstream(dir + "/" + name) << "# mine\n"; }
  REQUIRE(::setenv("GRFT_DATA_DIR", dir.c_str(), 1) == 0);
  CHECK(find_data_file(name) == dir + "/" + name);
  CHECK(data_search_path().front() == dir);
  ::unsetenv("GRFT_DATA_DIR");
  CHECK(find_data_file(name) == found);
}

TEST_CASE("front: a finite-body scale multiplies every slab law's 3D force, and only in 3D (issue 35)", "[front]") {
  // A sphere dragged obliquely under each law: the scaled medium's force is s times the
  // unscaled one (the interpolants are homogeneous in their data: to rounding, 1e-12; the
  // generic table's resampled cells and the speed fractions are floats, rounded apart in the
  // two media: 2^-24 relative per stored value, a few of them per element; measured 2.8e-9,
  // bound 1e-7).
  const auto surf = std::make_shared<const Surface>(primitives::sphere(0.02, 32, 17));
  Pose X;
  X.p_WB = Eigen::Vector3d(0, 0, -0.04);
  Twist V;
  V.v_WB = Eigen::Vector3d(0.1, 0.0, -0.03);
  Twist H;
  H.v_WB = Eigen::Vector3d(0.1, 0.0, 0.0);  // the plate table holds horizontal motion only
  const double s = 1.7;
  for (const char* model : {"li2013", "generic:tables/generic_glass_ding2011.csv", "tables/dem_glass_ding2011.csv",
                            "wedge"}) {
    INFO(model);
    ModelSpec a;
    a.model = model;
    ModelSpec b = a;
    b.finite_body_scale = s;
    const Evaluator ea(surf, medium_3d(a)), eb(surf, medium_3d(b));
    auto wa = ea.make_workspace(), wb = eb.make_workspace();
    const Twist& T = std::string(model) == "li2013" || std::string(model).rfind("generic", 0) == 0 ? V : H;
    const Wrench3D fa = ea.evaluate(X, T, {}, wa), fb = eb.evaluate(X, T, {}, wb);
    CHECK(fa.F.norm() > 0.1);
    const double tol = std::string(model).rfind("generic", 0) == 0 ? 1e-7 : 1e-12;
    CHECK((fb.F - s * fa.F).norm() <= tol * fb.F.norm());
    CHECK((fb.M - s * fa.M).norm() <= tol * fb.F.norm() * 0.02);
    // The report says so; the 2D engine refuses it (its body is the slab itself).
    bool reported = false;
    for (const auto& [k, v] : model_report(b, medium_3d(b)))
      if (k == "finite_body_scale") reported = std::get<double>(v) == s;
    CHECK(reported);
    CHECK_THROWS_WITH(medium_2d(b), Contains("is a 3D correction of the slab's laws"));
  }
  ModelSpec bad;
  bad.model = "li2013";
  for (const double f : {0.0, -1.0, 10.5, std::nan("")}) {
    bad.finite_body_scale = f;
    CHECK_THROWS_WITH(medium_3d(bad), Contains("--finite-body-scale must be in (0, 10]"));
  }
}
