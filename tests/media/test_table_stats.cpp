#include <catch2/catch.hpp>

#include <cmath>

#include "grft/angles.hpp"
#include "grft/error.hpp"
#include "grft/media/li2013.hpp"
#include "grft/media/table_stats.hpp"
#include "grft/media/wedge_model.hpp"

using namespace grft;

TEST_CASE("table statistics: the held-out score is |error| / sigma, exactly, and coarsening drops what it says",
          "[media][generic]") {
  // Li's table every 15 degrees, errors 1% of zeta. At its own nodes the score is 0; at a node
  // moved by 2 standard errors in alpha_x only, the largest is 2 in alpha_x there, and the rms
  // over the 2 components of the one point is 2 / sqrt(2).
  const Li2013 li;
  std::vector<GenericRow> rows = GenericTable::from_li2013(li, 15.0).rows();
  const double err = 0.01 * li.zeta();
  for (auto& r : rows) r.alpha_x_err = r.alpha_z_err = err;
  TableMetadata m;
  m.set("source", "file");
  const GenericTable t(rows, m);
  CHECK(held_out_score(t, rows).worst == Approx(0.0).margin(1e-9));  // interpolation at nodes: rounding only
  GenericRow moved = rows[40];
  moved.alpha_x += 2 * err;
  const HeldOutScore h = held_out_score(t, {moved});
  CHECK(h.worst == Approx(2.0).epsilon(1e-9));
  CHECK(h.component == "alpha_x");
  CHECK(h.rms == Approx(2.0 / std::sqrt(2.0)).epsilon(1e-9));
  CHECK(h.above == 1);
  CHECK(h.points == 1);
  // Every other node kept: a 30-degree grid (7 x 7 nodes), and the independent nodes dropped
  // are the 13 x 13 grid's 169 less the 49 kept less the mirror copies (beta = -90, and beta < 0
  // at gamma = +-90) among the dropped.
  const Coarsened c = coarsened(t, 2);
  CHECK(c.coarse.betas_deg().size() == 7);
  CHECK(c.coarse.gammas_deg().size() == 7);
  std::size_t independent_dropped = 0;
  for (const auto& r : rows)
    if (independent_node(r) &&
        (std::fmod(std::abs(r.beta_deg), 30.0) != 0.0 || std::fmod(std::abs(r.gamma_deg), 30.0) != 0.0))
      ++independent_dropped;
  CHECK(c.dropped.size() == independent_dropped);
  CHECK_THROWS_WITH(coarsened(t, 5), Catch::Contains("must divide"));
  CHECK(points_off_grid(c.coarse, rows).size() == independent_dropped);
  CHECK_THROWS_WITH(points_off_grid(t, rows), Catch::Contains("nothing is held out"));
}

TEST_CASE("table statistics: a resampled plate table is the interpolant at the new nodes", "[media][plate]") {
  const PlateTable w = WedgeModel().to_table(1.0);
  const PlateTable r = resampled(w, 7.5);
  REQUIRE(r.rows().size() == 25);
  for (const PlateRow& row : r.rows()) {
    CHECK(row.sigma_Pa == w.sigma(deg2rad(row.alpha_deg)));
    CHECK(row.tau_Pa == w.tau(deg2rad(row.alpha_deg)));
  }
  CHECK(r.metadata().has("resampled"));
  CHECK_THROWS_AS(resampled(w, 7.0), InputError);  // 7 does not divide 180
}
