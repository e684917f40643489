#include "oril_recorder/episode_cutter.h"

#include <gtest/gtest.h>

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace oril_recorder {
namespace {

constexpr int64_t kSecond = 1000000000;
constexpr int64_t kPostroll = kSecond / 2;

// Records what the cutter asks of a sink; optionally fails.
class RecordingSink : public EpisodeSink {
 public:
  void Open(const EpisodeSummary& s) override {
    if (fail_open) throw std::runtime_error("dir not writable");
    EXPECT_EQ(s.status, EpisodeStatus::kRecording);
    written[s.episode_id];
  }
  void Write(const std::string& id, const QueuedMessage& m,
             int64_t time_ns) override {
    if (fail_write_after >= 0 &&
        static_cast<int>(written[id].size()) >= fail_write_after) {
      throw std::runtime_error("No space left on device");
    }
    written[id].push_back(m.info.topic);
    times[id].push_back(time_ns);
  }
  void Close(const EpisodeSummary& s) override { closed.push_back(s); }

  bool fail_open = false;
  int fail_write_after = -1;
  std::map<std::string, std::vector<std::string>> written;
  std::map<std::string, std::vector<int64_t>> times;  // bag time [ns]
  std::vector<EpisodeSummary> closed;
};

struct Fixture : public ::testing::Test {
  Fixture()
      : cutter(Options(), &sink, [this](LogLevel level, const std::string& s) {
          logs.push_back(s);
          if (level != LogLevel::kInfo) problems.push_back(s);
        }) {}
  static CutterOptions Options() {
    CutterOptions o;
    o.postroll_wall_ns = kPostroll;
    o.preroll_ns = kSecond;
    return o;
  }
  static QueuedMessage Msg(const std::string& topic, int64_t stamp_ns,
                           int64_t receive_ns) {
    QueuedMessage m;
    m.info.topic = topic;
    m.info.datatype = "t/" + topic;
    m.info.stamp_ns = stamp_ns;
    m.info.receive_ns = receive_ns;
    m.info.bytes = 10;
    return m;
  }
  void Event(bool start, const std::string& id, int64_t stamp, int64_t wall,
             int outcome = kOutcomeUnknown) {
    EpisodeEventInfo e;
    e.start = start;
    e.episode_id = id;
    e.task = "lift";
    e.source = "teleop";
    e.outcome = outcome;
    e.stamp_ns = stamp;
    cutter.OnEvent(e, Msg("episode", stamp, stamp), wall);
  }
  size_t Count(const std::string& id, const std::string& topic) {
    size_t n = 0;
    for (const auto& t : sink.written[id]) n += t == topic ? 1 : 0;
    return n;
  }

  RecordingSink sink;
  std::vector<std::string> logs;
  std::vector<std::string> problems;
  EpisodeCutter cutter;
};

TEST_F(Fixture, EpisodeHoldsItsWindowAndBothEvents) {
  cutter.OnMessage(Msg("img", 1 * kSecond, 1 * kSecond), 0);  // before
  Event(true, "a", 2 * kSecond, 0);
  for (int i = 0; i < 10; ++i) {  // [START, END): not the one at END
    const int64_t t = 2 * kSecond + i * kSecond / 10;
    cutter.OnMessage(Msg("img", t, t), 0);
  }
  Event(false, "a", 3 * kSecond, 0, kOutcomeSuccess);
  EXPECT_TRUE(sink.closed.empty()) << "closes only after the post-roll";
  cutter.OnMessage(Msg("img", 3 * kSecond + 1, 3 * kSecond), 1);  // after
  cutter.Tick(kPostroll);
  ASSERT_EQ(sink.closed.size(), 1u);
  const EpisodeSummary& s = sink.closed[0];
  EXPECT_EQ(s.status, EpisodeStatus::kComplete);
  EXPECT_EQ(s.outcome, kOutcomeSuccess);
  EXPECT_EQ(s.topics.at("img").count, 10u);
  EXPECT_EQ(s.topics.at("episode").count, 2u);
  EXPECT_EQ(Count("a", "img"), 10u);
  EXPECT_EQ(sink.written["a"].front(), "episode");
  EXPECT_TRUE(problems.empty());
}

TEST_F(Fixture, BagTimeIsTheMessagesStampSoReplayKeepsItsClock) {
  // A lockstep recorder receives a whole episode within one tick of its
  // clock: written at the receive time, `rosbag play` would burst it out.
  Event(true, "r", 2 * kSecond, 0);
  for (int i = 0; i < 5; ++i) {
    cutter.OnMessage(Msg("img", 2 * kSecond + i * kSecond / 20, 2 * kSecond),
                     0);
  }
  cutter.OnMessage(Msg("clock_like", 0, 2 * kSecond + 7), 0);  // no stamp
  Event(false, "r", 3 * kSecond, 0);
  cutter.Tick(kPostroll);
  ASSERT_EQ(sink.closed.size(), 1u);
  const std::vector<int64_t> expected = {
      2 * kSecond,                     // START
      2 * kSecond,                     // the stamps, not the receive times
      2 * kSecond + kSecond / 20,      //
      2 * kSecond + 2 * kSecond / 20,  //
      2 * kSecond + 3 * kSecond / 20,  //
      2 * kSecond + 4 * kSecond / 20,  //
      2 * kSecond + 7,                 // no stamp: when it arrived
      3 * kSecond};                    // END
  EXPECT_EQ(sink.times["r"], expected);
}

TEST_F(Fixture, LateStartPicksUpPrerolledMessagesAndLateOnesArriveInPostroll) {
  // Observations stamped at/after START arrive before the START event.
  cutter.OnMessage(Msg("img", 5 * kSecond, 5 * kSecond), 0);
  cutter.OnMessage(Msg("img", 5 * kSecond + 10, 5 * kSecond + 10), 0);
  cutter.OnMessage(Msg("img", 4 * kSecond, 4 * kSecond), 0);  // earlier
  Event(true, "b", 5 * kSecond, 0);
  Event(false, "b", 6 * kSecond, 10);
  // The last observation of the episode arrives after its END.
  cutter.OnMessage(Msg("img", 6 * kSecond - 1, 6 * kSecond - 1), 20);
  cutter.Tick(10 + kPostroll);
  ASSERT_EQ(sink.closed.size(), 1u);
  EXPECT_EQ(sink.closed[0].topics.at("img").count, 3u);
  EXPECT_EQ(sink.closed[0].status, EpisodeStatus::kComplete);
}

TEST_F(Fixture, BackToBackEpisodesSplitByStamp) {
  Event(true, "e1", 1 * kSecond, 0);
  cutter.OnMessage(Msg("img", 1 * kSecond + 5, 0), 0);
  Event(false, "e1", 2 * kSecond, 0);
  Event(true, "e2", 2 * kSecond + 1, 0);
  // Out of order across the boundary: each goes to its own episode.
  cutter.OnMessage(Msg("img", 2 * kSecond + 100, 0), 0);
  cutter.OnMessage(Msg("img", 2 * kSecond - 100, 0), 0);
  Event(false, "e2", 3 * kSecond, 0);
  cutter.Tick(kPostroll);
  ASSERT_EQ(sink.closed.size(), 2u);
  EXPECT_EQ(Count("e1", "img"), 2u);
  EXPECT_EQ(Count("e2", "img"), 1u);
}

TEST_F(Fixture, StepStampedAtEndBelongsOnlyToTheNextEpisode) {
  // A lockstep simulator stamps the next episode's first step at the
  // previous END; that step may arrive before the next START.
  Event(true, "e1", 1 * kSecond, 0);
  cutter.OnMessage(Msg("img", 2 * kSecond - 1, 0), 0);
  Event(false, "e1", 2 * kSecond, 0);
  cutter.OnMessage(Msg("img", 2 * kSecond, 0), 0);
  Event(true, "e2", 2 * kSecond, 0);
  cutter.OnMessage(Msg("img", 2 * kSecond, 0), 0);  // START first this time
  Event(false, "e2", 3 * kSecond, 0);
  cutter.Tick(kPostroll);
  ASSERT_EQ(sink.closed.size(), 2u);
  EXPECT_EQ(Count("e1", "img"), 1u);
  EXPECT_EQ(Count("e2", "img"), 2u);
  EXPECT_TRUE(sink.closed[0].warnings.empty());
}

TEST_F(Fixture, EndWithoutStartIsAWarningAndRecordsNothing) {
  Event(false, "ghost", kSecond, 0);
  cutter.Tick(kSecond);
  EXPECT_TRUE(sink.written.empty());
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("without START"), std::string::npos);
  EXPECT_NE(problems[0].find("ghost"), std::string::npos);
}

TEST_F(Fixture, EndOfAnotherEpisodeIsIgnored) {
  Event(true, "real", kSecond, 0);
  Event(false, "other", 2 * kSecond, 0);
  EXPECT_EQ(cutter.RecordingEpisode(), "real");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("'other' while recording 'real'"),
            std::string::npos);
}

