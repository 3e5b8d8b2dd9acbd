#include "io/hdf5_output.h"

#include "io/hdf5_handle.h"

#include <hdf5.h>

#include <array>
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <utility>
#include <vector>

namespace furrow::io {
namespace {

using detail::Handle;
using detail::last_hdf5_error;
using detail::QuietHdf5Errors;

constexpr int kFormatVersion = 1;
// 1024 doubles = 8 KiB per chunk: small enough that a block of rows rewrites little,
// large enough that a long run does not create millions of chunks.
constexpr hsize_t kSeriesChunk = 1024;

std::vector<double> pack_vec3(const std::vector<dem::Vec3>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const auto& x : v) out.insert(out.end(), {x.x(), x.y(), x.z()});
  return out;
}

std::vector<double> pack_quat_wxyz(const std::vector<dem::Quat>& q) {
  std::vector<double> out;
  out.reserve(4 * q.size());
  for (const auto& x : q) out.insert(out.end(), {x.w(), x.x(), x.y(), x.z()});
  return out;
}

}  // namespace

struct Hdf5Output::Impl {
  std::filesystem::path path;
  Handle file;
  Handle string_type;  // variable-length UTF-8 string, shared by all string writes
  std::size_t snapshots = 0;
  std::vector<std::string> series_names;
  std::vector<Handle> series;                // [0] is /timeseries/time, then one per add_series()
  std::vector<std::vector<double>> pending;  // buffered rows, column-major like `series`
  hsize_t rows_on_disk = 0;
  std::size_t rows_appended = 0;
  std::size_t rows_at_open = 0;  // rows already in a resumed file
  bool resumed = false;          // add_series() reopens existing series
  std::size_t rows_per_flush = kDefaultRowsPerFlush;

  explicit Impl(std::filesystem::path p) : path(std::move(p)) {}
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl() {
    try {
      close();
    } catch (const std::exception& e) {
      // Destructors must not throw; losing the tail of a result silently would be worse.
      std::cerr << "furrow::io::Hdf5Output: " << e.what() << '\n';
    }
  }

  [[noreturn]] void fail(const std::string& what) const {
    std::string message = "HDF5 output '" + path.string() + "': " + what + " failed";
    if (const std::string detail = last_hdf5_error(); !detail.empty()) {
      message += " (" + detail + ")";
    }
    throw std::runtime_error(message);
  }
  hid_t check(hid_t id, const std::string& what) const {
    if (id < 0) fail(what);
    return id;
  }
  void check_status(herr_t status, const std::string& what) const {
    if (status < 0) fail(what);
  }
  void require_open() const {
    if (!file.valid()) {
      throw std::logic_error("HDF5 output '" + path.string() + "' is already closed");
    }
  }

  void set_string_attribute(hid_t object, const std::string& name, std::string_view value) {
    const std::string text(value);  // vlen strings need a NUL terminator
    const char* ptr = text.c_str();
    delete_attribute_if_present(object, name);
    Handle space(check(H5Screate(H5S_SCALAR), "creating scalar dataspace"), H5Sclose);
    Handle attr(check(H5Acreate2(object, name.c_str(), string_type.get(), space.get(), H5P_DEFAULT,
                                 H5P_DEFAULT),
                      "creating attribute '" + name + "'"),
                H5Aclose);
    check_status(H5Awrite(attr.get(), string_type.get(), &ptr), "writing attribute '" + name + "'");
  }

