// The refusal matrix (tests/front/refusals.json) through the C API: the C door's spelling of
// each case (model_name, the fields, grft_options.underside_weight, grft_evaluator_extrude)
// must get the front layer's words from grft_last_error(). Catch2 calls the C functions.
#include <catch2/catch.hpp>

#include <string>
#include <unistd.h>
#include <vector>

#include "front/refusal_matrix.hpp"
#include "grft/grft_c.h"

using Catch::Contains;

TEST_CASE("the refusal matrix through the C API (issue 37)", "[c][front]") {
  // Shipped tables by name, from a folder that is not the source tree.
  char here[4096];
  REQUIRE(getcwd(here, sizeof here));
  REQUIRE(chdir("/") == 0);
  int n = 0;
  for (const auto& c : grft_test::refusal_cases()) {
    if (!grft_test::door_takes(c, "c")) continue;
    INFO(c.at("name").get<std::string>());
    const std::string want = grft_test::expected_refusal(c, grft::Spelling::keyword);
    const std::string model = c.at("model");
    const auto& o = c.at("options");
    std::string table;
    grft_medium_params m;
    grft_medium_params_default(&m);
    m.model_name = model.c_str();
    if (o.contains("zeta")) m.zeta = o["zeta"];
    if (o.contains("gravity")) m.gravity = o["gravity"];
    if (o.contains("rft_density")) m.rft_density = o["rft_density"];
    if (o.contains("rft_mu")) m.rft_mu = o["rft_mu"];
    if (o.contains("tension")) {
      REQUIRE(o["tension"] == "allowed");
      m.tension = GRFT_TENSION_ALLOWED;
    }
    if (o.contains("table")) {
      table = o["table"];
      m.table_csv = table.c_str();
    }
    if (c.contains("polygon")) {
      std::vector<double> xz;
      for (const auto& p : c["polygon"]) xz.insert(xz.end(), {p[0].get<double>(), p[1].get<double>()});
      CHECK(grft_evaluator_extrude(xz.data(), xz.size() / 2, 0.1, &m) == nullptr);
      CHECK_THAT(std::string(grft_last_error()), Contains(want));
    } else if (o.contains("underside_weight")) {
      grft_evaluator* ev = grft_evaluator_sphere(0.02, 16, &m);
      REQUIRE(ev);
      grft_options opt;
      grft_options_default(&opt);
      opt.underside_weight = o["underside_weight"];
      const double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, p[3] = {0, 0, -0.05}, v[3] = {0.1, 0, 0}, w[3] = {0, 0, 0};
      grft_wrench out;
      CHECK(grft_evaluate_ex(ev, R, p, v, w, &opt, &out) == GRFT_BAD_OPTION);
      CHECK(out.force[0] == 0.0);
      CHECK_THAT(std::string(grft_last_error()), Contains(want));
      grft_evaluator_free(ev);
    } else {
      CHECK(grft_evaluator_sphere(0.02, 16, &m) == nullptr);
      CHECK_THAT(std::string(grft_last_error()), Contains(want));
    }
    ++n;
  }
  REQUIRE(chdir(here) == 0);
  CHECK(n == 14);  // all but the misspelt tension rule, which C's enum cannot spell
}

TEST_CASE("C: model_name gives the command's laws, and the enum the same media (issue 37)", "[c][front]") {
  // The same sphere under the enum's li2013 with tension allowed and under model_name "li2013":
  // the same force, bit for bit; the rule changes it; the wedge by name is the default table.
  const double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, p[3] = {0, 0, -0.03}, v[3] = {0.1, 0, 0}, w[3] = {0, 0, 0};
  const auto force = [&](const grft_medium_params& m) {
    grft_evaluator* ev = grft_evaluator_sphere(0.02, 24, &m);
    REQUIRE(ev);
    grft_wrench out;
    grft_evaluate(ev, R, p, v, w, 0.0, &out);
    grft_evaluator_free(ev);
    return std::vector<double>{out.force[0], out.force[1], out.force[2]};
  };
  grft_medium_params a, b;
  grft_medium_params_default(&a);
  grft_medium_params_default(&b);
  a.model = GRFT_MODEL_LI2013;
  a.tension = GRFT_TENSION_ALLOWED;
  b.model_name = "li2013";
  b.tension = GRFT_TENSION_ALLOWED;
  CHECK(force(a) == force(b));
  b.tension = GRFT_TENSION_CLIPPED;
  CHECK(force(a) != force(b));
  a.model = GRFT_MODEL_TABLE;
  a.tension = GRFT_TENSION_CLIPPED;  // a table has no tension rule: left set, it is refused
  b.model_name = "wedge";
  CHECK(force(a) == force(b));
  // A tension value outside the enum is refused, naming the two it takes.
  a.tension = 7;
  CHECK(grft_evaluator_sphere(0.02, 16, &a) == nullptr);
  CHECK_THAT(std::string(grft_last_error()), Contains("GRFT_TENSION_CLIPPED (0) or GRFT_TENSION_ALLOWED (1)"));
}
