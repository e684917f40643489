#include "oril_learning/core/step_alignment.h"

#include <gtest/gtest.h>

namespace oril_learning {
namespace {

const std::vector<int64_t> kStamps = {100, 200, 300};

TEST(LatestAtOrBefore, ExactStampMatches) {
  EXPECT_EQ(LatestAtOrBefore(kStamps, 200, 0), 1);
}

TEST(LatestAtOrBefore, TakesTheLatestEarlierStampWithinTolerance) {
  EXPECT_EQ(LatestAtOrBefore(kStamps, 250, 50), 1);
  EXPECT_EQ(LatestAtOrBefore(kStamps, 1000, 700), 2);
}

TEST(LatestAtOrBefore, NeverTakesALaterStamp) {
  EXPECT_EQ(LatestAtOrBefore(kStamps, 99, 1000), -1);
}

TEST(LatestAtOrBefore, OutsideToleranceIsMissing) {
  EXPECT_EQ(LatestAtOrBefore(kStamps, 251, 50), -1);
  EXPECT_EQ(LatestAtOrBefore({}, 5, 5), -1);
}

}  // namespace
}  // namespace oril_learning