TEST_F(Fixture, StartWhileRecordingClosesTheFirstAsIncomplete) {
  Event(true, "first", kSecond, 0);
  cutter.OnMessage(Msg("img", kSecond + 1, 0), 0);
  Event(true, "second", 2 * kSecond, 0);
  EXPECT_EQ(cutter.RecordingEpisode(), "second");
  cutter.Tick(kPostroll);
  ASSERT_EQ(sink.closed.size(), 1u);
  EXPECT_EQ(sink.closed[0].episode_id, "first");
  EXPECT_EQ(sink.closed[0].status, EpisodeStatus::kIncomplete);
  ASSERT_FALSE(sink.closed[0].problems.empty());
  EXPECT_NE(sink.closed[0].problems[0].find("second"), std::string::npos);
  EXPECT_FALSE(problems.empty());
}

TEST_F(Fixture, RepeatedOrInvalidIdsAreRefused) {
  Event(true, "../escape", kSecond, 0);
  EXPECT_TRUE(sink.written.empty());
  Event(true, "x", kSecond, 0);
  Event(false, "x", 2 * kSecond, 0);
  cutter.Tick(kPostroll);
  Event(true, "x", 3 * kSecond, kPostroll);
  EXPECT_EQ(cutter.RecordingEpisode(), "");
  EXPECT_EQ(problems.size(), 2u);
}

