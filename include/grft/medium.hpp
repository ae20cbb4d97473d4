#pragma once
/// \file medium.hpp
/// The 2D resistive media: what stress per unit depth (N/m^3) a small leading plate element
/// feels, given its plate angle alpha, when moving horizontally along +x. The choice is made
/// at run time through a std::variant that the engine visits once per call, not per element.
#include <array>
#include <string>
#include <variant>
#include <vector>

#include "grft/li2013.hpp"
#include "grft/plate_table.hpp"

namespace grft {

using Medium2D = std::variant<PlateTable, Li2013>;

/// (f_x, f_z) per unit depth (N/m^3) at plate angle alpha in [0, pi].
inline std::array<double, 2> horizontal_per_depth(const Medium2D& m, double alpha) {
  return std::visit([alpha](const auto& x) { return x.horizontal_per_depth(alpha); }, m);
}

/// Angles (rad, ascending) where the medium's law is not smooth: a table's rows (its Steffen
/// interpolant is only C1 there). Empty for Li 2013. Quadrature splits its intervals here.
std::vector<double> kinks(const Medium2D& m);

/// One line naming the model and its source (for CLI output and JSON echo).
std::string describe(const Medium2D& m);

}  // namespace grft