  template <typename T>
  void set_scalar_attribute(hid_t object, const std::string& name, hid_t file_type, hid_t mem_type,
                            T value) {
    delete_attribute_if_present(object, name);
    Handle space(check(H5Screate(H5S_SCALAR), "creating scalar dataspace"), H5Sclose);
    Handle attr(
        check(H5Acreate2(object, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
              "creating attribute '" + name + "'"),
        H5Aclose);
    check_status(H5Awrite(attr.get(), mem_type, &value), "writing attribute '" + name + "'");
  }

  void delete_attribute_if_present(hid_t object, const std::string& name) {
    const htri_t exists = H5Aexists(object, name.c_str());
    check_status(exists, "checking attribute '" + name + "'");
    if (exists > 0) check_status(H5Adelete(object, name.c_str()), "deleting '" + name + "'");
  }

  void write_string_dataset(const std::string& name, std::string_view value) {
    const htri_t exists = H5Lexists(file.get(), name.c_str(), H5P_DEFAULT);
    check_status(exists, "checking '" + name + "'");
    // Unlinking leaves the old bytes in the file (HDF5 does not reclaim them); fine for
    // the rare replacement of a small text.
    if (exists > 0) {
      check_status(H5Ldelete(file.get(), name.c_str(), H5P_DEFAULT), "deleting '" + name + "'");
    }
    const std::string text(value);
    const char* ptr = text.c_str();
    Handle space(check(H5Screate(H5S_SCALAR), "creating scalar dataspace"), H5Sclose);
    Handle dset(check(H5Dcreate2(file.get(), name.c_str(), string_type.get(), space.get(),
                                 H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                      "creating dataset '" + name + "'"),
                H5Dclose);
    check_status(H5Dwrite(dset.get(), string_type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &ptr),
                 "writing dataset '" + name + "'");
  }

  // rows×cols (cols == 0 means 1-D of length rows) dataset with a units attribute.
  void write_array(hid_t group, const std::string& name, const void* data, hsize_t rows,
                   hsize_t cols, hid_t file_type, hid_t mem_type, std::string_view units) {
    const std::array<hsize_t, 2> dims{rows, cols};
    const int rank = cols == 0 ? 1 : 2;
    Handle space(check(H5Screate_simple(rank, dims.data(), nullptr), "creating dataspace"),
                 H5Sclose);
    Handle dset(check(H5Dcreate2(group, name.c_str(), file_type, space.get(), H5P_DEFAULT,
                                 H5P_DEFAULT, H5P_DEFAULT),
                      "creating dataset '" + name + "'"),
                H5Dclose);
    // An empty vector may hand out a null pointer, which H5Dwrite rejects.
    if (rows > 0) {
      check_status(H5Dwrite(dset.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
                   "writing dataset '" + name + "'");
    }
    set_string_attribute(dset.get(), "units", units);
  }

  Handle create_series_dataset(const std::string& name, std::string_view units) {
    const hsize_t dims = 0;
    const hsize_t max_dims = H5S_UNLIMITED;
    Handle space(check(H5Screate_simple(1, &dims, &max_dims), "creating dataspace"), H5Sclose);
    Handle dcpl(check(H5Pcreate(H5P_DATASET_CREATE), "creating property list"), H5Pclose);
    check_status(H5Pset_chunk(dcpl.get(), 1, &kSeriesChunk), "setting chunk size");
    const std::string full = "/timeseries/" + name;
    Handle dset(check(H5Dcreate2(file.get(), full.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                                 dcpl.get(), H5P_DEFAULT),
                      "creating dataset '" + full + "'"),
                H5Dclose);
    set_string_attribute(dset.get(), "units", units);
    return dset;
  }

  // A resumed file's series: reopened and cut to the rows of the checkpoint.
  Handle open_series_dataset(const std::string& name) {
    const std::string full = "/timeseries/" + name;
    Handle dset(
        check(H5Dopen2(file.get(), full.c_str(), H5P_DEFAULT), "reopening dataset '" + full + "'"),
        H5Dclose);
    Handle space(check(H5Dget_space(dset.get()), "reading '" + full + "'"), H5Sclose);
    hsize_t dims = 0;
    check_status(H5Sget_simple_extent_dims(space.get(), &dims, nullptr), "reading '" + full + "'");
    if (dims < rows_on_disk)
      throw std::runtime_error("HDF5 output '" + path.string() + "': cannot resume, " + full +
                               " has " + std::to_string(dims) + " rows, the checkpoint " +
                               std::to_string(rows_on_disk));
    check_status(H5Dset_extent(dset.get(), &rows_on_disk), "cutting '" + full + "'");
    return dset;
  }

  // Appends the buffered rows to every series dataset. Does not flush.
  void write_pending_rows() {
    const hsize_t n = pending.empty() ? 0 : pending[0].size();
    if (n == 0) return;
    const hsize_t new_size = rows_on_disk + n;
    for (std::size_t c = 0; c < series.size(); ++c) {
      const hid_t dset = series[c].get();
      const std::string what = "appending rows to series " + std::to_string(c);
      check_status(H5Dset_extent(dset, &new_size), what);
      Handle file_space(check(H5Dget_space(dset), what), H5Sclose);
      check_status(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, &rows_on_disk, nullptr, &n,
                                       nullptr),
                   what);
      Handle mem_space(check(H5Screate_simple(1, &n, nullptr), what), H5Sclose);
      check_status(H5Dwrite(dset, H5T_NATIVE_DOUBLE, mem_space.get(), file_space.get(), H5P_DEFAULT,
                            pending[c].data()),
                   what);
      pending[c].clear();
    }
    rows_on_disk = new_size;
  }

  // Opens the group or dataset at `object_path`, hands its id to f, closes it, flushes.
  template <class F>
  void with_object(const std::string& object_path, F&& f) {
    Handle object(check(H5Oopen(file.get(), object_path.c_str(), H5P_DEFAULT),
                        "opening object '" + object_path + "'"),
                  H5Oclose);
    f(object.get());
    object.reset();
    flush();
  }

  void flush() {
    require_open();
    write_pending_rows();
    check_status(H5Fflush(file.get(), H5F_SCOPE_GLOBAL), "flushing");
  }

  void close() {
    if (!file.valid()) return;
    write_pending_rows();
    check_status(H5Fflush(file.get(), H5F_SCOPE_GLOBAL), "flushing");
    series.clear();
    string_type.reset();
    check_status(file.reset(), "closing");
  }
};

Hdf5Output::Hdf5Output(const std::filesystem::path& path, std::string_view resolved_config_yaml,
                       std::string_view code_version, std::uint64_t seed)
    : impl_(std::make_unique<Impl>(path)) {
  const QuietHdf5Errors quiet;
  Impl& im = *impl_;
  if (path.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(path.parent_path(), ec);
    if (ec) {
      throw std::runtime_error("HDF5 output '" + path.string() +
                               "': cannot create directory: " + ec.message());
    }
  }
  Handle fapl(im.check(H5Pcreate(H5P_FILE_ACCESS), "creating file access list"), H5Pclose);
  // STRONG: closing the file also closes any object id still open, so close() cannot
  // silently leave the file open.
  im.check_status(H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG), "setting close degree");
  im.file = Handle(
      im.check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), "creating file"),
      H5Fclose);
  im.string_type = Handle(im.check(H5Tcopy(H5T_C_S1), "creating string type"), H5Tclose);
  im.check_status(H5Tset_size(im.string_type.get(), H5T_VARIABLE), "creating string type");
  im.check_status(H5Tset_cset(im.string_type.get(), H5T_CSET_UTF8), "creating string type");

  const hid_t root = im.file.get();
  im.set_string_attribute(root, "furrowsim_version", code_version);
  im.set_scalar_attribute(root, "seed", H5T_STD_U64LE, H5T_NATIVE_UINT64, seed);
  im.set_scalar_attribute(root, "format_version", H5T_STD_I32LE, H5T_NATIVE_INT, kFormatVersion);
  im.write_string_dataset("/config", resolved_config_yaml);

  for (const char* group : {"/snapshots", "/timeseries"}) {
    Handle g(im.check(H5Gcreate2(root, group, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                      std::string("creating group '") + group + "'"),
             H5Gclose);
  }
  im.series.push_back(im.create_series_dataset("time", "s"));
  im.pending.emplace_back();
  im.flush();
}