TEST_F(Fixture, OpenFailureMeansNotRecordingAndSaysSo) {
  sink.fail_open = true;
  Event(true, "nodir", kSecond, 0);
  EXPECT_EQ(cutter.RecordingEpisode(), "");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("NOT being recorded"), std::string::npos);
  EXPECT_NE(problems[0].find("dir not writable"), std::string::npos);
}

TEST_F(Fixture, WriteFailureMarksIncompleteAndCountsTheLoss) {
  sink.fail_write_after = 3;
  Event(true, "full", kSecond, 0);
  for (int i = 1; i <= 5; ++i) {
    cutter.OnMessage(Msg("img", kSecond + i, 0), 0);
  }
  Event(false, "full", 2 * kSecond, 0);
  cutter.Tick(kPostroll);
  ASSERT_EQ(sink.closed.size(), 1u);
  const EpisodeSummary& s = sink.closed[0];
  EXPECT_EQ(s.status, EpisodeStatus::kIncomplete);
  EXPECT_EQ(s.topics.at("img").count, 2u);
  EXPECT_EQ(s.topics.at("img").write_failed, 3u);
  EXPECT_EQ(s.topics.at("episode").write_failed, 1u);
  ASSERT_EQ(s.problems.size(), 1u);
  EXPECT_NE(s.problems[0].find("No space left"), std::string::npos);
}

