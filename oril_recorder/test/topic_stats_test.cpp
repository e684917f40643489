#include "oril_recorder/topic_stats.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "oril_recorder/header_prefix.h"

namespace oril_recorder {
namespace {

TEST(SeqTracker, CountsMissingMessagesPerPublisher) {
  SeqTracker tracker;
  EXPECT_EQ(tracker.Observe("img", "/cam", 7), 0u);  // first: no gap
  EXPECT_EQ(tracker.Observe("img", "/cam", 8), 0u);
  EXPECT_EQ(tracker.Observe("img", "/cam", 12), 3u);  // 9, 10, 11 missing
  // Another publisher on the same topic has its own sequence.
  EXPECT_EQ(tracker.Observe("img", "/other", 100), 0u);
  EXPECT_EQ(tracker.Observe("img", "/cam", 13), 0u);
  // A restarted publisher starts again: not a gap.
  EXPECT_EQ(tracker.Observe("img", "/cam", 0), 0u);
  EXPECT_EQ(tracker.Observe("img", "/cam", 2), 1u);
}

TEST(TopicStats, AccumulatesCountsStampsAndGaps) {
  TopicStats stats;
  MessageInfo info;
  info.datatype = "sensor_msgs/Image";
  info.bytes = 100;
  stats.AddRecorded(info, 2000000000);
  info.seq_missing_before = 4;
  stats.AddRecorded(info, 1000000000);  // out of order
  info.seq_missing_before = 0;
  stats.AddRecorded(info, 3000000000);
  EXPECT_EQ(stats.datatype, "sensor_msgs/Image");
  EXPECT_EQ(stats.count, 3u);
  EXPECT_EQ(stats.bytes, 300u);
  EXPECT_EQ(stats.first_ns, 1000000000);
  EXPECT_EQ(stats.last_ns, 3000000000);
  EXPECT_EQ(stats.seq_missing, 4u);
  EXPECT_EQ(stats.seq_gaps, 1u);
  EXPECT_DOUBLE_EQ(stats.RateHz(), 1.0);  // 2 intervals over 2 s
}

TEST(MessageTime, PrefersHeaderStampWhenSet) {
  MessageInfo info;
  info.receive_ns = 5;
  EXPECT_EQ(MessageTimeNs(info, true), 5);
  info.stamp_ns = 3;
  EXPECT_EQ(MessageTimeNs(info, true), 3);
  EXPECT_EQ(MessageTimeNs(info, false), 5);
}

TEST(HeaderPrefix, RecognisesDefinitionsThatStartWithAHeader) {
  EXPECT_TRUE(DefinitionStartsWithHeader(
      "# comment\n\nHeader header\nuint32 height\n"));
  EXPECT_TRUE(DefinitionStartsWithHeader("std_msgs/Header header\n"));
  EXPECT_FALSE(DefinitionStartsWithHeader(
      "geometry_msgs/TransformStamped[] transforms\n"));
  EXPECT_FALSE(DefinitionStartsWithHeader("time clock\n"));
  EXPECT_FALSE(DefinitionStartsWithHeader("int32 a\nHeader header\n"));
  EXPECT_FALSE(DefinitionStartsWithHeader(""));
  // Constants are not serialized (oril_msgs/EpisodeEvent, Marker, ...).
  EXPECT_TRUE(DefinitionStartsWithHeader(
      "uint8 START=0\nint8 OUTCOME_UNKNOWN=-1  # why\nHeader header\n"));
  EXPECT_TRUE(DefinitionStartsWithHeader(
      "string NAME=a # b\nstd_msgs/Header header\n"));
  EXPECT_FALSE(DefinitionStartsWithHeader("uint8 A=1\nuint8 a\n"));
}

TEST(HeaderPrefix, ReadsSeqAndStampLittleEndian) {
  const std::vector<uint8_t> bytes = {0x05, 0x00, 0x00, 0x00,  // seq 5
                                      0x02, 0x00, 0x00, 0x00,  // sec 2
                                      0x10, 0x00, 0x00, 0x00,  // nsec 16
                                      0xff};
  const auto prefix = ParseHeaderPrefix(bytes.data(), bytes.size());
  ASSERT_TRUE(prefix.has_value());
  EXPECT_EQ(prefix->seq, 5u);
  EXPECT_EQ(prefix->stamp_ns, 2000000016);
  EXPECT_FALSE(ParseHeaderPrefix(bytes.data(), 11).has_value());
  EXPECT_FALSE(ParseHeaderPrefix(nullptr, 20).has_value());
}

TEST(ParseTfMessageStamp, ReadsTheFirstTransformsStamp) {
  const std::vector<uint8_t> tf = {0x01, 0x00, 0x00, 0x00,  // 1 transform
                                   0x07, 0x00, 0x00, 0x00,  // header.seq
                                   0x03, 0x00, 0x00, 0x00,  // sec 3
                                   0x20, 0x00, 0x00, 0x00,  // nsec 32
                                   0x00};
  const auto stamp = ParseTfMessageStamp(tf.data(), tf.size());
  ASSERT_TRUE(stamp.has_value());
  EXPECT_EQ(*stamp, 3000000032);
  const std::vector<uint8_t> empty = {0, 0, 0, 0};
  EXPECT_FALSE(ParseTfMessageStamp(empty.data(), empty.size()).has_value());
  EXPECT_FALSE(ParseTfMessageStamp(tf.data(), 10).has_value());
}

}  // namespace
}  // namespace oril_recorder
