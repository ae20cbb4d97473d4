// The refusal matrix (tests/front/refusals.json) through the C API: the C door's spelling of
// each case (model_name, the fields, grft_options.underside_weight, grft_evaluator_extrude)
// must get the front layer's words from grft_last_error(). Catch2 calls the C functions.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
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
    const std::string want = grft_test::expected_refusal(c, grft::Spelling::c_field);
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
    if (o.contains("finite_body_scale")) m.finite_body_scale = o["finite_body_scale"];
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
    } else if (o.contains("underside_weight") || o.contains("lead_ramp")) {
      grft_evaluator* ev = grft_evaluator_sphere(0.02, 16, &m);
      REQUIRE(ev);
      grft_options opt;
      grft_options_default(&opt);
      if (o.contains("underside_weight")) opt.underside_weight = o["underside_weight"];
      if (o.contains("lead_ramp")) opt.lead_ramp = o["lead_ramp"];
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
  CHECK(n == 17);  // all but the misspelt tension rule, which C's enum cannot spell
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

TEST_CASE("C: the rotation Jacobian turns the body about its own origin, as grft_c.h says (issue 37)", "[c][front]") {
  // grft_jacobian's d_rotation against central differences of grft_evaluate with R -> exp([t]x) R
  // and p held fixed (the documented reading), and not with p turned too (a rotation about the
  // world origin, which the header once said): the body sits 4 cm deep, so the two differ.
  grft_medium_params m;
  grft_medium_params_default(&m);
  m.model = GRFT_MODEL_LI2013;
  grft_evaluator* ev = grft_evaluator_box(0.03, 0.02, 0.01, 0.0025, &m);
  REQUIRE(ev);
  const double p[3] = {0.01, 0.0, -0.04}, v[3] = {0.1, 0.02, -0.03}, w[3] = {0.0, 0.0, 0.0};
  // R0: turned about all three axes (Rz(0.3) Ry(0.2) Rx(0.25)), so that no face's normal lies
  // in a coordinate plane, where the laws' angles change branch (the law is smooth here).
  const double cx = std::cos(0.25), sx = std::sin(0.25), cy = std::cos(0.2), sy = std::sin(0.2),
               cz = std::cos(0.3), sz = std::sin(0.3);
  const double R0[9] = {cz * cy, cz * sy * sx - sz * cx, cz * sy * cx + sz * sx,
                        sz * cy, sz * sy * sx + cz * cx, sz * sy * cx - cz * sx,
                        -sy,     cy * sx,                cy * cx};
  double value[6], drot[18];
  REQUIRE(grft_jacobian(ev, R0, p, v, w, nullptr, value, nullptr, drot, nullptr, nullptr) == 0);
  const auto rotated = [&](int axis, double t, double* R, double* q, bool move_origin) {
    // exp([t e_axis]x) by Rodrigues, applied on the left.
    double K[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0}, E[9];
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    K[3 * b + a] = 1, K[3 * a + b] = -1;  // [e]x
    for (int i = 0; i < 9; ++i) {
      double k2 = 0;
      for (int j = 0; j < 3; ++j) k2 += K[3 * (i / 3) + j] * K[3 * j + (i % 3)];
      E[i] = (i % 4 == 0 ? 1.0 : 0.0) + std::sin(t) * K[i] + (1 - std::cos(t)) * k2;
    }
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        R[3 * i + j] = 0;
        for (int k = 0; k < 3; ++k) R[3 * i + j] += E[3 * i + k] * R0[3 * k + j];
      }
    for (int i = 0; i < 3; ++i) {
      q[i] = p[i];
      if (move_origin) {
        q[i] = 0;
        for (int k = 0; k < 3; ++k) q[i] += E[3 * i + k] * p[k];
      }
    }
  };
  // h: the central difference's truncation (h^2/6 times the third derivative) and rounding
  // (1e-16 |F| / h) are below 1e-6 of the block (h = 1e-5 and 1e-6 agree to 1e-9). kFdRel: the
  // agreement asked, relative to the block's largest entry. The Jacobian differentiates the exact
  // laws (its own central-difference tests, tests/body/test_gradient3d.cpp, hold 1e-6); the C
  // evaluation resamples them (Li's speed fractions on 1025 points), whose derivative in the
  // angles is off by up to 2.5e-4 of the block here (the plate table's 2049-point grid: 5e-4,
  // tried). 1e-3 asked; the world-origin reading is off by at least 100 times that (checked below).
  const double h = 1e-5, kFdRel = 1e-3;
  double gap = 0, scale = 0;
  for (int axis = 0; axis < 3; ++axis) {
    double fd[2][6];
    for (int moved = 0; moved < 2; ++moved) {
      grft_wrench plus, minus;
      double R[9], q[3];
      rotated(axis, h, R, q, moved == 1);
      grft_evaluate(ev, R, q, v, w, 0.0, &plus);
      rotated(axis, -h, R, q, moved == 1);
      grft_evaluate(ev, R, q, v, w, 0.0, &minus);
      for (int r = 0; r < 3; ++r) {
        fd[moved][r] = (plus.force[r] - minus.force[r]) / (2 * h);
        fd[moved][r + 3] = (plus.torque[r] - minus.torque[r]) / (2 * h);
      }
    }
    double block = 0;
    for (int r = 0; r < 6; ++r) block = std::max(block, std::abs(drot[3 * r + axis]));
    scale = std::max(scale, block);
    for (int r = 0; r < 6; ++r) {
      INFO("axis " << axis << " row " << r);
      CHECK(drot[3 * r + axis] == Approx(fd[0][r]).margin(kFdRel * block));
      gap = std::max(gap, std::abs(fd[1][r] - fd[0][r]));
    }
  }
  CHECK(scale > 0.1);      // the rotation moves the force (N per rad): the check is not idle
  CHECK(gap > 0.1 * scale);  // and the world-origin reading is far from it
  grft_evaluator_free(ev);
}