TEST_F(Fixture, DropsAreAttributedToTheEpisodeByTime) {
  Event(true, "d", kSecond, 0);
  MessageInfo dropped;
  dropped.topic = "img";
  dropped.stamp_ns = kSecond + 3;
  cutter.OnDropped(dropped);
  dropped.stamp_ns = kSecond / 2;  // before the episode: not its loss
  cutter.OnDropped(dropped);
  Event(false, "d", 2 * kSecond, 0);
  cutter.Tick(kPostroll);
  // Dropped before its START arrived, but inside the episode: counted.
  dropped.stamp_ns = 3 * kSecond + 5;
  cutter.OnDropped(dropped);
  Event(true, "d2", 3 * kSecond, kPostroll);
  Event(false, "d2", 4 * kSecond, kPostroll);
  cutter.Tick(2 * kPostroll);
  ASSERT_EQ(sink.closed.size(), 2u);
  EXPECT_EQ(sink.closed[1].topics.at("img").dropped, 1u);
  EXPECT_EQ(sink.closed[0].topics.at("img").dropped, 1u);
  EXPECT_EQ(sink.closed[0].TotalDropped(), 1u);
  // Drops do not make a bag incomplete; they are reported and warned.
  EXPECT_EQ(sink.closed[0].status, EpisodeStatus::kComplete);
  EXPECT_FALSE(problems.empty());
}

TEST_F(Fixture, ShutdownClosesTheRunningEpisodeAsIncomplete) {
  Event(true, "cut", kSecond, 0);
  cutter.OnMessage(Msg("img", kSecond + 1, 0), 0);
  cutter.Shutdown("recorder stopped by SIGINT");
  ASSERT_EQ(sink.closed.size(), 1u);
  EXPECT_EQ(sink.closed[0].status, EpisodeStatus::kIncomplete);
  EXPECT_EQ(sink.closed[0].problems.at(0), "recorder stopped by SIGINT");
  EXPECT_TRUE(cutter.OpenEpisodes().empty());
}

TEST_F(Fixture, LatchedStateIsRepeatedAtEveryEpisodeStart) {
  QueuedMessage tf_static = Msg("tf_static", 0, kSecond / 10);
  tf_static.info.latched = true;
  cutter.OnMessage(tf_static, 0);
  for (int i = 0; i < 20; ++i) {  // pushes it out of the pre-roll
    cutter.OnMessage(Msg("img", (i + 1) * kSecond, 0), 0);
  }
  Event(true, "l1", 30 * kSecond, 0);
  Event(false, "l1", 31 * kSecond, 0);
  Event(true, "l2", 32 * kSecond, 0);
  Event(false, "l2", 33 * kSecond, 0);
  cutter.Tick(kPostroll);
  EXPECT_EQ(Count("l1", "tf_static"), 1u);
  EXPECT_EQ(Count("l2", "tf_static"), 1u);
  EXPECT_EQ(Count("l1", "img"), 0u);
}

TEST_F(Fixture, LateStartWithNothingEvictedIsComplete) {
  // A loaded machine, a simulator 50x faster than real time: START reaches
  // the recorder 10 s (message time) after its stamp, but behind every
  // observation of the episode, all of which the pre-roll still holds.
  cutter.OnMessage(Msg("img", kSecond, 10 * kSecond), 0);
  cutter.OnMessage(Msg("img", kSecond + kSecond / 2, 10 * kSecond), 0);
  EpisodeEventInfo e;
  e.episode_id = "late";
  e.stamp_ns = kSecond;
  cutter.OnEvent(e, Msg("episode", kSecond, 10 * kSecond), 0);
  e.start = false;
  e.stamp_ns = 2 * kSecond;
  cutter.OnEvent(e, Msg("episode", 2 * kSecond, 11 * kSecond), 0);
  cutter.Tick(kPostroll);
  ASSERT_EQ(sink.closed.size(), 1u);
  EXPECT_EQ(sink.closed[0].status, EpisodeStatus::kComplete);
  EXPECT_TRUE(sink.closed[0].problems.empty());
  EXPECT_EQ(Count("late", "img"), 2u);
  EXPECT_TRUE(problems.empty()) << problems.front();
}

