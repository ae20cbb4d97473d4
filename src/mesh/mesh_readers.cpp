// The mesh readers grft has itself: plain ASCII OFF, OBJ and STL (binary or ASCII), whose
// errors name the file's line or facet.
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "grft/error.hpp"
#include "grft/io.hpp"
#include "mesh_internal.hpp"

namespace grft::mesh::detail {

namespace {
bool as_int(const std::string& w, long long& out) {
  char* end = nullptr;
  errno = 0;
  out = std::strtoll(w.c_str(), &end, 10);
  return errno == 0 && end != w.c_str() && *end == '\0';
}
}  // namespace

std::string point_text(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw InputError("cannot open '" + path + "' for reading");
  const std::streamoff size = in.tellg();
  std::string data(static_cast<std::size_t>(std::max<std::streamoff>(size, 0)), '\0');
  in.seekg(0);
  if (size > 0 && !in.read(&data[0], size)) throw InputError("cannot read '" + path + "'");
  return data;
}


// CGAL 5.5's OFF scanner has undefined behaviour on malformed input, found by fuzzing (a
// negative polygon size, a garbled keyword, texture coordinates, a '#' inside the header:
// fuzz/corpus/mesh_off/regression-*). grft therefore reads OFF itself: plain ASCII only, the
// keyword OFF alone on its line or followed by the counts, '#' comments on their own lines,
// vertex lines of exactly 3 numbers, face lines of exactly k + 1 integers (k >= 3,
// 0 <= index < nv). Colours, normals, textures and binary OFF are refused.
void read_off(const std::string& path, Soup& soup) {
  const std::string text = slurp(path);
  const auto bad = [&](const std::string& what, std::size_t line = 0) {
    throw InputError(path + (line ? ":" + std::to_string(line) : std::string()) + ": not a valid off file (" + what +
                     ")");
  };
  if (text.find('\0') != std::string::npos) bad("it contains NUL bytes; grft reads plain ASCII OFF");
  std::istringstream s(text);
  struct Line {
    std::vector<std::string> words;
    std::size_t number;
  };
  std::vector<Line> lines;
  std::size_t number = 0;
  for (std::string line; std::getline(s, line);) {
    ++number;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    if (line.find('#') != std::string::npos) bad("a '#' comment must stand on its own line", number);
    std::istringstream ts(line);
    std::vector<std::string> t;
    for (std::string w; ts >> w;) t.push_back(w);
    if (!t.empty()) lines.push_back({std::move(t), number});  // \f or \v only: blank as well (fuzz find)
  }
  if (lines.empty() || lines[0].words[0] != "OFF")
    bad("grft reads plain ASCII OFF; the first word must be OFF (convert COFF/NOFF/binary files to plain OFF, STL or "
        "PLY)");
  std::vector<std::string> counts(lines[0].words.begin() + 1, lines[0].words.end());
  std::size_t next = 1;
  if (counts.empty()) {
    if (lines.size() < 2) bad("no counts line");
    counts = lines[1].words;
    next = 2;
  }
  long long nv = -1, nf = -1, ne = 0;
  if (counts.size() != 3 || !as_int(counts[0], nv) || !as_int(counts[1], nf) || !as_int(counts[2], ne))
    bad("the counts line must be 'vertices faces edges'", lines[next - 1].number);
  if (nv <= 0 || nf <= 0 || nv > 100000000 || nf > 100000000) bad("vertex and face counts must be in 1..1e8");
  if (lines.size() < next + static_cast<std::size_t>(nv) + static_cast<std::size_t>(nf))
    bad("fewer lines than the counts announce");
  soup.points.reserve(static_cast<std::size_t>(nv));
  for (long long v = 0; v < nv; ++v) {
    const auto& L = lines[next + static_cast<std::size_t>(v)];
    double c[3] = {0, 0, 0};
    if (L.words.size() != 3 || !parse_double(L.words[0], c[0]) || !parse_double(L.words[1], c[1]) ||
        !parse_double(L.words[2], c[2]))
      bad("vertex " + std::to_string(v) + " must be a line of 3 numbers", L.number);
    soup.points.emplace_back(c[0], c[1], c[2]);
  }
  for (long long f = 0; f < nf; ++f) {
    const auto& L = lines[next + static_cast<std::size_t>(nv + f)];
    const auto& t = L.words;
    long long k = -1;
    if (t.empty() || !as_int(t[0], k) || k < 3 || k > 1000 || static_cast<long long>(t.size()) != k + 1)
      bad("face " + std::to_string(f) + " must be a line 'k i1 ... ik' with k >= 3 and nothing after", L.number);
    std::vector<std::size_t> poly;
    for (long long j = 1; j <= k; ++j) {
      long long idx = -1;
      if (!as_int(t[static_cast<std::size_t>(j)], idx) || idx < 0 || idx >= nv)
        bad("face " + std::to_string(f) + " has an index outside 0.." + std::to_string(nv - 1), L.number);
      poly.push_back(static_cast<std::size_t>(idx));
    }
    soup.add(poly.data(), poly.data() + poly.size(), static_cast<long>(L.number));
  }
  // Data past the announced faces: a header whose face count is short would drop the rest of
  // the body silently (a second piece lost, half the force).
  const std::size_t used = next + static_cast<std::size_t>(nv) + static_cast<std::size_t>(nf);
  if (lines.size() > used)
    bad("the header announces " + std::to_string(nv) + " vertices and " + std::to_string(nf) + " faces, but " +
            std::to_string(lines.size() - used) + " more non-comment lines follow them; correct the counts line",
        lines[used].number);
}

// PLY's header against its body: the records the header announces (every element, in order)
// must be all the file holds, or the faces past a short count would be dropped silently by the
// reader. ASCII: one record a line; binary: each record's size from its properties, lists read
// by their counts. Throws InputError naming what is left over.
void check_ply_counts(const std::string& path) {
  const std::string data = slurp(path);
  const auto bad = [&](const std::string& what) { throw InputError(path + ": not a valid ply file (" + what + ")"); };
  const std::size_t end = data.find("end_header");
  if (data.compare(0, 3, "ply") != 0 || end == std::string::npos) return;  // the reader says what is wrong
  std::size_t body = data.find('\n', end);
  if (body == std::string::npos) bad("nothing after end_header");
  ++body;
  struct Prop { int size = 0, count_size = 0; };  // count_size > 0: a list of items of `size` bytes
  struct Element { std::string name; long long count = 0; std::vector<Prop> props; };
  std::vector<Element> elems;
  std::string format;
  const auto type_size = [](const std::string& t) {
    if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
    if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
    if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
    if (t == "double" || t == "float64") return 8;
    return 0;
  };
  std::istringstream head(data.substr(0, end));
  for (std::string line; std::getline(head, line);) {
    std::istringstream w(line);
    std::string key;
    w >> key;
    if (key == "format") {
      w >> format;
    } else if (key == "element") {
      Element e;
      w >> e.name >> e.count;
      if (!w || e.count < 0) bad("the header line '" + trim(line) + "' has no valid count");
      elems.push_back(e);
    } else if (key == "property" && !elems.empty()) {
      std::string t;
      w >> t;
      Prop p;
      if (t == "list") {
        std::string ct, it;
        w >> ct >> it;
        p.count_size = type_size(ct);
        p.size = type_size(it);
      } else {
        p.size = type_size(t);
      }
      if (p.size == 0 || (t == "list" && p.count_size == 0)) return;  // a type CGAL reports itself
      elems.back().props.push_back(p);
    }
  }
  long long records = 0;
  for (const auto& e : elems) records += e.count;
  if (format == "ascii") {
    long long lines = 0;
    std::istringstream in(data.substr(body));
    for (std::string line; std::getline(in, line);)
      if (!trim(line).empty()) ++lines;
    if (lines > records)
      bad("the header announces " + std::to_string(records) + " records (its element counts), but the file has " +
          std::to_string(lines) + " data lines; correct the element counts");
    return;
  }
  if (format != "binary_little_endian" && format != "binary_big_endian") return;
  const bool swap = format == "binary_big_endian";
  std::size_t at = body;
  const auto read_count = [&](int size) -> long long {
    if (at + static_cast<std::size_t>(size) > data.size()) return -1;
    unsigned char b[8] = {0};
    for (int k = 0; k < size; ++k)
      b[k] = static_cast<unsigned char>(data[at + static_cast<std::size_t>(swap ? size - 1 - k : k)]);
    long long v = 0;
    for (int k = size - 1; k >= 0; --k) v = (v << 8) | b[k];
    at += static_cast<std::size_t>(size);
    return v;
  };
  for (const auto& e : elems)
    for (long long r = 0; r < e.count; ++r)
      for (const auto& p : e.props) {
        if (p.count_size == 0) {
          at += static_cast<std::size_t>(p.size);
        } else {
          const long long n = read_count(p.count_size);
          if (n < 0) return;  // short: the reader reports it
          at += static_cast<std::size_t>(n) * static_cast<std::size_t>(p.size);
        }
        if (at > data.size()) return;
      }
  if (data.size() > at)
    bad("the header's element counts account for " + std::to_string(at) + " bytes, but the file has " +
        std::to_string(data.size()) + ": " + std::to_string(data.size() - at) +
        " bytes of records it does not announce; correct the element counts");
}

// OBJ, read by grft for the same reason and to say where a file goes wrong: '#' comments, the
// vertex lines 'v x y z' (a fourth weight or three colour numbers after them are ignored), the
// face lines 'f' with indices i, i/t, i/t/n or i//n (1-based; negative counts back from the last
// vertex), and the statements that carry no geometry grft uses (vt, vn, vp, g, o, s, usemtl,
// mtllib) skipped. Polylines ('l'), points ('p') and free-form geometry are refused with their
// line: grft reads surfaces only.
void read_obj(const std::string& path, Soup& soup) {
  const std::string text = slurp(path);
  std::size_t lineno = 0;  // 0: the file as a whole
  const auto bad = [&](const std::string& what) {
    throw InputError(path + (lineno ? ":" + std::to_string(lineno) : std::string()) + ": not a valid obj file (" +
                     what + ")");
  };
  // Positive indices may name vertices defined further down: checked at the end, with the line.
  struct Pending {
    std::size_t line;
    long long index;
  };
  std::vector<Pending> forward;
  if (text.find('\0') != std::string::npos) {
    lineno = 1;
    bad("it contains NUL bytes; grft reads ASCII OBJ");
  }
  std::istringstream s(text);
  for (std::string line; std::getline(s, line);) {
    ++lineno;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream ts(line);
    std::string key;
    if (!(ts >> key)) continue;
    std::vector<std::string> t;
    for (std::string w; ts >> w;) t.push_back(w);
    if (key == "v") {
      double c[3];
      if (t.size() != 3 && t.size() != 4 && t.size() != 6)
        bad("a vertex line must be 'v x y z' (3 numbers, then a weight or a colour)");
      for (int k = 0; k < 3; ++k)
        if (!parse_double(t[static_cast<std::size_t>(k)], c[k]) || !std::isfinite(c[k]))
          bad("vertex " + std::to_string(soup.points.size() + 1) + ": coordinate '" + t[static_cast<std::size_t>(k)] +
              "' is not a finite number");
      soup.points.emplace_back(c[0], c[1], c[2]);
    } else if (key == "f") {
      if (t.size() < 3) bad("a face needs at least 3 vertices");
      std::vector<std::size_t> poly;
      for (const std::string& w : t) {
        const std::string first = w.substr(0, w.find('/'));
        long long idx = 0;
        if (!as_int(first, idx)) bad("face index '" + w + "' is not an integer");
        if (idx == 0) bad("face index 0: OBJ indices start at 1 (or count back from -1)");
        const long long n = static_cast<long long>(soup.points.size());
        if (idx < 0 && n + idx < 0)
          bad("face index " + std::to_string(idx) + " counts back past the first of the " + std::to_string(n) +
              " vertices defined before this line");
        if (idx > n) forward.push_back({lineno, idx});
        poly.push_back(static_cast<std::size_t>(idx > 0 ? idx - 1 : n + idx));
      }
      soup.add(poly.data(), poly.data() + poly.size(), static_cast<long>(lineno));
    } else if (key == "l" || key == "p") {
      bad(std::string(key == "l" ? "a polyline ('l')" : "points ('p')") +
          ": grft reads surfaces (f lines) only; remove the line and point elements or export the surface");
    } else if (key == "curv" || key == "curv2" || key == "surf" || key == "cstype") {
      bad("free-form geometry ('" + key + "'): export the surface as triangles or polygons");
    } else if (key != "vt" && key != "vn" && key != "vp" && key != "g" && key != "o" && key != "s" && key != "usemtl" &&
               key != "mtllib") {
      bad("unknown statement '" + key + "'");
    }
  }
  if (soup.points.empty()) {
    lineno = 0;
    bad("no vertices (v lines)");
  }
  for (const Pending& f : forward)
    if (f.index > static_cast<long long>(soup.points.size())) {
      lineno = f.line;
      bad("face index " + std::to_string(f.index) + ", but the file has " + std::to_string(soup.points.size()) +
          " vertices");
    }
  if (soup.polygons() == 0) {
    lineno = 0;
    bad(std::to_string(soup.points.size()) + " vertices but no faces (f lines)");
  }
}

// STL, read by grft: binary when the size is 84 + 50 n for the n in its header, else ASCII
// ('solid', then facets of 'facet normal', 'outer loop', three 'vertex x y z', 'endloop',
// 'endfacet'; the normals are ignored, the winding is what counts). Each facet's three points
// are its own; equal points are welded later. Origin: the facet's number (binary) or the line
// of its 'facet' (ASCII).
void read_stl(const std::string& path, Soup& soup) {
  const std::string data = slurp(path);
  if (data.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, data.data() + 80, 4);
    if (data.size() == 84 + 50 * static_cast<std::uint64_t>(n)) {
      soup.points.reserve(3 * static_cast<std::size_t>(n));
      soup.index.reserve(3 * static_cast<std::size_t>(n));
      soup.start.reserve(static_cast<std::size_t>(n) + 1);
      soup.origin.reserve(n);
      for (std::uint32_t f = 0; f < n; ++f) {
        const char* rec = data.data() + 84 + 50 * static_cast<std::size_t>(f) + 12;
        const std::size_t base = soup.points.size();
        for (int k = 0; k < 3; ++k) {
          float c[3];
          std::memcpy(c, rec + 12 * k, 12);
          soup.points.emplace_back(c[0], c[1], c[2]);
        }
        const std::size_t tri[3] = {base, base + 1, base + 2};
        soup.add(tri, tri + 3, static_cast<long>(f + 1));
      }
      return;
    }
  }
  std::size_t lineno = 0;
  const auto bad = [&](const std::string& what) {
    throw InputError(path + (lineno ? ":" + std::to_string(lineno) : std::string()) + ": not a valid stl file (" +
                     what + ")");
  };
  if (data.find('\0') != std::string::npos)
    bad("binary STL must be 84 + 50 n bytes for the n triangles its header announces; this file is neither that nor "
        "ASCII");
  std::istringstream s(data);
  std::string line;
  bool solid = false, in_facet = false, in_loop = false;
  long facet_line = 0;
  std::vector<std::size_t> loop;
  while (std::getline(s, line)) {
    ++lineno;
    std::istringstream ts(line);
    std::string key;
    if (!(ts >> key)) continue;
    for (char& c : key) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (!solid) {
      if (key != "solid") bad("an ASCII STL starts with 'solid'");
      solid = true;
    } else if (key == "facet") {
      if (in_facet) bad("'facet' inside a facet (missing 'endfacet')");
      in_facet = true;
      facet_line = static_cast<long>(lineno);
    } else if (key == "outer") {
      if (!in_facet || in_loop) bad("'outer loop' outside a facet");
      in_loop = true;
      loop.clear();
    } else if (key == "vertex") {
      if (!in_loop) bad("'vertex' outside 'outer loop'");
      std::string w[3], extra;
      double c[3];
      if (!(ts >> w[0] >> w[1] >> w[2]) || (ts >> extra)) bad("a vertex line must be 'vertex x y z'");
      for (int k = 0; k < 3; ++k)
        if (!parse_double(w[k], c[k]) || !std::isfinite(c[k])) bad("coordinate '" + w[k] + "' is not a finite number");
      loop.push_back(soup.points.size());
      soup.points.emplace_back(c[0], c[1], c[2]);
    } else if (key == "endloop") {
      if (!in_loop) bad("'endloop' without 'outer loop'");
      if (loop.size() < 3) bad("a facet needs at least 3 vertices");
      in_loop = false;
    } else if (key == "endfacet") {
      if (!in_facet || in_loop) bad("'endfacet' without a closed loop");
      soup.add(loop.data(), loop.data() + loop.size(), facet_line);
      in_facet = false;
    } else if (key == "endsolid") {
      if (in_facet) bad("'endsolid' inside a facet");
      solid = false;  // a file may hold several solids
    } else {
      bad("unknown keyword '" + key + "'");
    }
  }
  if (in_facet) bad("the file ends inside a facet");
  if (soup.polygons() == 0) {
    lineno = 0;
    bad("no facets");
  }
}

std::string extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string e = dot == std::string::npos ? "" : path.substr(dot + 1);
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

}  // namespace grft::mesh::detail
