// Scalar time series as a CSV file, e.g. drawbar force and sinkage against time.
//
// Header: `time_s,<name>_<unit>,...` (one column per add_series() call, in call order).
// Values are written in shortest round-trip form (std::to_chars), so parsing a cell with
// strtod gives back the exact double; non-finite values appear as nan / inf / -inf.
//
// Rows are buffered and written as whole lines every rows_per_flush() rows, on flush(),
// close() and destruction, each block followed by fflush, so a process that dies leaves
// only complete lines (losing at most the rows since the last block).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace furrow::io {

class CsvSeries {
 public:
  /// Default number of rows buffered before each write + fflush.
  static constexpr std::size_t kDefaultRowsPerFlush = 100;

  /// Creates (truncates) `path`, creating missing parent directories. Throws
  /// std::runtime_error naming the file if it cannot be opened.
  explicit CsvSeries(std::filesystem::path path);

  /// Where the file stands: rows written and its size, B (after flush()), for checkpoints.
  struct Cursor {
    std::uint64_t rows = 0;
    std::uint64_t bytes = 0;
  };
  /// Flushes, then the cursor.
  [[nodiscard]] Cursor cursor();
  /// Continues a file an earlier process wrote up to `at` (a checkpoint's cursor): what it
  /// wrote after that is cut off, and rows append from there. Register the same columns with
  /// add_series() as the first time; the header is not written again. Throws
  /// std::runtime_error naming the file if it is missing or shorter than `at`.
  static CsvSeries resume(std::filesystem::path path, Cursor at);
  ~CsvSeries();  ///< Writes buffered rows and closes; reports errors to stderr.

  CsvSeries(CsvSeries&&) noexcept = default;
  CsvSeries& operator=(CsvSeries&& other) noexcept;
  CsvSeries(const CsvSeries&) = delete;
  CsvSeries& operator=(const CsvSeries&) = delete;

  /// Registers column `<name>_<unit>` (unit e.g. "N", "m/s", "1" for dimensionless). Only
  /// before the first append_row(); name and unit must be non-empty and contain none of
  /// , " CR LF. Throws std::logic_error / std::invalid_argument otherwise.
  void add_series(const std::string& name, const std::string& unit);

  /// Appends one row: `time_s` in s, then `values` in the registered order and units.
  /// Writes the header first if not written yet.
  void append_row(double time_s, std::span<const double> values);

  /// Writes the header (if not yet) and buffered rows, then fflush.
  void flush();
  /// flush() and close the file; throws std::runtime_error on failure. Idempotent.
  void close();

  /// Rows buffered before each write + fflush (>= 1).
  void set_rows_per_flush(std::size_t rows);
  [[nodiscard]] std::size_t rows_per_flush() const { return rows_per_flush_; }

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] std::size_t row_count() const { return rows_; }  ///< rows appended

 private:
  struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };

  CsvSeries() = default;
  void write_out();
  void close_noexcept() noexcept;

  std::filesystem::path path_;
  std::unique_ptr<std::FILE, FileCloser> file_;
  std::vector<std::string> columns_;  // "<name>_<unit>"
  std::string buffer_;                // complete lines not yet handed to the OS
  bool header_written_ = false;
  bool resumed_ = false;  // add_series() re-registers the columns of a resumed file
  std::size_t rows_ = 0;
  std::size_t buffered_rows_ = 0;
  std::size_t rows_per_flush_ = kDefaultRowsPerFlush;
};

}  // namespace furrow::io