TEST_F(Fixture, LateStartAfterEvictionsIsIncompleteAndSaysWhat) {
  // 2.5 s of the episode arrive before its START; the 1 s pre-roll keeps
  // only the last second of them.
  for (int i = 0; i <= 25; ++i) {
    const int64_t t = kSecond + i * kSecond / 10;
    cutter.OnMessage(Msg("img", t, t), 0);
  }
  EpisodeEventInfo e;
  e.episode_id = "late";
  e.stamp_ns = kSecond;
  cutter.OnEvent(e, Msg("episode", kSecond, 4 * kSecond), 0);
  e.start = false;
  e.stamp_ns = 4 * kSecond;
  cutter.OnEvent(e, Msg("episode", 4 * kSecond, 4 * kSecond), 0);
  cutter.Tick(kPostroll);
  ASSERT_EQ(sink.closed.size(), 1u);
  const EpisodeSummary& s = sink.closed[0];
  EXPECT_EQ(s.status, EpisodeStatus::kIncomplete);
  // The loss first, then what it did to the topic's coverage (it starts at
  // 2.5 s and ends at 3.5 s of an episode over [1, 4] s).
  ASSERT_EQ(s.problems.size(), 3u);
  EXPECT_EQ(s.problems[1],
            "img starts 1.50 s after START: ~15 messages missing");
  EXPECT_EQ(s.problems[2], "img ends 0.50 s before END: ~5 messages missing");
  // Stamps 1.0 .. 2.4 s left the buffer (older than 3.5 - 1 s): 15.
  EXPECT_NE(s.problems[0].find("lost its beginning: 15 messages"),
            std::string::npos)
      << s.problems[0];
  EXPECT_NE(s.problems[0].find("(img)"), std::string::npos) << s.problems[0];
  EXPECT_NE(s.problems[0].find("pre-roll"), std::string::npos);
  EXPECT_EQ(Count("late", "img"), 11u);
}

TEST_F(Fixture, PrerollHoldsAWallSecondOfAFastSimulator) {
  // 50x real time: 5 s of message time arrive within 0.1 s wall, then the
  // START (stamped at the first of them). With the wall bound nothing is
  // evicted and the episode is whole.
  CutterOptions o = Options();
  o.preroll_wall_ns = kSecond;
  RecordingSink s2;
  EpisodeCutter c2(o, &s2, [](LogLevel, const std::string&) {});
  for (int i = 0; i <= 50; ++i) {
    const int64_t t = kSecond + i * kSecond / 10;
    c2.OnMessage(Msg("img", t, t), i * kSecond / 500);
  }
  EpisodeEventInfo e;
  e.episode_id = "fast";
  e.stamp_ns = kSecond;
  c2.OnEvent(e, Msg("episode", kSecond, 6 * kSecond), kSecond / 10);
  e.start = false;
  e.stamp_ns = 6 * kSecond;
  c2.OnEvent(e, Msg("episode", 6 * kSecond, 6 * kSecond), kSecond / 10);
  c2.Tick(kSecond);
  ASSERT_EQ(s2.closed.size(), 1u);
  EXPECT_EQ(s2.closed[0].status, EpisodeStatus::kComplete)
      << s2.closed[0].problems.at(0);
  EXPECT_EQ(s2.closed[0].topics.at("img").count, 51u);
  // More than a wall second late: now they are gone, and it says so.
  RecordingSink s3;
  EpisodeCutter c3(o, &s3, [](LogLevel, const std::string&) {});
  for (int i = 0; i <= 50; ++i) {
    const int64_t t = kSecond + i * kSecond / 10;
    c3.OnMessage(Msg("img", t, t), i * kSecond / 10);  // real time
  }
  e.start = true;
  e.stamp_ns = kSecond;
  c3.OnEvent(e, Msg("episode", kSecond, 6 * kSecond), 5 * kSecond);
  c3.Shutdown("stop");
  ASSERT_EQ(s3.closed.size(), 1u);
  EXPECT_NE(s3.closed[0].problems.at(0).find("lost its beginning: 40"),
            std::string::npos)
      << s3.closed[0].problems.at(0);
}

