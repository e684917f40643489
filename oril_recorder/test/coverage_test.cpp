#include "oril_recorder/coverage.h"

#include <gtest/gtest.h>

namespace oril_recorder {
namespace {

constexpr int64_t kSecond = 1000000000;
constexpr int64_t kPeriod = kSecond / 20;  // a 20 Hz stream
constexpr int64_t kStart = 1 * kSecond;
constexpr int64_t kEnd = kStart + 200 * kPeriod;

// Times of a 20 Hz stream from `first` to `last` (inclusive), every step
// except those in [skip_from, skip_to).
std::vector<int64_t> Stream(int64_t first, int64_t last, int64_t skip_from = 0,
                            int64_t skip_to = 0) {
  std::vector<int64_t> times;
  for (int64_t t = first; t <= last; t += kPeriod) {
    if (t >= skip_from && t < skip_to) continue;
    times.push_back(t);
  }
  return times;
}

TEST(Coverage, AStreamOverTheWholeEpisodeIsComplete) {
  // Observations at START..END, commands at START..END - one period.
  const TopicTimes times = {{"/joint_states", Stream(kStart, kEnd)},
                            {"/command", Stream(kStart, kEnd - kPeriod)}};
  EXPECT_TRUE(CoverageProblems(times, kStart, kEnd, {}).empty());
}

TEST(Coverage, ALateFirstMessageSaysHowManyAreMissing) {
  // The case: START 1.05 s, first joint_states at 1.25 s.
  const int64_t start = kStart + kPeriod;
  const TopicTimes times = {
      {"/joint_states", Stream(start + 4 * kPeriod, kEnd)}};
  const auto problems = CoverageProblems(times, start, kEnd, {});
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0],
            "/joint_states starts 0.20 s after START: ~4 messages missing");
  // One period late is within the tolerance.
  EXPECT_TRUE(
      CoverageProblems({{"/joint_states", Stream(start + kPeriod, kEnd)}},
                       start, kEnd, {})
          .empty());
}

TEST(Coverage, AnEarlyLastMessageAndAGapAreProblems) {
  const auto early = CoverageProblems(
      {{"/tf", Stream(kStart, kEnd - 10 * kPeriod)}}, kStart, kEnd, {});
  ASSERT_EQ(early.size(), 1u);
  EXPECT_EQ(early[0], "/tf ends 0.50 s before END: ~10 messages missing");
  // Four missing steps leave an interval of 5 periods; three missing (an
  // interval of 4) still exceed 3 periods + half; two do not.
  const int64_t at = kStart + 50 * kPeriod;
  const auto gap = CoverageProblems(
      {{"/tf", Stream(kStart, kEnd, at, at + 4 * kPeriod)}}, kStart, kEnd, {});
  ASSERT_EQ(gap.size(), 1u);
  EXPECT_EQ(gap[0], "/tf has a gap of 0.25 s: ~4 messages missing");
  EXPECT_EQ(
      CoverageProblems({{"/tf", Stream(kStart, kEnd, at, at + 3 * kPeriod)}},
                       kStart, kEnd, {})
          .size(),
      1u);
  EXPECT_TRUE(
      CoverageProblems({{"/tf", Stream(kStart, kEnd, at, at + 2 * kPeriod)}},
                       kStart, kEnd, {})
          .empty());
}

TEST(Coverage, ACameraAtHalfTheControlRateCoversAtItsOwnRate) {
  std::vector<int64_t> camera;
  for (int64_t t = kStart; t <= kEnd; t += 2 * kPeriod) camera.push_back(t);
  EXPECT_TRUE(
      CoverageProblems({{"/camera/image_raw", camera}}, kStart, kEnd, {})
          .empty());
}

TEST(Coverage, AConfiguredRateHoldsASilentOrSparseTopicToIt) {
  // Learned: 2 messages have no rate. Configured at 20 Hz: a problem.
  const TopicTimes sparse = {{"/camera/image_raw", {kStart, kEnd}}};
  EXPECT_TRUE(CoverageProblems(sparse, kStart, kEnd, {}).empty());
  EXPECT_FALSE(
      CoverageProblems(sparse, kStart, kEnd, {{"/camera/image_raw", 20.0}})
          .empty());
  const auto silent = CoverageProblems({{"/camera/image_raw", {}}}, kStart,
                                       kEnd, {{"/camera/image_raw", 20.0}});
  ASSERT_EQ(silent.size(), 1u);
  EXPECT_EQ(silent[0], "/camera/image_raw has no message in the episode");
}

}  // namespace
}  // namespace oril_recorder
