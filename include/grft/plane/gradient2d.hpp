#pragma once
/// \file plane/gradient2d.hpp
/// Derivatives of the 2D engine's force for optimisation loops: with respect to every vertex
/// of the polygon (shape), the depth and the pitch (pose), in closed form from the same sums
/// integrate() takes (a plate table's Steffen interpolant is C1, so k'(alpha) is exact).
///
/// Per leading edge a -> b (direction angle alpha = atan2(e_z, e_x), e = b - a; depths d_a, d_b):
///   F_e = l k(alpha) I,   I = |e| (d_a + d_b) / 2            (wholly submerged)
///                          I = |e| d_a^2 / (2 (d_a - d_b))     (a submerged, b dry; mirrored)
/// so dF_e = l (k'(alpha) I dalpha + k(alpha) dI), dalpha/db = (-e_z, e_x) / |e|^2 = -dalpha/da.
/// Non-smooth places, handled as one-sided derivatives and documented in docs/model.md:
/// - the leading switch (n_x crosses the grazing tolerance): F jumps by l k I there; the
///   gradient is that of the current leading set (a jump has no derivative);
/// - the free surface: I is C1 across d = 0 (both formulas and their slopes agree), no kink;
/// - table rows: k is C1, k' continuous, k'' jumps: the gradient is continuous.
/// The torque's derivative is not provided. Plate tables only: tabulate Li 2013 first
/// (Li2013::to_table) if its gradient is needed.
#include <Eigen/Core>
#include <vector>

#include "grft/plane/integrate2d.hpp"

namespace grft {

struct ForceGradient2D {
  Wrench2D wrench;                           ///< the value, as integrate() gives it
  /// Per body vertex i: rows (F_x, F_z), columns (x_i, z_i).
  std::vector<Eigen::Matrix2d> dF_dvertex;
  Eigen::Vector2d dF_ddepth = Eigen::Vector2d::Zero();  ///< body moved down by d depth
  /// Body turned by d theta about the reference point, counter-clockwise in the (x, z) plane
  /// (x towards z): a vertex at r from the reference moves by (-r_z, r_x) d theta.
  Eigen::Vector2d dF_dpitch = Eigen::Vector2d::Zero();
};

/// Value and derivatives; same conventions and input checks as integrate().
ForceGradient2D integrate_gradient(const PlateTable& table, const Polygon2& body, const Placement2D& where,
                                   double grazing_tolerance = kGrazingTolerance);

}  // namespace grft
