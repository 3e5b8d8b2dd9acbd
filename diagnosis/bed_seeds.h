// Which bed (the particle realisation a furrow scenario's `seed` makes) each pass of each
// condition runs over, in the blinded generator and in the diagnosis alike.
//
// A field trial's uphill and downhill passes run over different strips of ground. Until
// 2026-12-25 both the generator and the diagnosis put repeat k of every condition on one
// bed (seed + k − 1), so a chance difference between the recorded and the simulated beds
// was shared by the fitted and the held-out conditions: a fit that absorbed it on uphill
// carried it to downhill, and the held-out check could not tell that from physics
// (docs/diagnosis.md, the sixteenth and seventeenth looks). `per_condition` gives each
// condition beds of its own; `shared` keeps the old layout (one seed in every condition: the
// same grains and starting positions, settled under each condition's slope, which keys the
// bed cache) for the machinery checks and for the stores measured with it.
//
// A condition's beds follow its rank among the names present, so adding a condition that
// sorts before it gives it other beds (new runs; its results move by chance only).
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace furrow::diagnosis {

enum class BedSharing { per_condition, shared };

/// The spelling of each choice in generator files, the CLI and diagnosis.json.
inline const char* bed_sharing_name(BedSharing b) {
  return b == BedSharing::shared ? "shared" : "per_condition";
}

/// Seeds between the first beds of two conditions (per_condition): more than any count of
/// repeats or simulated seeds (the generator allows 20, the diagnosis 16), and far above the
/// harness' truth seeds (101 … 1,916), so no condition's beds meet another's or a case's.
inline constexpr std::uint64_t kConditionBedStride = 100000;

/// The place of `name` among `names` sorted, so that a condition's beds do not depend on the
/// order the recordings (or a generator file) list the conditions in: the generator and the
/// diagnosis give a condition the same beds when their condition names are the same.
/// std::invalid_argument if `name` is not among them.
inline std::size_t condition_rank(std::vector<std::string> names, const std::string& name) {
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  const auto it = std::lower_bound(names.begin(), names.end(), name);
  if (it == names.end() || *it != name)
    throw std::invalid_argument("condition_rank: no condition '" + name + "'");
  return static_cast<std::size_t>(it - names.begin());
}

/// The seed of bed `bed` (0-based, below kConditionBedStride) of the condition ranked `rank`
/// (condition_rank): first + bed when shared, first + rank · kConditionBedStride + bed per
/// condition. std::invalid_argument for a bed outside [0, stride) or a seed past 2⁶⁴ − 1.
inline std::uint64_t bed_seed(std::uint64_t first, BedSharing sharing, std::size_t rank, int bed) {
  if (bed < 0 || static_cast<std::uint64_t>(bed) >= kConditionBedStride)
    throw std::invalid_argument("bed_seed: bed " + std::to_string(bed) + " outside [0, " +
                                std::to_string(kConditionBedStride) + ")");
  if (sharing == BedSharing::per_condition &&
      rank >
          (std::numeric_limits<std::uint64_t>::max() - kConditionBedStride) / kConditionBedStride)
    throw std::invalid_argument("bed_seed: condition rank " + std::to_string(rank) + " too large");
  const std::uint64_t offset = (sharing == BedSharing::shared ? 0 : rank * kConditionBedStride) +
                               static_cast<std::uint64_t>(bed);
  if (first > std::numeric_limits<std::uint64_t>::max() - offset)
    throw std::invalid_argument("bed_seed: seed " + std::to_string(first) + " + " +
                                std::to_string(offset) + " is past 2^64 - 1");
  return first + offset;
}

}  // namespace furrow::diagnosis
