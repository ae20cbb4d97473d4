#include "table_csv.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "grft/error.hpp"
#include "grft/io.hpp"

namespace grft::detail {

bool valid_metadata_key(const std::string& k) {
  return !k.empty() && std::all_of(k.begin(), k.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-';
  });
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(trim(cur));
  return out;
}

CsvDocument parse_table_csv(const std::string& text, const std::string& name,
                            const std::function<bool(const std::vector<std::string>&)>& header_ok,
                            const std::string& expected_header) {
  CsvDocument doc;
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  bool header_seen = false;
  const auto fail = [&](const std::string& what) {
    throw InputError(name + ":" + std::to_string(lineno) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++lineno;
    const std::string t = trim(line);
    if (t.empty()) continue;
    if (t[0] == '#') {
      if (header_seen) fail("metadata line after the column header; put all '# key: value' lines first");
      const std::string body = trim(t.substr(1));
      const auto colon = body.find(':');
      if (colon == std::string::npos) continue;  // a plain comment
      const std::string key = trim(body.substr(0, colon));
      if (!valid_metadata_key(key)) continue;  // free-text comment containing a colon
      if (doc.meta.has(key)) fail("metadata key '" + key + "' is given twice");
      doc.meta.set(key, trim(body.substr(colon + 1)));
      continue;
    }
    auto cells = split_csv(t);
    if (!header_seen) {
      if (!header_ok(cells)) fail("expected the header " + expected_header + ", got '" + t + "'");
      header_seen = true;
      doc.header = std::move(cells);
      continue;
    }
    const std::size_t ncols = doc.header.size();
    if (cells.size() != ncols)
      fail("expected " + std::to_string(ncols) + " comma-separated values, got " + std::to_string(cells.size()));
    CsvRow row;
    row.line = lineno;
    row.values.resize(ncols);
    for (std::size_t c = 0; c < ncols; ++c) {
      if (!parse_double(cells[c], row.values[c]))
        fail("'" + cells[c] + "' is not a number (column " + std::to_string(c + 1) + ")");
      if (!std::isfinite(row.values[c]))
        fail("'" + cells[c] + "' is not a finite number (column " + std::to_string(c + 1) + ")");
    }
    doc.rows.push_back(std::move(row));
  }
  if (!header_seen) throw InputError(name + ": no column header " + expected_header + " found");
  return doc;
}

}  // namespace grft::detail
