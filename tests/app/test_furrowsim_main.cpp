// The command line's own checks before a scenario's schema applies: the kind of the file.
#include <catch2/catch.hpp>

#include "scenarios/child_process.h"
#include "support/read_text.h"
#include "support/temp_dir.h"

#include <string>

using furrow::scenarios::ChildProcess;

namespace {

// Runs `furrowsim run FILE` on `text`; returns (exit code, output).
std::pair<int, std::string> run_text(const furrow::test::TempDir& dir, const std::string& name,
                                     const std::string& text) {
  const std::string file = dir.write(name, text);
  const auto log = dir.path() / (name + ".log");
  const auto e =
      ChildProcess::spawn(
          {FURROW_CLI_PATH, "run", file, "--out", dir.file(name + ".out"), "--quiet"}, log)
          .wait();
  return {e.exit_code, furrow::test::read_text(log)};
}

}  // namespace

TEST_CASE("furrowsim run: a missing, unknown or non-name kind is a clear error", "[cli][config]") {
  const furrow::test::TempDir dir;
  {
    const auto [code, out] = run_text(dir, "none.yaml", "seed: 1\n");
    CHECK(code == 2);
    CHECK_THAT(out, Catch::Contains("none.yaml") &&
                        Catch::Contains("missing required key 'kind'") &&
                        Catch::Contains("furrow"));
  }
  {
    const auto [code, out] = run_text(dir, "unknown.yaml", "kind: tillage\n");
    CHECK(code == 2);
    CHECK_THAT(out, Catch::Contains("'tillage'") && Catch::Contains("unknown scenario kind") &&
                        Catch::Contains("settle"));
  }
  {
    const auto [code, out] = run_text(dir, "map.yaml", "seed: 1\nkind: {name: furrow}\n");
    CHECK(code == 2);
    CHECK_THAT(out, Catch::Contains("map.yaml:2:") && Catch::Contains("'kind' must be a name") &&
                        Catch::Contains("not a map"));
  }
}
