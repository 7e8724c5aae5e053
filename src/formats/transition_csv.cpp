#include "safeset/formats/transition_csv.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "safeset/core/error.hpp"
#include "safeset/formats/spec_node.hpp"

namespace safeset {

namespace {

enum class ColumnKind { State, Input, NextState };

struct Column {
  ColumnKind kind;
  Index index;  // 0-based
};

std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return std::string(s.substr(first, last - first + 1));
}

std::vector<std::string> splitFields(std::string_view line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

// "x3" -> State 2, "u1" -> Input 0, "x2_next" -> NextState 1; false otherwise.
bool parseColumnName(const std::string& name, Column& column) {
  if (name.size() < 2 || (name[0] != 'x' && name[0] != 'u')) return false;
  std::string_view digits(name);
  digits.remove_prefix(1);
  ColumnKind kind = name[0] == 'x' ? ColumnKind::State : ColumnKind::Input;
  constexpr std::string_view kNext = "_next";
  if (kind == ColumnKind::State && digits.size() > kNext.size() && digits.ends_with(kNext)) {
    digits.remove_suffix(kNext.size());
    kind = ColumnKind::NextState;
  }
  if (digits.empty() || digits[0] == '0') return false;
  long value = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec != std::errc() || end != digits.data() + digits.size() || value < 1 || value > 100000) return false;
  column = {kind, static_cast<Index>(value - 1)};
  return true;
}

const char* kindName(ColumnKind kind) {
  switch (kind) {
    case ColumnKind::State: return "x";
    case ColumnKind::Input: return "u";
    case ColumnKind::NextState: return "x_next";
  }
  return "?";
}

std::string columnName(ColumnKind kind, Index index) {
  const std::string i = std::to_string(index + 1);
  return kind == ColumnKind::NextState ? "x" + i + "_next" : std::string(kindName(kind)) + i;
}

// Highest index + 1 of a kind; every lower index must be present.
Index countColumns(const std::map<std::pair<int, Index>, std::size_t>& seen, ColumnKind kind,
                   const std::string& prefix) {
  Index count = 0;
  for (const auto& [key, position] : seen) {
    if (key.first == static_cast<int>(kind)) count = std::max(count, key.second + 1);
  }
  for (Index i = 0; i < count; ++i) {
    if (!seen.contains({static_cast<int>(kind), i})) {
      throw Error(ErrorCode::InvalidInput, prefix + "missing column " + columnName(kind, i) + " (have " +
                                               columnName(kind, count - 1) + ")");
    }
  }
  return count;
}

}  // namespace

TransitionData parseTransitionCsv(const std::string& text, std::string_view source) {
  const std::string src(source);
  std::vector<std::pair<std::size_t, std::string>> lines;  // (line number, text), non-empty
  std::size_t start = 0, number = 0;
  while (start <= text.size()) {
    const auto end = text.find('\n', start);
    const std::string line = text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    ++number;
    if (!trim(line).empty()) lines.emplace_back(number, line);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  require(!lines.empty(), src + ": empty file, expected a header line x1,..,u1,..,x1_next,..");
  const std::string header_prefix = src + ": line " + std::to_string(lines[0].first) + ": ";
  const std::vector<std::string> names = splitFields(lines[0].second);
  std::vector<Column> columns;
  std::map<std::pair<int, Index>, std::size_t> seen;
  for (std::size_t c = 0; c < names.size(); ++c) {
    Column column{};
    if (!parseColumnName(names[c], column)) {
      throw Error(ErrorCode::InvalidInput, header_prefix + "header field " + std::to_string(c + 1) + " '" + names[c] +
                                               "' is not a column name (x<i>, u<i> or x<i>_next, i = 1, 2, ..)");
    }
    const auto key = std::make_pair(static_cast<int>(column.kind), column.index);
    if (!seen.emplace(key, c).second) {
      throw Error(ErrorCode::InvalidInput, header_prefix + "duplicate column " + names[c]);
    }
    columns.push_back(column);
  }
  const Index nx = countColumns(seen, ColumnKind::State, header_prefix);
  const Index nu = countColumns(seen, ColumnKind::Input, header_prefix);
  const Index nx_next = countColumns(seen, ColumnKind::NextState, header_prefix);
  require(nx >= 1, header_prefix + "no state columns x1, x2, ..");
  require(nu >= 1, header_prefix + "no input columns u1, u2, ..");
  require(nx_next >= nx, header_prefix + "missing column " + columnName(ColumnKind::NextState, nx_next));
  require(nx_next <= nx, header_prefix + "column " + columnName(ColumnKind::NextState, nx) + " has no state column " +
                             columnName(ColumnKind::State, nx));
  const Index N = static_cast<Index>(lines.size()) - 1;
  require(N >= 1, src + ": no samples after the header");

  TransitionData data{Matrix(nx, N), Matrix(nu, N), Matrix(nx, N)};
  for (Index k = 0; k < N; ++k) {
    const auto& [line_number, line] = lines[static_cast<std::size_t>(k + 1)];
    const std::string prefix = src + ": line " + std::to_string(line_number) + ": ";
    const std::vector<std::string> fields = splitFields(line);
    require(fields.size() == columns.size(), prefix + "has " + std::to_string(fields.size()) +
                                                 " fields, the header has " + std::to_string(columns.size()));
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const std::string& field = fields[c];
      double value = 0.0;
      const char* first = field.data();
      if (!field.empty() && field[0] == '+') ++first;
      const auto [end, ec] = std::from_chars(first, field.data() + field.size(), value);
      const bool number_ok = !field.empty() && ec == std::errc() && end == field.data() + field.size();
      if (!number_ok || !std::isfinite(value)) {
        throw Error(ErrorCode::InvalidInput, prefix + "column " + names[c] + ": '" + field + "' is not a finite number");
      }
      const Column& column = columns[c];
      Matrix& target = column.kind == ColumnKind::State ? data.x : column.kind == ColumnKind::Input ? data.u : data.x_next;
      target(column.index, k) = value;
    }
  }
  return data;
}

TransitionData loadTransitionCsv(const std::string& path) { return parseTransitionCsv(readTextFile(path), path); }

std::string transitionCsv(const TransitionData& data) {
  std::string out;
  std::vector<std::string> header;
  for (Index i = 0; i < data.nx(); ++i) header.push_back(columnName(ColumnKind::State, i));
  for (Index i = 0; i < data.nu(); ++i) header.push_back(columnName(ColumnKind::Input, i));
  for (Index i = 0; i < data.nx(); ++i) header.push_back(columnName(ColumnKind::NextState, i));
  for (std::size_t c = 0; c < header.size(); ++c) out += (c ? "," : "") + header[c];
  out += "\n";
  char buffer[40];
  for (Index k = 0; k < data.numSamples(); ++k) {
    bool first = true;
    for (const Matrix* m : {&data.x, &data.u, &data.x_next}) {
      for (Index i = 0; i < m->rows(); ++i) {
        std::snprintf(buffer, sizeof buffer, "%s%.17g", first ? "" : ",", (*m)(i, k));
        out += buffer;
        first = false;
      }
    }
    out += "\n";
  }
  return out;
}

}  // namespace safeset
