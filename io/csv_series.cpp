#include "io/csv_series.h"

#include <array>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace furrow::io {
namespace {

void append_number(std::string& out, double value) {
  std::array<char, 32> buf{};
  const auto result = std::to_chars(buf.data(), buf.data() + buf.size(), value);
  out.append(buf.data(), result.ptr);
}

bool valid_header_part(const std::string& s) {
  return !s.empty() && s.find_first_of(",\"\r\n") == std::string::npos;
}

}  // namespace

CsvSeries::CsvSeries(std::filesystem::path path) : path_(std::move(path)) {
  if (path_.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(path_.parent_path(), ec);
    if (ec) {
      throw std::runtime_error("CSV output '" + path_.string() +
                               "': cannot create directory: " + ec.message());
    }
  }
  file_.reset(std::fopen(path_.c_str(), "wb"));
  if (file_ == nullptr) {
    throw std::runtime_error("CSV output '" + path_.string() +
                             "': cannot open: " + std::strerror(errno));
  }
}

CsvSeries::~CsvSeries() { close_noexcept(); }

CsvSeries::Cursor CsvSeries::cursor() {
  flush();
  const long at = std::ftell(file_.get());
  if (at < 0)
    throw std::runtime_error("CSV output '" + path_.string() + "': " + std::strerror(errno));
  return {rows_, static_cast<std::uint64_t>(at)};
}

CsvSeries CsvSeries::resume(std::filesystem::path path, Cursor at) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || size < at.bytes)
    throw std::runtime_error("CSV output '" + path.string() + "': cannot resume at byte " +
                             std::to_string(at.bytes) + " (" +
                             (ec ? ec.message() : "the file has " + std::to_string(size)) +
                             "): it was removed or changed after the checkpoint");
  std::filesystem::resize_file(path, at.bytes, ec);
  if (ec)
    throw std::runtime_error("CSV output '" + path.string() +
                             "': cannot cut to the checkpoint: " + ec.message());
  CsvSeries s;
  s.path_ = std::move(path);
  s.file_.reset(std::fopen(s.path_.c_str(), "ab"));
  if (s.file_ == nullptr)
    throw std::runtime_error("CSV output '" + s.path_.string() +
                             "': cannot open: " + std::strerror(errno));
  s.header_written_ = at.bytes > 0;
  s.resumed_ = true;
  s.rows_ = at.rows;
  return s;
}

CsvSeries& CsvSeries::operator=(CsvSeries&& other) noexcept {
  if (this != &other) {
    close_noexcept();  // the default would drop our buffered rows
    path_ = std::move(other.path_);
    file_ = std::move(other.file_);
    columns_ = std::move(other.columns_);
    buffer_ = std::exchange(other.buffer_, {});
    header_written_ = other.header_written_;
    resumed_ = other.resumed_;
    rows_ = other.rows_;
    buffered_rows_ = std::exchange(other.buffered_rows_, 0);
    rows_per_flush_ = other.rows_per_flush_;
  }
  return *this;
}

void CsvSeries::add_series(const std::string& name, const std::string& unit) {
  if (!resumed_ && (rows_ > 0 || header_written_)) {
    throw std::logic_error("CsvSeries::add_series('" + name + "') after the header of '" +
                           path_.string() + "' was written");
  }
  if (!valid_header_part(name) || !valid_header_part(unit)) {
    throw std::invalid_argument("CsvSeries::add_series: invalid name '" + name + "' or unit '" +
                                unit + "'");
  }
  columns_.push_back(name + "_" + unit);
}

void CsvSeries::append_row(double time_s, std::span<const double> values) {
  if (file_ == nullptr) {
    throw std::logic_error("CSV output '" + path_.string() + "' is closed");
  }
  if (values.size() != columns_.size()) {
    throw std::invalid_argument("CsvSeries::append_row: got " + std::to_string(values.size()) +
                                " values for " + std::to_string(columns_.size()) + " series in '" +
                                path_.string() + "'");
  }
  append_number(buffer_, time_s);
  for (const double v : values) {
    buffer_ += ',';
    append_number(buffer_, v);
  }
  buffer_ += '\n';
  ++rows_;
  if (++buffered_rows_ >= rows_per_flush_) write_out();
}

void CsvSeries::flush() {
  if (file_ == nullptr) {
    throw std::logic_error("CSV output '" + path_.string() + "' is closed");
  }
  write_out();
}

void CsvSeries::close() {
  if (file_ == nullptr) return;
  write_out();
  std::FILE* f = file_.release();
  if (std::fclose(f) != 0) {
    throw std::runtime_error("CSV output '" + path_.string() +
                             "': close failed: " + std::strerror(errno));
  }
}

void CsvSeries::set_rows_per_flush(std::size_t rows) {
  if (rows == 0) throw std::invalid_argument("CsvSeries::set_rows_per_flush: need >= 1");
  rows_per_flush_ = rows;
}

void CsvSeries::write_out() {
  if (!header_written_) {
    std::string header = "time_s";
    for (const auto& c : columns_) header += "," + c;
    header += '\n';
    buffer_.insert(0, header);
    header_written_ = true;
  }
  if (!buffer_.empty() &&
      std::fwrite(buffer_.data(), 1, buffer_.size(), file_.get()) != buffer_.size()) {
    throw std::runtime_error("CSV output '" + path_.string() +
                             "': write failed: " + std::strerror(errno));
  }
  buffer_.clear();
  buffered_rows_ = 0;
  if (std::fflush(file_.get()) != 0) {
    throw std::runtime_error("CSV output '" + path_.string() +
                             "': flush failed: " + std::strerror(errno));
  }
}

void CsvSeries::close_noexcept() noexcept {
  try {
    close();
  } catch (const std::exception& e) {
    std::cerr << "furrow::io::CsvSeries: " << e.what() << '\n';
  }
}

}  // namespace furrow::io
