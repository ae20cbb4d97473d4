#pragma once
// The text format shared by grft's tables (plate tables, generic tables; docs/model.md): first
// `# key: value` metadata lines (other `#` lines are comments), then one column header, then
// comma-separated rows of finite numbers. Internal to the library.
#include <functional>
#include <string>
#include <vector>

#include "grft/media/plate_table.hpp"

namespace grft::detail {

struct CsvRow {
  int line = 0;               ///< 1-based line in the text
  std::vector<double> values;  ///< one per header column, all finite
};

struct CsvDocument {
  TableMetadata meta;
  std::vector<std::string> header;
  std::vector<CsvRow> rows;
};

/// [A-Za-z0-9_.-]+: what a metadata key may be.
bool valid_metadata_key(const std::string& k);

/// Splits one line at commas and trims the cells.
std::vector<std::string> split_csv(const std::string& line);

/// Parses `text`. `header_ok(cells)` decides whether a line is the expected header; if the first
/// non-metadata line is not, the error says `expected_header`. Errors are InputError
/// "<name>:<line>: <problem>" (a metadata line after the header, a key given twice, a header
/// missing, a row of the wrong width, a cell that is not a finite number).
CsvDocument parse_table_csv(const std::string& text, const std::string& name,
                            const std::function<bool(const std::vector<std::string>&)>& header_ok,
                            const std::string& expected_header);

}  // namespace grft::detail
