// The synthesize step's run cache (diagnosis/synthetic.h): named by what the truth runs, not by
// how its file is written.
#include "diagnosis/synthetic.h"
#include "scenarios/config_reader.h"
#include "support/read_text.h"
#include "support/replace_once.h"
#include "support/temp_dir.h"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace furrow;

TEST_CASE("the truth's run cache is keyed by its resolved configuration", "[diagnosis]") {
  const std::string dir = std::string(FURROW_SOURCE_DIR) + "/scenarios/diagnosis/";
  // The harness' base, its relative model paths made absolute so that copies load elsewhere.
  std::string base = test::read_text(dir + "furrow_coarse.yaml");
  base = test::replace_once(base, "../../models/planter",
                            std::string(FURROW_SOURCE_DIR) + "/models/planter");
  base = test::replace_once(base, "../../models/meshes",
                            std::string(FURROW_SOURCE_DIR) + "/models/meshes");
  const test::TempDir tmp;
  const std::vector<std::string> set = {"materials_set[1]=interactions[0].rolling_friction=0.3"};
  const std::string name = diagnosis::truth_runs_name(tmp.write("a.yaml", base), set);
  CHECK(name.rfind("truth_runs-", 0) == 0);

  // The same file edited (the resolved configuration names its source, so the path stays): a
  // comment and a value written differently run the same truth, the same runs.
  const std::string same =
      test::replace_once(test::replace_once(base, "slope_deg: 15", "slope_deg: 15.0  # edited"),
                         "kind: furrow", "# a new comment\nkind: furrow");
  CHECK(diagnosis::truth_runs_name(tmp.write("a.yaml", same), set) == name);
  // Another value, or another override, is another truth.
  CHECK(diagnosis::truth_runs_name(
            tmp.write("a.yaml", test::replace_once(base, "slope_deg: 15", "slope_deg: 10")), set) !=
        name);
  CHECK(diagnosis::truth_runs_name(tmp.write("a.yaml", base),
                                   {"materials_set[1]=interactions[0].rolling_friction=0.25"}) !=
        name);
  CHECK(diagnosis::truth_runs_name(tmp.write("a.yaml", base), {}) != name);
  // A bad override is refused here, before any truth run starts.
  CHECK_THROWS_AS(diagnosis::truth_runs_name(tmp.write("a.yaml", base), {"bin.no_such_key=1"}),
                  scenarios::ConfigError);
}