Hdf5Output::Cursor Hdf5Output::cursor() {
  flush();
  return {static_cast<std::uint64_t>(live().rows_appended),
          static_cast<std::uint64_t>(live().snapshots)};
}

Hdf5Output Hdf5Output::resume(const std::filesystem::path& path, Cursor at) {
  Hdf5Output out;
  out.impl_ = std::make_unique<Impl>(path);
  const QuietHdf5Errors quiet;
  Impl& im = *out.impl_;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::runtime_error("HDF5 output '" + path.string() +
                             "': cannot resume, the file is missing");
  Handle fapl(im.check(H5Pcreate(H5P_FILE_ACCESS), "creating file access list"), H5Pclose);
  im.check_status(H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG), "setting close degree");
  im.file = Handle(im.check(H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl.get()), "reopening the file"),
                   H5Fclose);
  im.string_type = Handle(im.check(H5Tcopy(H5T_C_S1), "creating string type"), H5Tclose);
  im.check_status(H5Tset_size(im.string_type.get(), H5T_VARIABLE), "creating string type");
  im.check_status(H5Tset_cset(im.string_type.get(), H5T_CSET_UTF8), "creating string type");
  // Snapshots written after the checkpoint go; the ones before it must all be there.
  auto snapshot_name = [](std::uint64_t k) {
    std::array<char, 32> name{};
    std::snprintf(name.data(), name.size(), "/snapshots/%06llu",
                  static_cast<unsigned long long>(k));
    return std::string(name.data());
  };
  for (std::uint64_t k = 0; k < at.snapshots; ++k)
    if (H5Lexists(im.file.get(), snapshot_name(k).c_str(), H5P_DEFAULT) <= 0)
      throw std::runtime_error("HDF5 output '" + path.string() + "': cannot resume, snapshot " +
                               snapshot_name(k) + " of the checkpoint is missing");
  for (std::uint64_t k = at.snapshots;
       H5Lexists(im.file.get(), snapshot_name(k).c_str(), H5P_DEFAULT) > 0; ++k)
    im.check_status(H5Ldelete(im.file.get(), snapshot_name(k).c_str(), H5P_DEFAULT),
                    "removing " + snapshot_name(k));
  im.snapshots = at.snapshots;
  im.rows_on_disk = at.rows;
  im.rows_appended = im.rows_at_open = at.rows;
  im.resumed = true;
  im.series.push_back(im.open_series_dataset("time"));
  im.pending.emplace_back();
  im.flush();
  return out;
}

