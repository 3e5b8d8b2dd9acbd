// libFuzzer target for the scenario parser: the input is written as a scenario file and
// loaded by the loader of the kind it names (`kind: furrow` → load_furrow_config, …; no
// or an unknown kind → load_settle_config, which rejects it). The file sits in
// <scratch>/scenarios/ next to links to the shipped scenario files and a link
// <scratch>/models → the source tree's models/, so the `../models/...` paths of the
// shipped scenarios (the seed corpus) and the scenarios a sweep names resolve as they do
// in the repository. A loaded config or a ConfigError is the only acceptable outcome; any
// other exception escapes and libFuzzer reports it as a crash.
#include "fuzz/fuzz_temp_dir.h"
#include "scenarios/calibration_config.h"
#include "scenarios/config_reader.h"
#include "scenarios/direct_shear_config.h"
#include "scenarios/furrow_config.h"
#include "scenarios/penetrometer_config.h"
#include "scenarios/planter_config.h"
#include "scenarios/repose_config.h"
#include "scenarios/rolling_config.h"
#include "scenarios/settle_config.h"
#include "scenarios/sweep_config.h"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace sc = furrow::scenarios;

namespace {

struct Scratch {
  furrow::fuzz::ScratchDir dir;
  Scratch() {
    std::filesystem::create_directories(dir.path() / "scenarios");
    std::filesystem::create_directory_symlink(FURROW_FUZZ_MODELS_DIR, dir.path() / "models");
    for (const auto& e : std::filesystem::directory_iterator(FURROW_FUZZ_SCENARIOS_DIR))
      if (e.path().extension() == ".yaml")
        std::filesystem::create_symlink(e.path(), dir.path() / "scenarios" / e.path().filename());
  }
};

// The `kind` the document names, or "" (the loader then reports the problem itself).
std::string kind_of(const std::string& text) {
  try {
    const sc::ConfigSource src = sc::parse_config_text(text, "input.yaml");
    if (src.root.IsMap() && src.root["kind"] && src.root["kind"].IsScalar())
      return src.root["kind"].Scalar();
  } catch (const sc::ConfigError&) {
  }
  return "";
}

void load(const std::string& kind, const std::string& path) {
  if (kind == "furrow") {
    (void)sc::load_furrow_config(path);
  } else if (kind == "planter") {
    (void)sc::load_planter_config(path);
  } else if (kind == "repose") {
    (void)sc::load_repose_config(path);
  } else if (kind == "rolling") {
    (void)sc::load_rolling_config(path);
  } else if (kind == "penetrometer") {
    (void)sc::load_penetrometer_config(path);
  } else if (kind == "direct_shear") {
    (void)sc::load_direct_shear_config(path);
  } else if (kind == "sweep") {
    (void)sc::load_sweep_config(path, 2);
  } else if (kind == "calibration") {
    (void)sc::load_calibration_config(path, 2);
  } else {
    (void)sc::load_settle_config(path);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Scratch scratch;
  const std::string path = scratch.dir.write("scenarios/input.yaml", data, size);
  const std::string kind = kind_of(std::string(reinterpret_cast<const char*>(data), size));
  try {
    load(kind, path);
  } catch (const sc::ConfigError&) {
    // the clear error the loaders promise
  }
  return 0;
}
