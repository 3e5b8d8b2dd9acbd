// A table of runs read from a TSV or CSV file with a header row: named columns, numeric
// where every cell parses as a finite number. The DOE fit, optimisation and steepest-path
// commands read their data through it.
#pragma once

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace furrow::doe {

/// Bad table input; the message names the file, the line, the column and the value.
class DataTableError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One column: its header, the cells as text and, when every cell is a finite number,
/// their values.
struct DataColumn {
  std::string name;
  std::vector<std::string> cells;
  std::vector<double> values;  ///< same length as cells when numeric, else empty
  bool numeric = false;
  /// Non-numeric columns: the first cell that is not a number, and its file line (1-based).
  std::string bad_value;
  std::size_t bad_line = 0;
};

class DataTable {
 public:
  /// `source` names the table in messages (the file path).
  DataTable(std::string source, std::vector<DataColumn> columns, std::vector<std::size_t> lines);

  [[nodiscard]] const std::string& source() const { return source_; }
  [[nodiscard]] std::size_t rows() const { return lines_.size(); }
  [[nodiscard]] const std::vector<DataColumn>& columns() const { return columns_; }
  /// File line (1-based) of data row `row` (0-based).
  [[nodiscard]] std::size_t line_of(std::size_t row) const { return lines_.at(row); }
  /// Index of the column with this header, if any.
  [[nodiscard]] std::optional<std::size_t> find(std::string_view name) const;
  /// The numeric values of a column. DataTableError naming the file and the columns present
  /// if there is no such column, or the file, line, column and cell if a cell is not a number.
  [[nodiscard]] const std::vector<double>& numeric(std::string_view name) const;
  /// Headers of the columns, in file order.
  [[nodiscard]] std::vector<std::string> names() const;

 private:
  std::string source_;
  std::vector<DataColumn> columns_;
  std::vector<std::size_t> lines_;
};

/// Parses a table: the first non-blank line that is not a comment ('#') is the header;
/// fields are separated by tabs if the header has a tab, else by commas; surrounding spaces
/// are trimmed; blank and '#' lines are skipped. DataTableError (naming `source` and the line)
/// for an empty or repeated header, a row with the wrong number of fields, an empty cell, or
/// no data rows.
DataTable parse_data_table(std::string_view text, const std::string& source);
/// Reads and parses a file; DataTableError naming it if it cannot be read.
DataTable read_data_table(const std::string& path);

}  // namespace furrow::doe
