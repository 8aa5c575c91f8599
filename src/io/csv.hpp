// CSV cells as RFC 4180 has them: a cell holding a comma, a quote or a line break is quoted, its
// quotes doubled. One writer and one reader for every CSV undex writes and reads back.
#pragma once
#include <string>
#include <vector>

namespace undex::io {

// `text` as one CSV cell (quoted only where it must be).
inline std::string csvCell(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out(1, '"');
  for (char c : text) {
    out += c;
    if (c == '"') out += c;  // quotes are doubled
  }
  out += '"';
  return out;
}

// One CSV line split into its cells, quotes undone; an empty line has no cells, a trailing comma
// gives a trailing empty cell.
inline std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  if (line.empty()) return cells;
  cells.emplace_back();
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      cells.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  return cells;
}

}  // namespace undex::io
