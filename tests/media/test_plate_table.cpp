#include <catch2/catch.hpp>

#include <cmath>

#include "grft/angles.hpp"
#include "grft/error.hpp"
#include "grft/io.hpp"
#include "grft/media/plate_table.hpp"
#include "grft/media/wedge_model.hpp"
#include "test_common.hpp"

using namespace grft;
using Catch::Contains;

namespace {
const std::string kHead = "# depth_m: 0.04\n# source: file\nalpha_deg,sigma_Pa,tau_Pa\n";
PlateTable parse(const std::string& body, const std::string& head = kHead) {
  return PlateTable::parse_csv(head + body, "t.csv");
}
}  // namespace

TEST_CASE("plate table: CSV round trip is exact, with and without error columns", "[plate_table]") {
  const PlateTable a = WedgeModel().to_table(5.0);
  const PlateTable b = PlateTable::parse_csv(a.to_csv());
  REQUIRE(b.rows().size() == a.rows().size());
  for (std::size_t i = 0; i < a.rows().size(); ++i) {
    CHECK(b.rows()[i].alpha_deg == a.rows()[i].alpha_deg);
    CHECK(b.rows()[i].sigma_Pa == a.rows()[i].sigma_Pa);
    CHECK(b.rows()[i].tau_Pa == a.rows()[i].tau_Pa);
  }
  CHECK(b.metadata().entries() == a.metadata().entries());
  CHECK(b.to_csv() == a.to_csv());

  const PlateTable e = PlateTable::parse_csv(
      "# depth_m: 0.04\n# source: dem\nalpha_deg,sigma_Pa,tau_Pa,sigma_err_Pa,tau_err_Pa\n"
      "0,10,-2,0.5,0.25\n90,3000.125,400,12,3\n180,0,0,0.1,0.1\n");
  CHECK(e.has_errors());
  const PlateTable e2 = PlateTable::parse_csv(e.to_csv());
  CHECK(e2.rows()[1].sigma_err_Pa == 12.0);
  CHECK(e2.to_csv() == e.to_csv());
}

TEST_CASE("plate table: exact at the rows, no overshoot between them", "[plate_table]") {
  // A step: a cubic spline would ring below 0 and above 100 here; Steffen's method must not.
  const PlateTable t = parse("0,0,0\n30,0,-10\n60,100,10\n90,100,10\n120,0,0\n180,0,0\n");
  for (const auto& r : t.rows()) {
    CHECK(t.sigma(deg2rad(r.alpha_deg)) == Approx(r.sigma_Pa).margin(1e-12));
    CHECK(t.tau(deg2rad(r.alpha_deg)) == Approx(r.tau_Pa).margin(1e-12));
  }
  for (int i = 0; i <= 1800; ++i) {
    const double a = deg2rad(0.1 * i);
    const double s = t.sigma(a);
    REQUIRE(s >= 0.0);
    REQUIRE(s <= 100.0);
    REQUIRE(t.tau(a) >= -10.0);
    REQUIRE(t.tau(a) <= 10.0);
  }
  // Between 60 and 90 the data are flat: the interpolant is flat too.
  CHECK(t.sigma(deg2rad(75)) == Approx(100.0).margin(1e-12));
}

TEST_CASE("plate table: lab-frame components follow f = -sigma n + tau t", "[plate_table][convention]") {
  const PlateTable t = parse("0,50,-13.5\n90,1000,100\n180,20,5.4\n");
  // alpha = 90: vertical plate, n = +x: drag -sigma, lift tau.
  CHECK(t.fx(kPi / 2) == Approx(-1000.0).epsilon(1e-14));
  CHECK(t.fz(kPi / 2) == Approx(100.0).epsilon(1e-12));
  // alpha = 0: n = -z (leading face looks down), t = +x: fx = tau, fz = sigma.
  CHECK(t.fx(0.0) == Approx(-13.5));
  CHECK(t.fz(0.0) == Approx(50.0));
  // alpha = 180: n = +z, t = -x: fx = -tau, fz = -sigma.
  CHECK(t.fx(kPi) == Approx(-5.4));
  CHECK(t.fz(kPi) == Approx(-20.0));
  CHECK(t.mu_eff(0.0) == Approx(-0.27));
  const auto k = t.horizontal_per_depth(kPi / 2);
  CHECK(k[0] == Approx(-1000.0 / 0.04));
  CHECK(k[1] == Approx(100.0 / 0.04));
}

TEST_CASE("plate table: angles outside [0, pi] are refused, rounding noise is not", "[plate_table]") {
  const PlateTable t = parse("0,50,-13.5\n90,1000,100\n180,20,5.4\n");
  CHECK(t.sigma(-1e-14) == t.sigma(0.0));
  CHECK(t.sigma(kPi + 1e-14) == t.sigma(kPi));
  CHECK_THROWS_AS(t.sigma(-0.01), DomainError);
  CHECK_THROWS_AS(t.tau(3.2), DomainError);
  CHECK_THROWS_AS(t.sigma(std::nan("")), DomainError);
  const PlateTable z = parse("0,0,0\n90,1000,100\n180,20,5.4\n");
  CHECK_THROWS_WITH(z.mu_eff(0.0), Contains("sigma = 0"));
}

