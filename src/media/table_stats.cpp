#include "grft/media/table_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "grft/angles.hpp"
#include "grft/error.hpp"
#include "grft/io.hpp"

namespace grft {

PlateTable resampled(const PlateTable& t, double step_deg) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<PlateRow> rows;
  for (const double a : alpha_grid_deg(step_deg, "resampling step (deg)"))
    rows.push_back({a, t.sigma(deg2rad(a)), t.tau(deg2rad(a)), nan, nan});
  TableMetadata m = t.metadata();
  m.set("resampled", "Steffen interpolation every " + format_double(step_deg) + " deg by grft");
  return PlateTable(std::move(rows), std::move(m));
}

HeldOutScore held_out_score(const GenericTable& t, const std::vector<GenericRow>& pts) {
  HeldOutScore h;
  double sum = 0.0;
  std::size_t n = 0;
  for (const GenericRow& r : pts) {
    const auto a = t.alpha(deg2rad(r.beta_deg), deg2rad(r.gamma_deg));
    for (int c = 0; c < 2; ++c) {
      const double d = a[static_cast<std::size_t>(c)] - (c == 0 ? r.alpha_x : r.alpha_z);
      const double e = c == 0 ? r.alpha_x_err : r.alpha_z_err;
      const double ratio = e > 0.0 ? std::abs(d) / e : 0.0;
      if (ratio > h.worst) {
        h.worst = ratio;
        h.at = r;
        h.component = c == 0 ? "alpha_x" : "alpha_z";
      }
      sum += ratio * ratio;
      h.above += ratio > 1.0;
      ++n;
    }
    ++h.points;
  }
  h.rms = n ? std::sqrt(sum / double(n)) : 0.0;
  return h;
}

std::vector<GenericInterpolant> admitted_interpolants(const GenericTable& t) {
  std::vector<GenericInterpolant> out{GenericInterpolant::tensor};
  if (t.with_interpolant(GenericInterpolant::automatic).interpolant() == GenericInterpolant::crease)
    out.push_back(GenericInterpolant::crease);
  return out;
}

Coarsened coarsened(const GenericTable& t, int every) {
  require(every >= 2, "coarsening: every must be at least 2, got " + std::to_string(every));
  const auto& B = t.betas_deg();
  const auto& G = t.gammas_deg();
  const auto e = static_cast<std::size_t>(every);
  require((B.size() - 1) % e == 0 && (G.size() - 1) % e == 0,
          "coarsening: every " + std::to_string(every) + " must divide the " + std::to_string(B.size() - 1) +
              " beta and " + std::to_string(G.size() - 1) +
              " gamma intervals, so that the coarse grid still spans [-90, 90]");
  std::vector<GenericRow> rows, dropped;
  for (std::size_t j = 0; j < G.size(); ++j)
    for (std::size_t i = 0; i < B.size(); ++i) {
      const GenericRow& r = t.rows()[j * B.size() + i];
      if (j % e == 0 && i % e == 0) rows.push_back(r);
      else if (independent_node(r)) dropped.push_back(r);  // not a fold copy
    }
  TableMetadata m;
  m.set("source", t.metadata().get("source"));
  return {GenericTable(rows, m, GenericInterpolant::tensor), std::move(dropped)};
}

std::vector<GenericRow> points_off_grid(const GenericTable& t, const std::vector<GenericRow>& pts,
                                        const std::string& what) {
  const auto& B = t.betas_deg();
  const auto& G = t.gammas_deg();
  std::vector<GenericRow> off;
  for (const GenericRow& r : pts)
    if (independent_node(r) &&
        (std::find(B.begin(), B.end(), r.beta_deg) == B.end() || std::find(G.begin(), G.end(), r.gamma_deg) == G.end()))
      off.push_back(r);
  require(!off.empty(), what + ": every point is a node of the table; nothing is held out");
  return off;
}

}  // namespace grft
