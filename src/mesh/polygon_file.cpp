#include "grft/mesh/polygon_file.hpp"

#include <cmath>
#include <sstream>

#include "grft/error.hpp"
#include "grft/io.hpp"

namespace grft::mesh {

std::string PolygonReport::summary() const {
  std::ostringstream s;
  s << vertices_read << " vertices read";
  if (duplicates_removed) s << ", " << duplicates_removed << " repeated vertices removed";
  if (reversed) s << ", clockwise outline reversed";
  s << ", area " << area << " m^2, simple";
  return s.str();
}

CrossSection checked_polygon(const std::vector<Eigen::Vector2d>& v, const std::string& name, PolygonReport* report) {
  // CrossSection::polygon refuses what is not a simple polygon with area (non-finite vertices,
  // fewer than 3 distinct ones, a zero area, an outline crossing or touching itself), with the
  // same words whichever front end it came from; the report counts what it changed.
  CrossSection cs = CrossSection::polygon(v, name);
  if (report) {
    // The section has one edge per distinct vertex; repeated vertices add nothing to the
    // shoelace sum, so the input's signed area is the outline's.
    double a2 = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const auto& p = v[i];
      const auto& q = v[(i + 1) % v.size()];
      a2 += p.x() * q.y() - q.x() * p.y();
    }
    report->vertices_read = v.size();
    report->duplicates_removed = v.size() - cs.pieces().size();
    report->reversed = a2 < 0;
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
    if (tok.size() != 2)
      throw InputError(where + "expected two numbers 'x z', got " + std::to_string(tok.size()) + " fields");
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
