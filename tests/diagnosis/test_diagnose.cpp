// run_diagnosis' option checks (diagnosis/diagnose.h), refused before any run is made.
#include "diagnosis/diagnose.h"
#include "io/recording.h"
#include "support/depth_recording.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <sstream>
#include <stdexcept>

using namespace furrow;
namespace fs = std::filesystem;

TEST_CASE("a steady end outside the scenario's steady region is refused by name and range",
          "[diagnosis]") {
  const fs::path dir = fs::temp_directory_path() / "furrow_test_diagnose_steady_end";
  fs::remove_all(dir);
  fs::create_directories(dir / "recordings");
  io::write_recording_csv(test::depth_recording("uphill", 1, [](double) { return 20.0; }),
                          dir / "recordings" / "uphill_1.csv");
  diagnosis::DiagnoseOptions o;
  o.scenario = fs::path(FURROW_SOURCE_DIR) / "scenarios/diagnosis/furrow_coarse.yaml";
  o.recordings = {dir / "recordings"};
  o.out_dir = dir / "out";
  std::ostringstream progress;
  // furrow_coarse.yaml: travel.steady_start_mm 250, steady_end_mm 370
  for (double bad : {380.0, 250.0, 100.0}) {
    o.steady_end_mm = bad;
    try {
      diagnosis::run_diagnosis(o, progress);
      FAIL("steady end " << bad << " was accepted");
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      CHECK(what.find("--steady-end-mm") != std::string::npos);
      CHECK(what.find("(250, 370] mm") != std::string::npos);
      CHECK(what.find("furrow_coarse.yaml") != std::string::npos);
    }
  }
  CHECK_FALSE(fs::exists(dir / "out" / "runs"));  // refused before any run
  fs::remove_all(dir);
}