Hdf5Output::Impl& Hdf5Output::live() const {
  if (impl_ == nullptr) throw std::logic_error("furrow::io::Hdf5Output used after move");
  return *impl_;
}

Hdf5Output::~Hdf5Output() {
  if (impl_ == nullptr) return;
  const QuietHdf5Errors quiet;
  impl_.reset();
}

Hdf5Output::Hdf5Output(Hdf5Output&&) noexcept = default;

Hdf5Output& Hdf5Output::operator=(Hdf5Output&& other) noexcept {
  if (this != &other) {
    const QuietHdf5Errors quiet;
    impl_ = std::move(other.impl_);
  }
  return *this;
}

void Hdf5Output::write_snapshot(double time_s, const dem::ParticleState& state) {
  Impl& im = live();
  const QuietHdf5Errors quiet;
  im.require_open();
  state.check_consistent();

  std::array<char, 32> name{};
  std::snprintf(name.data(), name.size(), "/snapshots/%06zu", im.snapshots);
  Handle group(
      im.check(H5Gcreate2(im.file.get(), name.data(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
               std::string("creating group '") + name.data() + "'"),
      H5Gclose);
  const hid_t g = group.get();
  im.set_scalar_attribute(g, "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, time_s);
  im.set_string_attribute(g, "time_units", "s");

  const hsize_t n = state.size();
  const auto f64 = H5T_IEEE_F64LE;
  const auto dbl = H5T_NATIVE_DOUBLE;
  im.write_array(g, "position", pack_vec3(state.position).data(), n, 3, f64, dbl, "m");
  im.write_array(g, "velocity", pack_vec3(state.velocity).data(), n, 3, f64, dbl, "m/s");
  im.write_array(g, "angular_velocity", pack_vec3(state.angular_velocity).data(), n, 3, f64, dbl,
                 "rad/s");
  im.write_array(g, "force", pack_vec3(state.force).data(), n, 3, f64, dbl, "N");
  im.write_array(g, "orientation", pack_quat_wxyz(state.orientation).data(), n, 4, f64, dbl, "1");
  {
    Handle dset(im.check(H5Dopen2(g, "orientation", H5P_DEFAULT), "opening orientation"), H5Dclose);
    im.set_string_attribute(dset.get(), "component_order", "w,x,y,z");
  }
  im.write_array(g, "radius", state.radius.data(), n, 0, f64, dbl, "m");
  im.write_array(g, "mass", state.mass.data(), n, 0, f64, dbl, "kg");
  im.write_array(g, "id", state.id.data(), n, 0, H5T_STD_U32LE, H5T_NATIVE_UINT32, "1");
  im.write_array(g, "material", state.material.data(), n, 0, H5T_STD_U16LE, H5T_NATIVE_UINT16, "1");
  group.reset();
  ++im.snapshots;
  im.flush();
}

void Hdf5Output::add_series(const std::string& name, const std::string& unit) {
  Impl& im = live();
  const QuietHdf5Errors quiet;
  im.require_open();
  if (im.rows_appended > im.rows_at_open) {
    throw std::logic_error("Hdf5Output::add_series('" + name + "') after the first row");
  }
  if (name.empty() || name == "time" || name == "." || name.find('/') != std::string::npos) {
    throw std::invalid_argument("Hdf5Output::add_series: invalid series name '" + name + "'");
  }
  for (const auto& existing : im.series_names) {
    if (existing == name) {
      throw std::invalid_argument("Hdf5Output::add_series: duplicate series '" + name + "'");
    }
  }
  im.series.push_back(im.resumed ? im.open_series_dataset(name)
                                 : im.create_series_dataset(name, unit));
  im.series_names.push_back(name);
  im.pending.emplace_back();
  im.flush();  // cheap (setup only) and keeps "every change is flushed" true
}

void Hdf5Output::append_row(double time_s, std::span<const double> values) {
  Impl& im = live();
  const QuietHdf5Errors quiet;
  im.require_open();
  if (values.size() != im.series_names.size()) {
    throw std::invalid_argument("Hdf5Output::append_row: got " + std::to_string(values.size()) +
                                " values for " + std::to_string(im.series_names.size()) +
                                " series");
  }
  im.pending[0].push_back(time_s);
  for (std::size_t c = 0; c < values.size(); ++c) im.pending[c + 1].push_back(values[c]);
  ++im.rows_appended;
  if (im.pending[0].size() >= im.rows_per_flush) im.flush();
}

void Hdf5Output::write_summary_json(std::string_view json_text) {
  Impl& im = live();
  const QuietHdf5Errors quiet;
  im.require_open();
  im.write_string_dataset("/summary", json_text);
  im.flush();
}

void Hdf5Output::write_attribute(const std::string& object_path, const std::string& name,
                                 std::string_view value) {
  Impl& im = live();
  const QuietHdf5Errors quiet;
  im.require_open();
  im.with_object(object_path, [&](hid_t id) { im.set_string_attribute(id, name, value); });
}

void Hdf5Output::write_attribute(const std::string& object_path, const std::string& name,
                                 double value) {
  Impl& im = live();
  const QuietHdf5Errors quiet;
  im.require_open();
  im.with_object(object_path, [&](hid_t id) {
    im.set_scalar_attribute(id, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, value);
  });
}

void Hdf5Output::write_attribute(const std::string& object_path, const std::string& name,
                                 std::int64_t value) {
  Impl& im = live();
  const QuietHdf5Errors quiet;
  im.require_open();
  im.with_object(object_path, [&](hid_t id) {
    im.set_scalar_attribute(id, name, H5T_STD_I64LE, H5T_NATIVE_INT64, value);
  });
}

void Hdf5Output::flush() {
  Impl& im = live();
  const QuietHdf5Errors quiet;
  im.flush();
}

void Hdf5Output::close() {
  Impl& im = live();
  const QuietHdf5Errors quiet;
  im.close();
}

void Hdf5Output::set_rows_per_flush(std::size_t rows) {
  Impl& im = live();
  if (rows == 0) throw std::invalid_argument("Hdf5Output::set_rows_per_flush: need >= 1");
  im.rows_per_flush = rows;
}

std::size_t Hdf5Output::rows_per_flush() const {
  Impl& im = live();
  return im.rows_per_flush;
}

const std::filesystem::path& Hdf5Output::path() const {
  Impl& im = live();
  return im.path;
}

std::size_t Hdf5Output::snapshot_count() const {
  Impl& im = live();
  return im.snapshots;
}

std::size_t Hdf5Output::row_count() const {
  Impl& im = live();
  return im.rows_appended;
}

}  // namespace furrow::io