TEST_CASE("plate table: each class of bad input is refused with the row and the problem", "[plate_table][errors]") {
  CHECK_THROWS_WITH(parse("0,1,0\n90,3,0\n45,2,0\n180,0,0\n"), Contains("t.csv: row 3") && Contains("sorted"));
  CHECK_THROWS_WITH(parse("0,1,0\n90,3,0\n90,2,0\n180,0,0\n"), Contains("row 3") && Contains("not greater"));
  CHECK_THROWS_WITH(parse("5,1,0\n90,3,0\n180,0,0\n"), Contains("row 1") && Contains("first row at 0"));
  CHECK_THROWS_WITH(parse("0,1,0\n90,3,0\n175,0,0\n"), Contains("row 3") && Contains("last row at 180"));
  CHECK_THROWS_WITH(parse("0,1,0\n90,nan,0\n180,0,0\n"), Contains("t.csv:5") && Contains("not a finite number"));
  CHECK_THROWS_WITH(parse("0,1,0\n90,inf,0\n180,0,0\n"), Contains("t.csv:5") && Contains("not a finite number"));
  CHECK_THROWS_WITH(parse("0,1,0\n90,-3,0\n180,0,0\n"), Contains("row 2") && Contains("negative"));
  CHECK_THROWS_WITH(parse("0,1,0\n180,0,0\n"), Contains("2 rows") && Contains("at least 3"));
  CHECK_THROWS_WITH(parse("0,1,0\n90,x,0\n180,0,0\n"), Contains("t.csv:5") && Contains("'x' is not a number"));
  CHECK_THROWS_WITH(parse("0,1,0\n90,3\n180,0,0\n"), Contains("t.csv:5") && Contains("expected 3"));
  CHECK_THROWS_WITH(parse("0,1,0\n", "# source: file\nalpha_deg,sigma_Pa,tau_Pa\n"), Contains("depth_m"));
  CHECK_THROWS_WITH(parse("0,1,0\n", "# depth_m: 0.04\nalpha_deg,sigma_Pa,tau_Pa\n"), Contains("source"));
  CHECK_THROWS_WITH(parse("0,1,0\n90,3,0\n180,0,0\n", "# depth_m: -1\n# source: file\nalpha_deg,sigma_Pa,tau_Pa\n"),
                    Contains("positive number"));
  CHECK_THROWS_WITH(parse("0,1,0\n90,3,0\n180,0,0\n", "# depth_m: 0.04\n# source: magic\nalpha_deg,sigma_Pa,tau_Pa\n"),
                    Contains("'magic' is not one of"));
  CHECK_THROWS_WITH(parse("0,1,0\n", "# depth_m: 0.04\n# source: file\nangle,s,t\n"), Contains("expected the header"));
  CHECK_THROWS_WITH(parse("", "# depth_m: 0.04\n# depth_m: 0.05\n# source: file\nalpha_deg,sigma_Pa,tau_Pa\n"),
                    Contains("given twice"));
  CHECK_THROWS_WITH(PlateTable::parse_csv("# depth_m: 0.04\n# source: file\n", "t.csv"), Contains("no column header"));
  CHECK_THROWS_WITH(
      PlateTable::parse_csv("# depth_m: 0.04\n# source: dem\nalpha_deg,sigma_Pa,tau_Pa,sigma_err_Pa,tau_err_Pa\n"
                            "0,1,0,0.1,-0.1\n90,3,0,1,1\n180,0,0,1,1\n"),
      Contains("row 1") && Contains("tau_err_Pa"));
  CHECK_THROWS_AS(PlateTable::read_csv("/nonexistent/table.csv"), InputError);
}

TEST_CASE("plate table: Li 2013 tables may carry negative sigma, others may not", "[plate_table]") {
  const std::string body = "0,1,0\n90,3,0\n180,-2,0\n";
  CHECK_THROWS(parse(body));
  const PlateTable t = parse(body, "# depth_m: 0.04\n# source: li2013\nalpha_deg,sigma_Pa,tau_Pa\n");
  CHECK(t.sigma(kPi) == Approx(-2.0));
}

TEST_CASE("plate table: the shipped wedge table is exactly the wedge model's output", "[plate_table][data]") {
  // Same metadata exactly; the same numbers to rounding (libm's sin/atan may differ in the
  // last bit between machines, so bytes are not compared).
  const PlateTable shipped = PlateTable::read_csv(test::source_path("data/tables/wedge_ding2011.csv"));
  const PlateTable fresh = WedgeModel(WedgeParameters::ding2011()).to_table(1.0);
  CHECK(shipped.metadata().entries() == fresh.metadata().entries());
  REQUIRE(shipped.rows().size() == fresh.rows().size());
  for (std::size_t i = 0; i < fresh.rows().size(); ++i) {
    CHECK(shipped.rows()[i].alpha_deg == fresh.rows()[i].alpha_deg);
    CHECK(shipped.rows()[i].sigma_Pa == Approx(fresh.rows()[i].sigma_Pa).epsilon(1e-13).margin(1e-9));
    CHECK(shipped.rows()[i].tau_Pa == Approx(fresh.rows()[i].tau_Pa).epsilon(1e-13).margin(1e-9));
  }
}
