#include "grft/mesh/polygon_file.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>

#include <cmath>
#include <sstream>

#include "grft/error.hpp"
#include "grft/io.hpp"

namespace grft::mesh {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

std::string PolygonReport::summary() const {
  std::ostringstream s;
  s << vertices_read << " vertices read";
  if (duplicates_removed) s << ", " << duplicates_removed << " repeated vertices removed";
  if (reversed) s << ", clockwise outline reversed";
  s << ", area " << area << " m^2, simple";
  return s.str();
}

CrossSection checked_polygon(const std::vector<Eigen::Vector2d>& v, const std::string& name, PolygonReport* report) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!v[i].allFinite())
      throw InputError(name + ": vertex " + std::to_string(i + 1) + " has a non-finite coordinate");
  std::vector<Eigen::Vector2d> u;
  for (const auto& p : v)
    if (u.empty() || p != u.back()) u.push_back(p);
  while (u.size() > 1 && u.front() == u.back()) u.pop_back();
  if (u.size() < 3)
    throw InputError(name + ": polygon has " + std::to_string(u.size()) + " distinct vertices; at least 3 are needed");
  CGAL::Polygon_2<K> poly;
  for (const auto& p : u) poly.push_back(K::Point_2(p.x(), p.y()));
  bool all_collinear = true;
  for (std::size_t i = 2; i < u.size() && all_collinear; ++i)
    all_collinear = CGAL::collinear(poly[0], poly[1], poly[static_cast<int>(i)]);
  if (all_collinear) throw InputError(name + ": polygon has zero area (all vertices on one line)");
  if (!poly.is_simple())
    throw InputError(name + ": polygon outline intersects itself (not simple); expected one closed, non-crossing loop");
  if (poly.orientation() == CGAL::COLLINEAR)
    throw InputError(name + ": polygon has zero area (all vertices on one line)");
  CrossSection cs = CrossSection::polygon(u, name);
  if (report) {
    report->vertices_read = v.size();
    report->duplicates_removed = v.size() - u.size();
    report->reversed = poly.orientation() == CGAL::CLOCKWISE;
    report->area = cs.area();
  }
  return cs;
}

std::vector<Eigen::Vector2d> parse_polygon_text(const std::string& text, const std::string& name, double scale) {
  require_positive(scale, "polygon scale");
  std::vector<Eigen::Vector2d> out;
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    for (char& c : line)
      if (c == ',' || c == ';' || c == '\t') c = ' ';
    std::istringstream ls(line);
    std::vector<std::string> tok;
    std::string t;
    while (ls >> t) tok.push_back(t);
    if (tok.empty()) continue;
    const std::string where = name + ":" + std::to_string(lineno) + ": ";
    if (tok.size() != 2) throw InputError(where + "expected two numbers 'x z', got " + std::to_string(tok.size()) + " fields");
    double x = 0, z = 0;
    if (!parse_double(tok[0], x) || !parse_double(tok[1], z))
      throw InputError(where + "'" + tok[0] + " " + tok[1] + "' is not a pair of numbers");
    if (!std::isfinite(x) || !std::isfinite(z)) throw InputError(where + "coordinates must be finite");
    out.emplace_back(x * scale, z * scale);
  }
  if (out.empty()) throw InputError(name + ": no vertices found (expected lines 'x z')");
  return out;
}

CrossSection read_polygon_file(const std::string& path, double scale, PolygonReport* report) {
  return checked_polygon(parse_polygon_text(read_file(path), path, scale), path, report);
}

}  // namespace grft::mesh