TEST_F(Fixture, LateEndAfterLaterMessagesIsAWarningInTheSummary) {
  Event(true, "slow", kSecond, 0);
  cutter.OnMessage(Msg("img", kSecond + 10, kSecond + 10), 0);
  // The next episode's messages are processed before this END.
  cutter.OnMessage(Msg("img", 2 * kSecond + 10, 2 * kSecond + 10), 0);
  cutter.OnMessage(Msg("img", 2 * kSecond + 20, 2 * kSecond + 20), 0);
  Event(false, "slow", 2 * kSecond, 0);
  // At END's own stamp is inside (the next START shares it).
  Event(true, "next", 2 * kSecond, 0);
  Event(false, "next", 3 * kSecond, 0);
  cutter.Tick(kPostroll);
  ASSERT_EQ(sink.closed.size(), 2u);
  const EpisodeSummary& s = sink.closed[0];
  // Nothing of it is lost: complete, with a warning.
  EXPECT_EQ(s.status, EpisodeStatus::kComplete);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("END arrived late: 2 messages stamped after"),
            std::string::npos)
      << s.warnings[0];
  EXPECT_EQ(sink.closed[1].status, EpisodeStatus::kComplete);
  EXPECT_TRUE(sink.closed[1].warnings.empty());
  EXPECT_EQ(Count("next", "img"), 2u);  // from the pre-roll
}

TEST_F(Fixture, EvictionsOfAnEarlierTimeDoNotCountAgainstALateStart) {
  for (int i = 0; i <= 30; ++i) {  // 0 .. 3 s, before the episode
    const int64_t t = i * kSecond / 10;
    cutter.OnMessage(Msg("img", t, t), 0);
  }
  EpisodeEventInfo e;
  e.episode_id = "ok";
  e.stamp_ns = 3 * kSecond;
  cutter.OnEvent(e, Msg("episode", 3 * kSecond, 20 * kSecond), 0);
  cutter.Shutdown("stop");
  ASSERT_EQ(sink.closed.size(), 1u);
  ASSERT_EQ(sink.closed[0].problems.size(), 1u);
  EXPECT_EQ(sink.closed[0].problems[0], "stop");
}

TEST_F(Fixture, StartStampedBeforeTheRecorderStartedIsIncomplete) {
  // A latched START replayed to a recorder that joined after it.
  CutterOptions o = Options();
  o.recording_since_ns = 5 * kSecond;
  RecordingSink s2;
  EpisodeCutter c2(o, &s2, [](LogLevel, const std::string&) {});
  EpisodeEventInfo e;
  e.episode_id = "old";
  e.stamp_ns = kSecond;
  c2.OnEvent(e, Msg("episode", kSecond, 5 * kSecond), 0);
  e.start = false;
  e.stamp_ns = 6 * kSecond;
  c2.OnEvent(e, Msg("episode", 6 * kSecond, 6 * kSecond), 0);
  c2.Tick(kPostroll);
  ASSERT_EQ(s2.closed.size(), 1u);
  EXPECT_EQ(s2.closed[0].status, EpisodeStatus::kIncomplete);
  EXPECT_NE(s2.closed[0].problems.at(0).find(
                "joined late: START is stamped 4.000 s before the recorder "
                "started recording"),
            std::string::npos)
      << s2.closed[0].problems.at(0);
}

