#pragma once
/// \file integrate2d.hpp
/// The paper's surface integration for long 2D intruders moving horizontally along +x
/// (Ding et al. 2011, Fig. 4a): F = l * sum over leading, submerged edges of
/// k(alpha) * integral of depth ds, with k the medium's stress per unit depth.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "grft/leading.hpp"
#include "grft/medium.hpp"
#include "grft/section.hpp"

namespace grft {


/// Where the body is. The free surface is z = surface_z; depth is surface_z - z.
struct Placement2D {
  double depth = 0;      ///< depth of the section's reference point (m); < 0 is above the surface
  double length = 0;     ///< extrusion length l along y (m), > 0
  double surface_z = 0;  ///< free-surface height h (m)
  double x = 0;          ///< horizontal position of the reference point (m)
  Eigen::Vector2d reference_world() const { return {x, surface_z - depth}; }
};

/// Net force (N) and torque about `point` (N m), M_y = (r x F)_y = r_z F_x - r_x F_z.
struct Wrench2D {
  double Fx = 0, Fz = 0, My = 0;
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  ///< world (x, z) the torque is about
  /// The same wrench with its torque about q: M_q = M_p + ((p - q) x F)_y.
  Wrench2D about(const Eigen::Vector2d& q) const;
};

/// One edge's share, for plotting and checks.
struct EdgeForce {
  Eigen::Vector2d a, b;     ///< world endpoints of the whole edge
  bool leading = false;     ///< n . v_hat > grazing tolerance
  double alpha = 0;         ///< plate angle (rad) if leading, else NaN
  double submerged = 0;     ///< submerged length (m)
  double Fx = 0, Fz = 0, My = 0;  ///< contribution (N, N m about the wrench point)
};

struct Options2D {
  /// World point for the torque; default the reference point.
  std::optional<Eigen::Vector2d> moment_point;
  double grazing_tolerance = kGrazingTolerance;
};

/// Sums the forces. Each leading edge is clipped exactly at the free surface; its force is
/// k(alpha) times the integral of depth over the submerged part (linear in depth, closed form),
/// and its torque is taken about the depth-weighted distribution, not the midpoint.
/// Zero-length edges contribute nothing. Throws InputError for a non-positive length,
/// non-finite placement, or a polygon with < 2 vertices or non-finite vertices.
/// \param edges if given, resized to one entry per polygon edge.
Wrench2D integrate(const Medium2D& medium, const Polygon2& body, const Placement2D& where,
                   const Options2D& opt = {}, std::vector<EdgeForce>* edges = nullptr);

}  // namespace grft
