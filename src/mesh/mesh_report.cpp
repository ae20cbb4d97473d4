// The mesh report's text and JSON, the unit helpers, and the mesh writer.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <sstream>

#include "grft/io.hpp"
#include "grft/mesh/mesh_io.hpp"
#include "mesh_internal.hpp"

namespace grft::mesh {

using detail::point_text;
using Eigen::Vector3d;

bool MeshReport::has(const std::string& kind) const {
  return std::any_of(defects.begin(), defects.end(), [&](const MeshDefect& d) { return d.kind == kind; });
}

std::string MeshReport::summary() const {
  std::ostringstream s;
  s << "format " << format << ": " << points_read << " points, " << polygons_read << " polygons read";
  if (scale != 1.0) s << ", coordinates times " << scale;
  s << " (" << seconds << " s)\n";
  s << pieces.size() << (pieces.size() == 1 ? " piece" : " pieces") << " as read:\n";
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    const PieceReport& r = pieces[p];
    s << "  piece " << p << ": " << r.faces << " faces, box " << point_text(r.lo) << " to " << point_text(r.hi)
      << " m, area " << r.area << " m^2";
    if (r.closed) s << ", closed, volume " << r.volume << " m^3";
    else {
      s << ", not closed (" << r.holes << (r.holes == 1 ? " hole, " : " holes, ") << r.border_edges << " border edges";
      if (r.non_manifold_edges) s << ", " << r.non_manifold_edges << " edges with more than two faces";
      s << ")";
    }
    s << " [" << r.role << "]\n";
  }
  if (!defects.empty()) {
    s << defects.size() << (defects.size() == 1 ? " finding" : " findings") << ":\n";
    for (const auto& d : defects) {
      s << "  " << (d.blocking ? "[refused] " : "[note] ") << d.kind << ": " << d.message;
      if (!d.faces.empty()) {
        s << "; faces";
        for (std::size_t i = 0; i < d.faces.size(); ++i) {
          s << (i ? ", " : " ") << d.faces[i];
          if (i < d.lines.size() && d.lines[i] > 0)
            s << " (" << (format == "stl" ? "facet " : format == "ply" ? "record " : "line ") << d.lines[i] << ")";
        }
      }
      if (!d.fix.empty()) s << "; " << d.fix;
      s << "\n";
    }
  }
  for (const auto& r : repairs) {
    s << "repaired: " << r.name << ": " << r.detail << " (faces " << r.faces_before << " -> " << r.faces_after;
    // Repairs that measure nothing (the weld moves no point) have no area to report.
    if (r.area_before > 0.0 || r.area_after > 0.0)
      s << ", area " << r.area_before << " -> " << r.area_after << " m^2, volume " << r.volume_before << " -> "
        << r.volume_after << " m^3";
    s << ")\n";
  }
  if (!intersections_checked) s << "note: self-intersections and overlaps were not checked (light check)\n";
  for (const auto& w : warnings) s << "warning: " << w << "\n";
  if (accepted) {
    s << "result: " << (open_surface ? "OPEN surface (accepted in open-surface mode; results are flagged)"
                                      : "closed, consistently and outward wound")
      << "; " << vertices << " vertices, " << faces << " triangles, area " << area << " m^2, volume " << volume
      << " m^3\n";
    s << "bounding box " << point_text(lo) << " to " << point_text(hi) << " m, size " << size() << " m";
  } else {
    s << "result: refused";
  }
  return s.str();
}

