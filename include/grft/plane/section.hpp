#pragma once
/// \file plane/section.hpp
/// Cross-sections of long 2D intruders, in body coordinates (x forward, z up; a point is an
/// Eigen::Vector2d (x, z)). The outline is exact: line segments and elliptic arcs, traversed
/// counter-clockwise (outward normal = tangent turned by -90 degrees). The reference point is
/// the origin, placed by every builder at the centre of the bounding box (the paper's
/// "vertical mid-point"). The engine reads a discretised Polygon2; the quadrature reference
/// reads the exact pieces.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace grft {

/// Straight piece from a to b.
struct Segment {
  Eigen::Vector2d a, b;
};

/// r(t) = centre + (rx cos t, rz sin t), t from t0 to t1 > t0 (counter-clockwise).
struct EllipticArc {
  Eigen::Vector2d centre;
  double rx, rz, t0, t1;
};

using Piece = std::variant<Segment, EllipticArc>;

/// A closed polygon: edge i runs from vertices[i] to vertices[(i + 1) % n]. Two vertices make a
/// slit (a zero-thickness plate: edges A->B and B->A, one face each way).
struct Polygon2 {
  std::vector<Eigen::Vector2d> vertices;
};

/// The first pair of edges (i < j) of the closed outline v (edge i from v[i] to v[(i + 1) % n],
/// no two consecutive vertices equal) that meet anywhere but at the vertex two neighbouring
/// edges share: a crossing, a touch, or an edge folding back onto its neighbour. Nothing if the
/// outline is simple. Exact orientation predicates (no tolerance); an x-sorted sweep.
std::optional<std::pair<std::size_t, std::size_t>> polygon_self_intersection(const std::vector<Eigen::Vector2d>& v);

class CrossSection {
 public:
  /// Circle of the given diameter (m).
  static CrossSection cylinder(double diameter);
  /// Square rod, faces along x and z.
  static CrossSection square(double side);
  /// Half disc of the given diameter; curved side up (the paper's case) or down.
  static CrossSection half_cylinder(double diameter, bool curved_side_up = true);
  /// Flat plate of width w (in the plane of motion) and thickness (may be 0: a slit), tangent
  /// at angle alpha (rad, [0, pi]) from +x, leading face normal (sin a, -cos a).
  static CrossSection plate(double width, double thickness, double alpha);
  /// Axis-aligned ellipse of the given width (along x) and height (along z).
  static CrossSection ellipse(double width, double height);
  /// Any simple polygon: >= 3 finite vertices with non-zero area. Clockwise input is reversed;
  /// repeated consecutive vertices (and a closing copy of the first) are dropped; the result is
  /// re-centred on its bounding box. An outline that crosses or touches itself is refused
  /// (polygon_self_intersection, exact predicates), so every front end refuses the same
  /// polygons. Throws InputError naming the vertex or the edges and the problem.
  static CrossSection polygon(std::vector<Eigen::Vector2d> vertices, std::string name = "polygon");
  /// A section from its pieces as pieces() gives them (to copy one exactly, e.g. a pickle).
  /// Throws InputError unless every number is finite, every arc has positive radii and
  /// t1 > t0, and the pieces join end to start into one closed outline (to 1e-9 of its size)
  /// that runs counter-clockwise and, if every piece is straight, does not cross itself.
  static CrossSection from_pieces(std::string name, std::vector<Piece> pieces);

  const std::string& name() const { return name_; }
  const std::vector<Piece>& pieces() const { return pieces_; }
  bool is_polygonal() const;
  /// Exact enclosed area (m^2); 0 for a slit.
  double area() const;
  /// Axis-aligned bounds (min corner, max corner) of the exact outline.
  std::pair<Eigen::Vector2d, Eigen::Vector2d> bounds() const;
  /// Polygon with vertices on the exact outline: each arc of angular span s gets
  /// max(1, ceil(segments_per_turn * s / 2 pi)) equal steps in t; segments stay whole.
  /// Throws InputError unless segments_per_turn >= 3.
  Polygon2 discretise(int segments_per_turn) const;

 private:
  CrossSection(std::string name, std::vector<Piece> pieces);
  std::string name_;
  std::vector<Piece> pieces_;
};

}  // namespace grft
