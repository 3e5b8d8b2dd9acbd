// Which bed each condition's passes run over (diagnosis/bed_seeds.h).
#include "diagnosis/bed_seeds.h"

#include <catch2/catch.hpp>

#include <limits>
#include <set>

using namespace furrow::diagnosis;

TEST_CASE(
    "bed seeds: shared puts bed s of every condition on one seed and per_condition gives "
    "each condition seeds of its own",
    "[diagnosis]") {
  const std::vector<std::string> names = {"uphill", "downhill", "uphill_7kmh"};
  // Ranks by name, whatever the order given: downhill < uphill < uphill_7kmh.
  CHECK(condition_rank(names, "downhill") == 0);
  CHECK(condition_rank(names, "uphill") == 1);
  CHECK(condition_rank(names, "uphill_7kmh") == 2);
  CHECK(condition_rank({"uphill_7kmh", "downhill", "uphill"}, "uphill") == 1);
  CHECK_THROWS_WITH(condition_rank(names, "level"), Catch::Contains("no condition 'level'"));

  CHECK(bed_seed(11, BedSharing::shared, 2, 3) == 14);
  CHECK(bed_seed(11, BedSharing::per_condition, 0, 3) == 14);
  CHECK(bed_seed(11, BedSharing::per_condition, 2, 3) == 11 + 2 * kConditionBedStride + 3);
  // Per condition, no two (condition, bed) pairs of sixteen beds share a seed; shared, the
  // conditions share all sixteen.
  std::set<std::uint64_t> own, one;
  for (std::size_t c = 0; c < 3; ++c)
    for (int s = 0; s < 16; ++s) {
      own.insert(bed_seed(11, BedSharing::per_condition, c, s));
      one.insert(bed_seed(11, BedSharing::shared, c, s));
    }
  CHECK(own.size() == 48);
  CHECK(one.size() == 16);
  CHECK(std::string(bed_sharing_name(BedSharing::per_condition)) == "per_condition");
  CHECK(std::string(bed_sharing_name(BedSharing::shared)) == "shared");
}

TEST_CASE("bed seeds: a bed outside the stride or a seed past 2^64 - 1 is refused", "[diagnosis]") {
  CHECK_THROWS_WITH(bed_seed(11, BedSharing::shared, 0, -1), Catch::Contains("bed -1 outside"));
  CHECK_THROWS_WITH(
      bed_seed(11, BedSharing::per_condition, 0, static_cast<int>(kConditionBedStride)),
      Catch::Contains("outside [0, 100000)"));
  const std::uint64_t top = std::numeric_limits<std::uint64_t>::max();
  CHECK(bed_seed(top - 5, BedSharing::shared, 9, 5) == top);
  CHECK_THROWS_WITH(bed_seed(top - 5, BedSharing::shared, 0, 6), Catch::Contains("past 2^64 - 1"));
  CHECK_THROWS_WITH(bed_seed(top - kConditionBedStride, BedSharing::per_condition, 1, 1),
                    Catch::Contains("past 2^64 - 1"));
  CHECK_THROWS_WITH(bed_seed(1, BedSharing::per_condition, top / 2, 0),
                    Catch::Contains("too large"));
}
