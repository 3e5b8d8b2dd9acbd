// The bad-input corpus (tests/data/bad_inputs/): hand-made broken scenario, material-set and
// mesh files, each with the message fragments its error must contain — the file, the key
// or line, the value as written and what is allowed. Every file in the folder must have a
// case here, so a new bad input cannot be added without saying what it must produce.
// The same files seed the fuzz targets (fuzz/CMakeLists.txt).
#include <catch2/catch.hpp>

#include "io/mesh_reader.h"
#include "scenarios/config_reader.h"
#include "scenarios/furrow_config.h"
#include "scenarios/settle_config.h"

#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <vector>

namespace {

using Catch::Matchers::Contains;
namespace fs = std::filesystem;
namespace sc = furrow::scenarios;

const fs::path kDir = fs::path(FURROW_SOURCE_DIR) / "tests" / "data" / "bad_inputs";

enum class Loader { settle, furrow, material_set, mesh };

struct BadInput {
  const char* file;
  Loader loader;
  std::vector<std::string> expected;  // fragments of the message, besides the file name
};

// The error message `load` gives for `path`; "" (and a failed check) if it accepts the file
// or throws anything but the reader's own error type.
std::string message_of(Loader load, const std::string& path) {
  try {
    switch (load) {
      case Loader::settle:
        (void)sc::load_settle_config(path);
        break;
      case Loader::furrow:
        (void)sc::load_furrow_config(path);
        break;
      case Loader::material_set:
        (void)sc::load_material_set(path);
        break;
      case Loader::mesh: {
        furrow::io::MeshReadOptions o;
        o.unit = furrow::io::LengthUnit::millimetre;
        (void)furrow::io::read_mesh(path, o);
        break;
      }
    }
  } catch (const sc::ConfigError& e) {
    CHECK(load != Loader::mesh);
    return e.what();
  } catch (const furrow::io::MeshError& e) {
    CHECK(load == Loader::mesh);
    return e.what();
  }
  FAIL_CHECK("accepted a bad input: " << path);
  return "";
}

const std::vector<BadInput> kCases = {
    // --- numbers that are not finite -------------------------------------------------
    {"settle_nan_gravity.yaml",
     Loader::settle,
     {":6:22:", "gravity_mps2[2]", "not a finite number", "'.nan'", "expected a finite number"}},
    {"settle_nan_word.yaml",
     Loader::settle,
     {":15:", "particles.radius_scale", "not a finite number", "'NaN'", "expected a number in"}},
    {"settle_infinite.yaml",
     Loader::settle,
     {":5:", "time.duration_s", "not a finite number", "'1e400'", "expected a number in"}},
    // --- wrong units ------------------------------------------------------------------
    {"settle_wrong_unit_suffix.yaml",
     Loader::settle,
     {":5:3:", "time.duration_ms", "unknown key", "did you mean 'duration_s'?"}},
    {"settle_radius_in_cm.yaml",
     Loader::settle,
     {":17:", "particles.size_classes[0].radius_cm", "unknown key", "did you mean 'radius_mm'?"}},
    {"settle_unit_in_value.yaml",
     Loader::settle,
     {":5:", "time.duration_s", "not a number", "'100 ms'", "a number in (0,"}},
    {"furrow_speed_wrong_unit.yaml",
     Loader::furrow,
     {"towing.speed_mps", "unknown key", "speed_kmh"}},
    {"furrow_mesh_unit_inch.yaml", Loader::furrow, {"opener.unit", "'inch'", "one of: m, mm"}},
    // --- duplicate keys ---------------------------------------------------------------
    {"settle_duplicate_key.yaml",
     Loader::settle,
     {":15:3:", "particles.count", "duplicate key", "'2000'", "first defined at line 14"}},
    // --- values out of range ----------------------------------------------------------
    {"settle_negative_radius.yaml",
     Loader::settle,
     {":18:", "particles.size_classes[1].radius_mm", "out of range", "'-1'", "(0, 1000]"}},
    {"furrow_negative_speed.yaml",
     Loader::furrow,
     {":20:14:", "towing.speed_kmh", "out of range", "'-5'", "(0, 50]"}},
    {"materials_negative_density.yaml",
     Loader::material_set,
     {":3:", "materials.clay.density_kgm3", "out of range", "'-1689'"}},
    // --- unknown names ----------------------------------------------------------------
    {"settle_unknown_material.yaml",
     Loader::settle,
     {":10:", "domain.walls_material", "'steel_65mn'", "clay, steel_65Mn",
      "did you mean 'steel_65Mn'?"}},
    {"furrow_unknown_opener_material.yaml",
     Loader::furrow,
     {"opener.material", "'steel_65Mn_hardened'", "clay, steel_65Mn"}},
    {"materials_unknown_pair.yaml",
     Loader::material_set,
     {":6:", "interactions[1].pair[1]", "'steel'", "clay"}},
    {"settle_unknown_material_set.yaml",
     Loader::settle,
     {":3:", "materials", "'clay_studdy'", "clay_study"}},
    {"settle_unknown_key.yaml",
     Loader::settle,
     {":6:1:", "gravity_mps", "unknown key", "did you mean 'gravity_mps2'?"}},
    // --- wrong types and broken documents ---------------------------------------------
    {"settle_wrong_type_integer.yaml",
     Loader::settle,
     {":14:", "particles.count", "'many'", "an integer in"}},
    {"settle_wrong_type_list.yaml",
     Loader::settle,
     {":9:", "domain.max_m", "wrong type", "'0.1'", "a list of 3 numbers"}},
    {"settle_wrong_type_boolean.yaml",
     Loader::settle,
     {":11:", "domain.open_top", "'yes'", "true or false"}},
    {"settle_syntax_error.yaml", Loader::settle, {":9:", "YAML"}},
    {"settle_not_a_map.yaml", Loader::settle, {"a map"}},
    {"settle_leading_comma.yaml",
     Loader::settle,
     {":3:1:", "YAML syntax error: unexpected ','", "expected well-formed YAML"}},
    // --- meshes -----------------------------------------------------------------------
    {"stl_binary_short.stl",
     Loader::mesh,
     {"truncated", "declares 12 facets", "684 bytes", "284 bytes"}},
    {"stl_binary_count_too_small.stl",
     Loader::mesh,
     {"declares 2 facets", "184 bytes", "284 bytes"}},
    {"stl_binary_cut.stl", Loader::mesh, {"truncated", "declares 4 facets", "201 bytes"}},
    {"stl_ascii_cut_mid_facet.stl", Loader::mesh, {"ends inside a facet (line 16)"}},
    {"stl_ascii_nan_vertex.stl", Loader::mesh, {":5:", "non-finite", "nan"}},
    {"obj_index_out_of_range.obj",
     Loader::mesh,
     {":7:", "index 5 is out of range", "defines 4 vertices"}},
    {"obj_missing_coordinate.obj", Loader::mesh, {":3:", "vertex needs 3 coordinates, found 2"}},
};

}  // namespace

TEST_CASE("every bad input gives a clear error naming the file, key, value and what is allowed",
          "[config][meshio][bad_input]") {
  for (const BadInput& c : kCases) {
    const std::string path = (kDir / c.file).string();
    CAPTURE(path);
    REQUIRE(fs::is_regular_file(path));
    const std::string msg = message_of(c.loader, path);
    CAPTURE(msg);
    CHECK_THAT(msg, Contains(path));
    for (const std::string& fragment : c.expected) CHECK_THAT(msg, Contains(fragment));
  }
}

TEST_CASE("every file of the bad-input corpus has a case", "[config][meshio][bad_input]") {
  std::set<std::string> covered;
  for (const BadInput& c : kCases) covered.insert(c.file);
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(kDir)) {
    ++files;
    CAPTURE(e.path().filename().string());
    CHECK(covered.count(e.path().filename().string()) == 1);
  }
  CHECK(files == kCases.size());
}
