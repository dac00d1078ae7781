// The run's noise seed (campaign.hpp run_seed): the baseline's the seed's alone, as it always
// was; every other run's its mode's and its number's, so that no two runs of a launch draw the
// same noise and a mode's runs do not move when other modes are added.
#include <gtest/gtest.h>

#include <set>

#include "quell/launch/campaign.hpp"

namespace quell::launch {
namespace {

TEST(RunSeed, TheBaselinesIsTheSeedsAloneAndEveryOtherRunHasItsOwn) {
  EXPECT_EQ(run_seed(1, "none", 0), 1000003u);
  EXPECT_EQ(run_seed(7, "none", 0), 7u * 1000003u);
  std::set<uint64_t> seen;
  for (uint64_t seed : {0ull, 1ull, 2ull, 9223372036854775807ull}) {
    seen.insert(run_seed(seed, "none", 0));
    for (const auto& mode : modes()) {
      for (uint32_t n = 1; n <= 50; ++n) seen.insert(run_seed(seed, mode.name, n));
    }
  }
  EXPECT_EQ(seen.size(), 4u * (1 + 50 * modes().size()));
  // A mode's seeds are the same whatever the launch holds: the function has no other input.
  EXPECT_EQ(run_seed(5, "mlist", 3), run_seed(5, "mlist", 3));
  EXPECT_NE(run_seed(5, "mlist", 3), run_seed(6, "mlist", 3));
}

}  // namespace
}  // namespace quell::launch
