// Where a run lives in a store of runs: STORE/run-<hash of the run's identity>, the identity
// being the scenario's path, its resolved configuration (every value used, not the file's
// text) and the child's whole `--set` list. Any caller that makes the same run finds it, and
// a changed value, seed or override makes a new one. The diagnosis' phases and the
// generator's truth runs keep their runs this way (docs/diagnosis.md#runs-and-resuming).
#pragma once

#include "diagnosis/text_hash.h"

#include <filesystem>
#include <string>
#include <vector>

namespace furrow::diagnosis {

inline std::filesystem::path store_run_dir(const std::filesystem::path& store,
                                           const std::string& scenario_path,
                                           const std::string& resolved_config,
                                           const std::vector<std::string>& sets) {
  std::string identity = scenario_path + "\n" + resolved_config;
  for (const std::string& x : sets) identity += "\n" + x;
  // 16 digits: a store holds thousands of runs (a clash would be refused, not reused).
  return store / ("run-" + text_hash(identity, 16));
}

}  // namespace furrow::diagnosis
