#pragma once
/// \file mesh/polygon_file.hpp
/// Reading and checking 2D cross-section polygons (grft::mesh; CGAL is used inside, not here).
///
/// File format: plain text, one vertex per line, "x z" or "x, z" (metres unless scaled),
/// '#' starts a comment, blank lines are ignored. The outline may be given clockwise or
/// counter-clockwise, with or without a closing copy of the first vertex.
#include <string>
#include <vector>

#include "grft/plane/section.hpp"

namespace grft::mesh {

/// What the check found and what was repaired.
struct PolygonReport {
  std::size_t vertices_read = 0;
  std::size_t duplicates_removed = 0;  ///< repeated consecutive vertices and closing copy
  bool reversed = false;               ///< given clockwise, turned counter-clockwise
  double area = 0;                     ///< enclosed area after repair (m^2)
  std::string summary() const;
};

/// Checks a vertex ring with CGAL's exact predicates and builds the cross-section: refuses
/// (InputError) fewer than 3 distinct vertices, non-finite coordinates, zero area and a
/// self-intersecting (non-simple) outline, naming the problem.
CrossSection checked_polygon(const std::vector<Eigen::Vector2d>& vertices, const std::string& name,
                             PolygonReport* report = nullptr);

/// Parses the text format above; errors name "<name>:<line>".
std::vector<Eigen::Vector2d> parse_polygon_text(const std::string& text, const std::string& name, double scale = 1.0);

/// Reads, checks and builds (scale multiplies every coordinate, e.g. 1e-3 for millimetres).
CrossSection read_polygon_file(const std::string& path, double scale = 1.0, PolygonReport* report = nullptr);

}  // namespace grft::mesh
