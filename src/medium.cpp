#include "grft/medium.hpp"

#include "grft/angles.hpp"
#include "grft/io.hpp"

namespace grft {

std::vector<double> kinks(const Medium2D& m) {
  std::vector<double> out;
  if (const auto* t = std::get_if<PlateTable>(&m))
    for (const auto& r : t->rows()) out.push_back(deg2rad(r.alpha_deg));
  return out;
}

std::string describe(const Medium2D& m) {
  if (const auto* t = std::get_if<PlateTable>(&m)) {
    std::string s = "plate table (source " + t->metadata().get("source") + ", d = " + format_double(t->depth()) + " m";
    if (t->metadata().has("medium")) s += ", " + t->metadata().get("medium");
    return s + ")";
  }
  const auto& li = std::get<Li2013>(m);
  return "Li, Zhang & Goldman 2013 generic RFT (zeta = " + format_double(li.zeta()) + " N/m^3)";
}

}  // namespace grft
