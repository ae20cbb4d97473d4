#include "grft/media/medium.hpp"

#include <algorithm>

#include "grft/angles.hpp"
#include "grft/io.hpp"

namespace grft {

std::vector<double> kinks(const Medium2D& m) {
  std::vector<double> out;
  if (const auto* t = std::get_if<PlateTable>(&m))
    for (const auto& r : t->rows()) out.push_back(deg2rad(r.alpha_deg));
  if (const auto* g = std::get_if<GenericTable>(&m)) {
    // The beta nodes, and their copies a half turn away (beta is pi-periodic), in (-pi, pi].
    for (const double b : g->betas_deg())
      for (const double shift : {-180.0, 0.0, 180.0}) {
        const double a = b + shift;
        if (a > -180.0 && a <= 180.0) out.push_back(deg2rad(a));
      }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }
  return out;
}

std::string describe(const Medium2D& m) {
  if (const auto* t = std::get_if<PlateTable>(&m)) {
    std::string s = "plate table (source " + t->metadata().get("source") + ", d = " + format_double(t->depth()) + " m";
    if (t->metadata().has("medium")) s += ", " + t->metadata().get("medium");
    return s + ")";
  }
  if (const auto* g = std::get_if<GenericTable>(&m)) {
    std::string s = "generic table (source " + g->metadata().get("source") + ", " +
                    std::to_string(g->betas_deg().size()) + " x " + std::to_string(g->gammas_deg().size()) +
                    " nodes in beta, gamma";
    if (g->metadata().has("columns_read")) s += ", " + g->metadata().get("columns_read") + " plate columns";
    if (g->metadata().has("medium_name")) s += ", " + g->metadata().get("medium_name");
    return s + ")";
  }
  const auto& li = std::get<Li2013>(m);
  return "Li, Zhang & Goldman 2013 generic RFT (zeta = " + format_double(li.zeta()) + " N/m^3, tension " +
         tension_name(li.tension()) + ")";
}

}  // namespace grft
