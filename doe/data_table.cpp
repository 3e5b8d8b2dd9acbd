#include "doe/data_table.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <system_error>

namespace furrow::doe {

namespace {

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(std::string_view line, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto pos = line.find(sep, start);
    out.emplace_back(trim(line.substr(start, pos == std::string_view::npos ? pos : pos - start)));
    if (pos == std::string_view::npos) break;
    start = pos + 1;
  }
  return out;
}

// A finite number taking the whole cell (from_chars: locale-independent, no leading '+').
std::optional<double> parse_number(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace

DataTable::DataTable(std::string source, std::vector<DataColumn> columns,
                     std::vector<std::size_t> lines)
    : source_(std::move(source)), columns_(std::move(columns)), lines_(std::move(lines)) {}

std::optional<std::size_t> DataTable::find(std::string_view name) const {
  for (std::size_t i = 0; i < columns_.size(); ++i)
    if (columns_[i].name == name) return i;
  return std::nullopt;
}

std::vector<std::string> DataTable::names() const {
  std::vector<std::string> n;
  for (const DataColumn& c : columns_) n.push_back(c.name);
  return n;
}

const std::vector<double>& DataTable::numeric(std::string_view name) const {
  const auto i = find(name);
  if (!i) {
    std::string present;
    for (const DataColumn& c : columns_) present += (present.empty() ? "" : ", ") + c.name;
    throw DataTableError(source_ + ": no column '" + std::string(name) + "' (columns: " + present +
                         ")");
  }
  const DataColumn& c = columns_[*i];
  if (!c.numeric)
    throw DataTableError(source_ + ":" + std::to_string(c.bad_line) + ": column '" + c.name +
                         "': '" + c.bad_value + "' is not a number (expected a finite number)");
  return c.values;
}

DataTable parse_data_table(std::string_view text, const std::string& source) {
  std::vector<DataColumn> columns;
  std::vector<std::size_t> lines;
  char sep = '\t';
  std::size_t line_no = 0;
  std::size_t start = 0;
  bool have_header = false;
  while (start <= text.size()) {
    auto end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(start, end - start);
    start = end + 1;
    ++line_no;
    const std::string_view t = trim(line);
    if (t.empty() || t.front() == '#') {
      if (end == text.size()) break;
      continue;
    }
    if (!have_header) {
      sep = t.find('\t') != std::string_view::npos ? '\t' : ',';
      for (std::string& name : split(t, sep)) {
        if (name.empty())
          throw DataTableError(source + ":" + std::to_string(line_no) + ": header column " +
                               std::to_string(columns.size() + 1) + " has no name");
        for (const DataColumn& c : columns)
          if (c.name == name)
            throw DataTableError(source + ":" + std::to_string(line_no) + ": header column '" +
                                 name + "' appears twice");
        DataColumn c;
        c.name = std::move(name);
        c.numeric = true;
        columns.push_back(std::move(c));
      }
      have_header = true;
    } else {
      // Split the untrimmed line: a trailing tab is an empty last cell, not padding.
      std::string_view raw = line;
      if (!raw.empty() && raw.back() == '\r') raw.remove_suffix(1);
      std::vector<std::string> fields = split(raw, sep);
      if (fields.size() != columns.size())
        throw DataTableError(source + ":" + std::to_string(line_no) + ": " +
                             std::to_string(fields.size()) + " fields, expected " +
                             std::to_string(columns.size()) + " (one per header column, " +
                             (sep == '\t' ? "tab" : "comma") + "-separated)");
      for (std::size_t j = 0; j < fields.size(); ++j) {
        DataColumn& c = columns[j];
        if (fields[j].empty())
          throw DataTableError(source + ":" + std::to_string(line_no) + ": column '" + c.name +
                               "': empty cell (every cell needs a value)");
        const auto v = parse_number(fields[j]);
        if (c.numeric && !v) {
          c.numeric = false;
          c.bad_value = fields[j];
          c.bad_line = line_no;
        }
        if (v) c.values.push_back(*v);
        c.cells.push_back(std::move(fields[j]));
      }
      lines.push_back(line_no);
    }
    if (end == text.size()) break;
  }
  if (!have_header) throw DataTableError(source + ": empty table (no header row)");
  if (lines.empty()) throw DataTableError(source + ": the table has a header but no data rows");
  for (DataColumn& c : columns)
    if (!c.numeric) c.values.clear();
  return DataTable(source, std::move(columns), std::move(lines));
}

DataTable read_data_table(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataTableError(path + ": cannot open the data table");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_data_table(ss.str(), path);
}

}  // namespace furrow::doe