TEST_F(Fixture, UnknownRecordingStartIsTheFirstReceiveTime) {
  // Sim time before the first /clock: ros::Time::now() was 0 at start-up.
  // Messages received at clock 0 do not count; the first received at 5 s
  // does, so a latched START of 1 s replayed after it joined late.
  cutter.OnMessage(Msg("img", kSecond / 2, 0), 0);
  cutter.OnMessage(Msg("img", 5 * kSecond, 5 * kSecond), 0);
  EpisodeEventInfo e;
  e.episode_id = "replayed";
  e.stamp_ns = kSecond;
  cutter.OnEvent(e, Msg("episode", kSecond, 5 * kSecond), 0);
  cutter.Shutdown("stop");
  ASSERT_EQ(sink.closed.size(), 1u);
  EXPECT_NE(sink.closed[0].problems.at(0).find("joined late"),
            std::string::npos);
  // A START that is itself the first message, received on a clock that has
  // not reached its stamp yet (the simulator publishes /clock after it).
  RecordingSink s2;
  EpisodeCutter c2(Options(), &s2, [](LogLevel, const std::string&) {});
  e.episode_id = "first";
  e.stamp_ns = 2 * kSecond;
  c2.OnEvent(e, Msg("episode", 2 * kSecond, 2 * kSecond - 50), 0);
  e.start = false;
  e.stamp_ns = 3 * kSecond;
  c2.OnEvent(e, Msg("episode", 3 * kSecond, 3 * kSecond), 0);
  c2.Tick(kPostroll);
  ASSERT_EQ(s2.closed.size(), 1u);
  EXPECT_EQ(s2.closed[0].status, EpisodeStatus::kComplete);
}

TEST_F(Fixture, SummariesNameTheRobot) {
  CutterOptions o = Options();
  o.robot = "robot_1";
  RecordingSink s2;
  EpisodeCutter c2(o, &s2, [](LogLevel, const std::string&) {});
  EpisodeEventInfo e;
  e.episode_id = "r";
  e.stamp_ns = kSecond;
  c2.OnEvent(e, Msg("episode", kSecond, kSecond), 0);
  c2.Shutdown("stop");
  ASSERT_EQ(s2.closed.size(), 1u);
  EXPECT_EQ(s2.closed[0].robot, "robot_1");
  EXPECT_EQ(sink.closed.size(), 0u);
}

TEST_F(Fixture, SilentTopicsAppearWithZeroCounts) {
  CutterOptions o = Options();
  o.expected_topics = {"img", "never"};
  RecordingSink s2;
  EpisodeCutter c2(o, &s2, [](LogLevel, const std::string&) {});
  EpisodeEventInfo e;
  e.episode_id = "q";
  e.stamp_ns = kSecond;
  c2.OnEvent(e, Msg("episode", kSecond, kSecond), 0);
  c2.OnMessage(Msg("img", kSecond + 1, 0), 0);
  c2.Shutdown("stop");
  ASSERT_EQ(s2.closed.size(), 1u);
  EXPECT_EQ(s2.closed[0].topics.at("img").count, 1u);
  EXPECT_EQ(s2.closed[0].topics.at("never").count, 0u);
  EXPECT_EQ(s2.closed[0].topics.at("never").datatype, "");
}

TEST_F(Fixture, ArrivalTimeModeIgnoresHeaderStamps) {
  CutterOptions o = Options();
  o.use_header_stamps = false;
  RecordingSink s2;
  EpisodeCutter c2(o, &s2, [](LogLevel, const std::string&) {});
  EpisodeEventInfo e;
  e.episode_id = "r";
  e.stamp_ns = 10 * kSecond;
  c2.OnEvent(e, Msg("episode", 0, 10 * kSecond), 0);
  c2.OnMessage(Msg("img", 1, 11 * kSecond), 0);  // stamp on another clock
  EXPECT_EQ(s2.written["r"].size(), 2u);
}

}  // namespace
}  // namespace oril_recorder
