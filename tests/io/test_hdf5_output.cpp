// Hdf5Output: everything is read back with the plain HDF5 C API, independently of the
// writer's code, and compared with what went in.
#include <hdf5.h>

#include <array>
#include <catch2/catch.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "io/hdf5_output.h"
#include "io_test_support.h"

namespace {

using furrow::io::Hdf5Output;
using furrow::io::test::make_state;
using furrow::io::test::run_in_dying_child;
using furrow::io::test::TempDir;

// Minimal RAII reader. Every failure is a REQUIRE failure, never a silent default.
class Reader {
 public:
  explicit Reader(const std::string& path) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  }
  ~Reader() {
    if (file_ >= 0) H5Fclose(file_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  [[nodiscard]] bool ok() const { return file_ >= 0; }
  [[nodiscard]] hid_t id() const { return file_; }

  [[nodiscard]] bool exists(const std::string& path) const {
    return H5Lexists(file_, path.c_str(), H5P_DEFAULT) > 0;
  }

  std::string string_attribute(const std::string& object, const std::string& name) const {
    const hid_t obj = H5Oopen(file_, object.c_str(), H5P_DEFAULT);
    REQUIRE(obj >= 0);
    const hid_t attr = H5Aopen(obj, name.c_str(), H5P_DEFAULT);
    REQUIRE(attr >= 0);
    const hid_t type = H5Aget_type(attr);
    REQUIRE(H5Tget_class(type) == H5T_STRING);
    REQUIRE(H5Tis_variable_str(type) > 0);
    CHECK(H5Tget_cset(type) == H5T_CSET_UTF8);
    const hid_t mem = H5Tcopy(H5T_C_S1);
    H5Tset_size(mem, H5T_VARIABLE);
    H5Tset_cset(mem, H5T_CSET_UTF8);
    char* text = nullptr;
    REQUIRE(H5Aread(attr, mem, &text) >= 0);
    REQUIRE(text != nullptr);
    std::string out(text);
    const hid_t space = H5Aget_space(attr);
    H5Dvlen_reclaim(mem, space, H5P_DEFAULT, &text);
    H5Sclose(space);
    H5Tclose(mem);
    H5Tclose(type);
    H5Aclose(attr);
    H5Oclose(obj);
    return out;
  }

  template <typename T>
  T scalar_attribute(const std::string& object, const std::string& name, hid_t mem) const {
    const hid_t obj = H5Oopen(file_, object.c_str(), H5P_DEFAULT);
    REQUIRE(obj >= 0);
    const hid_t attr = H5Aopen(obj, name.c_str(), H5P_DEFAULT);
    REQUIRE(attr >= 0);
    T value{};
    REQUIRE(H5Aread(attr, mem, &value) >= 0);
    H5Aclose(attr);
    H5Oclose(obj);
    return value;
  }

  std::string string_dataset(const std::string& path) const {
    const hid_t dset = H5Dopen2(file_, path.c_str(), H5P_DEFAULT);
    REQUIRE(dset >= 0);
    const hid_t mem = H5Tcopy(H5T_C_S1);
    H5Tset_size(mem, H5T_VARIABLE);
    H5Tset_cset(mem, H5T_CSET_UTF8);
    char* text = nullptr;
    REQUIRE(H5Dread(dset, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, &text) >= 0);
    REQUIRE(text != nullptr);
    std::string out(text);
    const hid_t space = H5Dget_space(dset);
    H5Dvlen_reclaim(mem, space, H5P_DEFAULT, &text);
    H5Sclose(space);
    H5Tclose(mem);
    H5Dclose(dset);
    return out;
  }

  // Reads a whole dataset into T (converted by HDF5 to `mem`); dims returned in `dims`.
  template <typename T>
  std::vector<T> array(const std::string& path, hid_t mem, std::vector<hsize_t>& dims,
                       H5T_class_t expect_class, std::size_t expect_size) const {
    const hid_t dset = H5Dopen2(file_, path.c_str(), H5P_DEFAULT);
    REQUIRE(dset >= 0);
    const hid_t type = H5Dget_type(dset);
    CHECK(H5Tget_class(type) == expect_class);
    CHECK(H5Tget_size(type) == expect_size);
    H5Tclose(type);
    const hid_t space = H5Dget_space(dset);
    const int rank = H5Sget_simple_extent_ndims(space);
    REQUIRE(rank >= 1);
    dims.assign(static_cast<std::size_t>(rank), 0);
    H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    H5Sclose(space);
    hsize_t count = 1;
    for (const auto d : dims) count *= d;
    std::vector<T> out(count);
    if (count > 0) REQUIRE(H5Dread(dset, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) >= 0);
    H5Dclose(dset);
    return out;
  }

  std::vector<double> doubles(const std::string& path, std::vector<hsize_t>& dims) const {
    return array<double>(path, H5T_NATIVE_DOUBLE, dims, H5T_FLOAT, 8);
  }

 private:
  hid_t file_ = H5I_INVALID_HID;
};

void check_vec3(const std::vector<double>& flat, const std::vector<furrow::dem::Vec3>& expect) {
  REQUIRE(flat.size() == 3 * expect.size());
  for (std::size_t i = 0; i < expect.size(); ++i) {
    for (int c = 0; c < 3; ++c) CHECK(flat[3 * i + static_cast<std::size_t>(c)] == expect[i][c]);
  }
}

const std::string kYaml =
    "scenario: soil_bin\n"
    "tool:\n"
    "  name: \"Zinke tine — 30°\"\n"  // non-ASCII on purpose: stored as UTF-8
    "  speed_m_per_s: 1.5\n"
    "seed: 42\n";

}  // namespace

TEST_CASE("Hdf5Output writes root attributes, config and snapshots that read back exactly",
          "[io][hdf5]") {
  TempDir dir;
  const auto path = (dir.path() / "sub" / "run.h5").string();  // parent created by writer
  const std::uint64_t seed = 0x8000'0000'0000'0005ULL;         // needs all 64 bits
  const auto s0 = make_state(5);
  const auto s1 = make_state(5, 0.5);
  {
    Hdf5Output out(path, kYaml, "0.1.0-g1234abc-dirty", seed);
    out.write_snapshot(0.0, s0);
    out.write_snapshot(0.125, s1);
    CHECK(out.snapshot_count() == 2);
  }

  Reader r(path);
  REQUIRE(r.ok());
  CHECK(r.string_attribute("/", "furrowsim_version") == "0.1.0-g1234abc-dirty");
  CHECK(r.scalar_attribute<std::uint64_t>("/", "seed", H5T_NATIVE_UINT64) == seed);
  CHECK(r.scalar_attribute<int>("/", "format_version", H5T_NATIVE_INT) == 1);
  CHECK(r.string_dataset("/config") == kYaml);

  CHECK(r.exists("/snapshots/000000"));
  CHECK(r.exists("/snapshots/000001"));
  CHECK_FALSE(r.exists("/snapshots/000002"));
  CHECK(r.scalar_attribute<double>("/snapshots/000001", "time", H5T_NATIVE_DOUBLE) == 0.125);
  CHECK(r.string_attribute("/snapshots/000001", "time_units") == "s");

  const std::string g = "/snapshots/000001/";
  std::vector<hsize_t> dims;
  check_vec3(r.doubles(g + "position", dims), s1.position);
  CHECK(dims == std::vector<hsize_t>{5, 3});
  check_vec3(r.doubles(g + "velocity", dims), s1.velocity);
  check_vec3(r.doubles(g + "angular_velocity", dims), s1.angular_velocity);
  check_vec3(r.doubles(g + "force", dims), s1.force);
  CHECK(r.doubles(g + "radius", dims) == s1.radius);
  CHECK(dims == std::vector<hsize_t>{5});
  CHECK(r.doubles(g + "mass", dims) == s1.mass);
  CHECK(r.array<std::uint32_t>(g + "id", H5T_NATIVE_UINT32, dims, H5T_INTEGER, 4) == s1.id);
  CHECK(r.array<std::uint16_t>(g + "material", H5T_NATIVE_UINT16, dims, H5T_INTEGER, 2) ==
        s1.material);
  const auto q = r.doubles(g + "orientation", dims);
  CHECK(dims == std::vector<hsize_t>{5, 4});
  CHECK(r.string_attribute(g + "orientation", "component_order") == "w,x,y,z");
  for (std::size_t i = 0; i < 5; ++i) {
    CHECK(q[4 * i + 0] == s1.orientation[i].w());
    CHECK(q[4 * i + 3] == s1.orientation[i].z());
  }
  // Snapshot 0 holds the first state, not a copy of the last one.
  check_vec3(r.doubles("/snapshots/000000/position", dims), s0.position);

  const std::vector<std::pair<std::string, std::string>> units{
      {"position", "m"}, {"velocity", "m/s"}, {"angular_velocity", "rad/s"},
      {"force", "N"},    {"radius", "m"},     {"mass", "kg"},
      {"id", "1"},       {"material", "1"},   {"orientation", "1"}};
  for (const auto& [name, unit] : units) {
    INFO(name);
    CHECK(r.string_attribute(g + name, "units") == unit);
  }
}

TEST_CASE("Hdf5Output writes an empty snapshot for zero particles", "[io][hdf5]") {
  TempDir dir;
  const auto path = (dir.path() / "empty.h5").string();
  { Hdf5Output(path, "", "v", 1).write_snapshot(2.5, furrow::dem::ParticleState{}); }
  Reader r(path);
  REQUIRE(r.ok());
  CHECK(r.string_dataset("/config").empty());
  std::vector<hsize_t> dims;
  CHECK(r.doubles("/snapshots/000000/position", dims).empty());
  CHECK(dims == std::vector<hsize_t>{0, 3});
  CHECK(r.string_attribute("/snapshots/000000/position", "units") == "m");
}

TEST_CASE("Hdf5Output rejects a state whose arrays differ in length", "[io][hdf5]") {
  TempDir dir;
  Hdf5Output out(dir.path() / "bad.h5", "", "v", 1);
  auto s = make_state(4);
  s.mass.pop_back();
  CHECK_THROWS_AS(out.write_snapshot(0.0, s), std::invalid_argument);
  CHECK(out.snapshot_count() == 0);
}

TEST_CASE("Hdf5Output time series are extendible 1-D datasets with units", "[io][hdf5]") {
  TempDir dir;
  const auto path = (dir.path() / "ts.h5").string();
  constexpr std::size_t kRows = 2345;  // spans several chunks and flush blocks
  {
    Hdf5Output out(path, "", "v", 1);
    out.add_series("drawbar_force", "N");
    out.add_series("tool_speed", "m/s");
    CHECK_THROWS_AS(out.add_series("tool_speed", "m/s"), std::invalid_argument);
    CHECK_THROWS_AS(out.add_series("time", "s"), std::invalid_argument);
    CHECK_THROWS_AS(out.add_series("a/b", "1"), std::invalid_argument);
    for (std::size_t i = 0; i < kRows; ++i) {
      const double t = 1e-4 * static_cast<double>(i);
      const std::array<double, 2> row{-100.0 * t, 1.0 / (1.0 + t)};
      out.append_row(t, row);
    }
    CHECK(out.row_count() == kRows);
    CHECK_THROWS_AS(out.add_series("late", "1"), std::logic_error);
    const std::array<double, 1> short_row{1.0};
    CHECK_THROWS_AS(out.append_row(1.0, short_row), std::invalid_argument);
  }
  Reader r(path);
  REQUIRE(r.ok());
  std::vector<hsize_t> dims;
  const auto time = r.doubles("/timeseries/time", dims);
  const auto force = r.doubles("/timeseries/drawbar_force", dims);
  const auto speed = r.doubles("/timeseries/tool_speed", dims);
  REQUIRE(time.size() == kRows);
  REQUIRE(force.size() == kRows);
  REQUIRE(speed.size() == kRows);
  for (std::size_t i = 0; i < kRows; i += 97) {
    const double t = 1e-4 * static_cast<double>(i);
    CHECK(time[i] == t);
    CHECK(force[i] == -100.0 * t);
    CHECK(speed[i] == 1.0 / (1.0 + t));
  }
  CHECK(time.back() == 1e-4 * static_cast<double>(kRows - 1));
  CHECK(r.string_attribute("/timeseries/time", "units") == "s");
  CHECK(r.string_attribute("/timeseries/drawbar_force", "units") == "N");
  CHECK(r.string_attribute("/timeseries/tool_speed", "units") == "m/s");

  // Extendible: unlimited maximum size, so a reader can tell it is a growing series.
  const hid_t dset = H5Dopen2(r.id(), "/timeseries/time", H5P_DEFAULT);
  const hid_t space = H5Dget_space(dset);
  hsize_t cur = 0;
  hsize_t max = 0;
  H5Sget_simple_extent_dims(space, &cur, &max);
  CHECK(max == H5S_UNLIMITED);
  H5Sclose(space);
  H5Dclose(dset);
}

TEST_CASE("Hdf5Output data survives a process that dies without closing the file", "[io][hdf5]") {
  TempDir dir;
  const auto path = (dir.path() / "crash.h5").string();
  const auto state = make_state(3);
  const int status = run_in_dying_child([&] {
    // Leaked on purpose: a killed process never runs the destructor.
    auto& out = *new Hdf5Output(path, kYaml, "v", 7);
    out.add_series("sinkage", "m");
    out.write_snapshot(0.0, state);
    for (int i = 0; i < 150; ++i) {  // 100 rows go out as one block, 50 stay buffered
      const std::array<double, 1> v{0.001 * i};
      out.append_row(0.01 * i, v);
    }
    out.write_snapshot(1.5, state);    // flushes the 50 buffered rows too
    for (int i = 150; i < 170; ++i) {  // never written: lost with the process
      const std::array<double, 1> v{0.001 * i};
      out.append_row(0.01 * i, v);
    }
  });
  REQUIRE(status == 0);

  Reader r(path);
  REQUIRE(r.ok());
  CHECK(r.string_dataset("/config") == kYaml);
  CHECK(r.scalar_attribute<double>("/snapshots/000001", "time", H5T_NATIVE_DOUBLE) == 1.5);
  std::vector<hsize_t> dims;
  check_vec3(r.doubles("/snapshots/000001/position", dims), state.position);
  const auto sinkage = r.doubles("/timeseries/sinkage", dims);
  REQUIRE(sinkage.size() == 150);
  CHECK(sinkage[149] == 0.001 * 149);
  CHECK(r.doubles("/timeseries/time", dims).size() == 150);
}

TEST_CASE("Hdf5Output explicit flush and row blocks reach the file while it stays open",
          "[io][hdf5]") {
  TempDir dir;
  const auto path = (dir.path() / "flush.h5").string();
  const int status = run_in_dying_child([&] {
    auto& out = *new Hdf5Output(path, "", "v", 7);  // leaked: never destroyed, as in a crash
    out.set_rows_per_flush(10);
    out.add_series("x", "1");
    for (int i = 0; i < 25; ++i) {  // blocks at 10 and 20 rows
      const std::array<double, 1> v{static_cast<double>(i)};
      out.append_row(static_cast<double>(i), v);
    }
    out.write_summary_json(R"({"status":"running"})");  // flushes rows 20..24 too
    const std::array<double, 1> v{99.0};
    out.append_row(99.0, v);  // buffered only
  });
  REQUIRE(status == 0);
  Reader r(path);
  REQUIRE(r.ok());
  std::vector<hsize_t> dims;
  CHECK(r.doubles("/timeseries/x", dims).size() == 25);
  CHECK(r.string_dataset("/summary") == R"({"status":"running"})");
}

TEST_CASE("Hdf5Output summary and generic attributes", "[io][hdf5]") {
  TempDir dir;
  const auto path = (dir.path() / "summary.h5").string();
  {
    Hdf5Output out(path, "", "v", 1);
    out.write_snapshot(0.0, make_state(2));
    out.write_summary_json(R"({"draft_N": 1.0})");
    out.write_summary_json(R"({"draft_N": 2.5, "steps": 1000})");  // replaces
    out.write_attribute("/", "status", "finished");
    out.write_attribute("/", "status", "completed");  // replaces
    out.write_attribute("/", "wall_time_s", 12.75);
    out.write_attribute("/snapshots/000000", "step", std::int64_t{123456789012});
    CHECK_THROWS_WITH(out.write_attribute("/no/such/group", "x", 1.0),
                      Catch::Contains(path) && Catch::Contains("/no/such/group"));
  }
  Reader r(path);
  REQUIRE(r.ok());
  CHECK(r.string_dataset("/summary") == R"({"draft_N": 2.5, "steps": 1000})");
  CHECK(r.string_attribute("/", "status") == "completed");
  CHECK(r.scalar_attribute<double>("/", "wall_time_s", H5T_NATIVE_DOUBLE) == 12.75);
  CHECK(r.scalar_attribute<std::int64_t>("/snapshots/000000", "step", H5T_NATIVE_INT64) ==
        123456789012);
}

TEST_CASE("Hdf5Output failures throw runtime_error naming the file", "[io][hdf5]") {
  TempDir dir;
  // A directory where the file should go: H5Fcreate itself fails.
  const auto blocked = dir.path() / "is_a_directory.h5";
  std::filesystem::create_directories(blocked);
  CHECK_THROWS_AS(Hdf5Output(blocked, "", "v", 1), std::runtime_error);
  CHECK_THROWS_WITH(Hdf5Output(blocked, "", "v", 1), Catch::Contains(blocked.string()));

  // The file is already open for writing by another writer.
  const auto path = dir.path() / "twice.h5";
  Hdf5Output first(path, "", "v", 1);
  CHECK_THROWS_WITH(Hdf5Output(path, "", "v", 1), Catch::Contains(path.string()));
}

TEST_CASE("Hdf5Output is movable and close() is explicit and idempotent", "[io][hdf5]") {
  TempDir dir;
  const auto path = (dir.path() / "moved.h5").string();
  Hdf5Output a(path, "", "v", 1);
  a.add_series("x", "1");
  const std::array<double, 1> v{1.0};
  a.append_row(0.0, v);
  Hdf5Output b(std::move(a));
  CHECK_THROWS_AS(a.append_row(0.0, v), std::logic_error);  // NOLINT(bugprone-use-after-move)
  b.append_row(1.0, v);
  b.write_snapshot(1.0, make_state(1));
  b.close();
  b.close();
  CHECK_THROWS_AS(b.append_row(2.0, v), std::logic_error);
  CHECK(b.path() == path);

  Reader r(path);
  REQUIRE(r.ok());
  std::vector<hsize_t> dims;
  CHECK(r.doubles("/timeseries/time", dims) == std::vector<double>{0.0, 1.0});
}