std::string MeshReport::json() const {
  using nlohmann::json;
  const auto v3 = [](const Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); };
  json j;
  j["file"] = file;
  j["format"] = format;
  j["points_read"] = points_read;
  j["polygons_read"] = polygons_read;
  j["scale"] = scale;
  j["unit_stated"] = unit_stated;
  j["seconds"] = seconds;
  j["accepted"] = accepted;
  j["open_surface"] = open_surface;
  j["intersections_checked"] = intersections_checked;
  j["pieces"] = json::array();
  for (const auto& p : pieces)
    j["pieces"].push_back({{"faces", p.faces}, {"lo", v3(p.lo)}, {"hi", v3(p.hi)}, {"size", p.size()},
                           {"area", p.area}, {"volume", p.volume}, {"closed", p.closed}, {"holes", p.holes},
                           {"border_edges", p.border_edges}, {"non_manifold_edges", p.non_manifold_edges},
                           {"largest_hole", p.largest_hole}, {"role", p.role}});
  j["defects"] = json::array();
  for (const auto& d : defects)
    j["defects"].push_back({{"kind", d.kind}, {"piece", d.piece}, {"other", d.other}, {"count", d.count},
                            {"at", v3(d.at)}, {"faces", d.faces}, {"lines", d.lines}, {"blocking", d.blocking},
                            {"message", d.message}, {"fix", d.fix}});
  j["repairs"] = json::array();
  for (const auto& r : repairs)
    j["repairs"].push_back({{"name", r.name},
                            {"detail", r.detail},
                            {"faces_before", r.faces_before},
                            {"faces_after", r.faces_after},
                            {"area_before", r.area_before},
                            {"area_after", r.area_after},
                            {"volume_before", r.volume_before},
                            {"volume_after", r.volume_after}});
  j["warnings"] = warnings;
  if (accepted)
    j["result"] = {{"vertices", vertices}, {"faces", faces}, {"area", area}, {"volume", volume},
                   {"lo", v3(lo)}, {"hi", v3(hi)}, {"size", size()}};
  return j.dump(2);
}

std::string size_warning(const MeshReport& rep) {
  const double size = rep.size();
  if (size >= kPlausibleSize[0] && size <= kPlausibleSize[1]) return {};
  std::ostringstream s;
  s << "the body is " << size << " m across, outside " << kPlausibleSize[0] << " to " << kPlausibleSize[1]
    << " m; if the file is not in metres give its unit (--unit mm, cm or in)";
  return s.str();
}

double unit_scale(const std::string& unit) {
  if (unit == "m") return 1.0;
  if (unit == "cm") return 1e-2;
  if (unit == "mm") return 1e-3;
  if (unit == "in") return 0.0254;
  throw InputError("--unit '" + unit + "': expected m, cm, mm or in");
}

void write_mesh(const TriMesh& mesh, const std::string& path) {
  const std::string e = detail::extension(path);
  if (e == "stl") {
    // STL stores float32: a body that is clean in double may not be after the rounding (a
    // union's faces a few ulps apart cross). The rounded body is checked as it will read back,
    // and refused before anything is written if it would be refused then.
    TriMesh rounded = mesh;
    for (auto& v : rounded.vertices)
      v = Eigen::Vector3d(static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z()));
    try {
      check_mesh(rounded, path);
    } catch (const MeshError& err) {
      std::string why;
      for (const auto& d : err.report().defects)
        if (d.blocking) why += (why.empty() ? "" : "; ") + d.kind + ": " + d.message;
      throw InputError(path + ": not written: the body rounded to STL's float32 coordinates would read back refused (" +
                       why + "); write it as .obj or .off, which keep full precision");
    }
    return write_stl(mesh, path);
  }
  if (e != "obj" && e != "off") throw InputError(path + ": grft writes .stl, .obj or .off meshes");
  write_file_atomic(path, [&](std::ostream& o) {
    o.precision(17);
    if (e == "off") o << "OFF\n" << mesh.vertices.size() << " " << mesh.faces.size() << " 0\n";
    else o << "# written by grft\n";
    for (const auto& v : mesh.vertices) o << (e == "obj" ? "v " : "") << v.x() << " " << v.y() << " " << v.z() << "\n";
    for (const auto& f : mesh.faces) {
      if (e == "obj") o << "f " << f[0] + 1 << " " << f[1] + 1 << " " << f[2] + 1 << "\n";
      else o << "3 " << f[0] << " " << f[1] << " " << f[2] << "\n";
    }
  });
}

}  // namespace grft::mesh
