// Bag side: BagSink writes plain bags; a recorder killed mid-episode leaves
// a .bag.active that RecoverActiveBag turns into a valid bag, losing at most
// the open chunk; a full disk gives an episode marked incomplete.
#include "oril_recorder/bag_recovery.h"

#include <gtest/gtest.h>
#include <oril_msgs/EpisodeEvent.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "oril_recorder/bag_sink.h"
#include "oril_recorder/bag_summary.h"
#include "oril_recorder/episode_cutter.h"
#include "oril_recorder/episode_files.h"
#include "oril_recorder/raw_message.h"

namespace oril_recorder {
namespace {

constexpr uint32_t kChunkSize = 16 * 1024;  // [bytes]
constexpr int kMessages = 200;
constexpr size_t kPayloadChars = 1000;  // makes each message ~1 KB

std::string MakeTempDir() {
  char dir[] = "/tmp/oril_bag_test_XXXXXX";
  EXPECT_NE(mkdtemp(dir), nullptr);
  return dir;
}

template <typename M>
std::shared_ptr<RawMessage> ToRaw(const M& msg) {
  auto raw = std::make_shared<RawMessage>();
  raw->type = MakeMessageType(ros::message_traits::datatype(msg),
                              ros::message_traits::md5sum(msg),
                              ros::message_traits::definition(msg));
  raw->data.resize(ros::serialization::serializationLength(msg));
  ros::serialization::OStream stream(raw->data.data(),
                                     static_cast<uint32_t>(raw->data.size()));
  ros::serialization::serialize(stream, msg);
  raw->connection_header =
      boost::make_shared<std::map<std::string, std::string>>();
  (*raw->connection_header)["type"] = raw->type->datatype;
  (*raw->connection_header)["md5sum"] = raw->type->md5sum;
  (*raw->connection_header)["message_definition"] = raw->type->definition;
  (*raw->connection_header)["callerid"] = "/test_publisher";
  return raw;
}

QueuedMessage Queued(const std::string& topic,
                     const oril_msgs::EpisodeEvent& msg) {
  QueuedMessage q;
  q.payload = ToRaw(msg);
  q.info.topic = topic;
  q.info.datatype = "oril_msgs/EpisodeEvent";
  q.info.stamp_ns = static_cast<int64_t>(msg.header.stamp.toNSec());
  q.info.receive_ns = q.info.stamp_ns;
  q.info.bytes = static_cast<const RawMessage*>(q.payload.get())->data.size();
  return q;
}

oril_msgs::EpisodeEvent Event(uint8_t kind, uint32_t seq, int sec) {
  oril_msgs::EpisodeEvent e;
  e.header.seq = seq;
  e.header.stamp = ros::Time(sec, seq);
  e.event = kind;
  e.episode_id = "ep";
  e.task = "lift";
  e.source = "scripted/expert";
  e.outcome = oril_msgs::EpisodeEvent::OUTCOME_UNKNOWN;
  return e;
}

// Records START then `kMessages` data messages through the real cutter and
// BagSink, in a child process that is SIGKILLed before the END.
void RecordThenDie(const std::string& dir, bool lz4) {
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    BagSinkOptions options;
    options.dir = dir;
    options.lz4 = lz4;
    options.chunk_size = kChunkSize;
    BagSink sink(options);
    EpisodeCutter cutter(CutterOptions(), &sink,
                         [](LogLevel, const std::string&) {});
    EpisodeEventInfo start;
    start.episode_id = "ep";
    start.task = "lift";
    start.source = "scripted/expert";
    start.stamp_ns = ros::Time(10, 0).toNSec();
    cutter.OnEvent(start, Queued("episode", Event(0, 0, 10)), 0);
    for (int i = 0; i < kMessages; ++i) {
      oril_msgs::EpisodeEvent data = Event(0, i, 11);
      data.task = std::string(kPayloadChars, 'x');
      cutter.OnMessage(Queued("data", data), 0);
    }
    kill(getpid(), SIGKILL);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
}

void CheckRecovery(bool lz4) {
  const std::string dir = MakeTempDir();
  RecordThenDie(dir, lz4);
  const std::string active = ActiveBagPath(dir, "ep");
  ASSERT_TRUE(std::filesystem::exists(active));
  ASSERT_EQ(FindActiveBags(dir), std::vector<std::string>{active});

  const RecoveryReport report = RecoverActiveBag(active, "episode");
  EXPECT_FALSE(std::filesystem::exists(active));
  EXPECT_EQ(report.bag_path, EpisodeBagPath(dir, "ep"));

  rosbag::Bag bag(report.bag_path, rosbag::bagmode::Read);
  rosbag::View view(bag, rosbag::TopicQuery("data"));
  // Messages come back in order, from the first one, with no hole.
  uint32_t expected_seq = 0;
  for (const rosbag::MessageInstance& m : view) {
    const auto e = m.instantiate<oril_msgs::EpisodeEvent>();
    ASSERT_NE(e, nullptr);
    EXPECT_EQ(e->header.seq, expected_seq++);
  }
  const int recovered = static_cast<int>(expected_seq);
  const int per_chunk = static_cast<int>(kChunkSize / kPayloadChars) + 1;
  EXPECT_LE(recovered, kMessages);
  EXPECT_GE(recovered, kMessages - per_chunk) << "lost more than one chunk";
  EXPECT_GT(report.chunks_intact, 0u);
  rosbag::View events(bag, rosbag::TopicQuery("episode"));
  EXPECT_EQ(events.size(), 1u) << "the START event is recovered";

  const EpisodeSummary s = ReadSummaryFile(EpisodeSummaryPath(dir, "ep"));
  EXPECT_EQ(s.status, EpisodeStatus::kRecovered);
  EXPECT_FALSE(s.complete());
  EXPECT_EQ(s.source, "scripted/expert");
  EXPECT_EQ(s.topics.at("data").count, static_cast<uint64_t>(recovered));
  EXPECT_EQ(s.compression, lz4 ? "lz4" : "none");
  bag.close();
  const EpisodeSummary loaded = LoadEpisode(report.bag_path, "episode");
  EXPECT_EQ(loaded.status, EpisodeStatus::kRecovered);
  EXPECT_TRUE(loaded.problems.size() >= 1u);
  std::filesystem::remove(EpisodeSummaryPath(dir, "ep"));
  EXPECT_EQ(LoadEpisode(report.bag_path, "episode").status,
            EpisodeStatus::kIncomplete)
      << "a bag without END is never complete";
  std::filesystem::remove_all(dir);
}

TEST(MessageType, KnowsOnceWhetherTheBodyStartsWithAHeader) {
  const oril_msgs::EpisodeEvent event;
  const auto stamped = MakeMessageType(ros::message_traits::datatype(event),
                                       ros::message_traits::md5sum(event),
                                       ros::message_traits::definition(event));
  EXPECT_TRUE(stamped->starts_with_header);
  EXPECT_EQ(stamped->datatype, "oril_msgs/EpisodeEvent");
  const auto plain = MakeMessageType(
      "std_msgs/String", "992ce8a1687cec8c8bd883ec73ca41d1", "string data\n");
  EXPECT_FALSE(plain->starts_with_header);
  EXPECT_EQ(plain->definition, "string data\n");
}

TEST(RecoverActiveBag, UncompressedBagKeepsEveryClosedChunk) {
  CheckRecovery(false);
}

TEST(RecoverActiveBag, Lz4BagKeepsEveryClosedChunk) { CheckRecovery(true); }

TEST(RecoverActiveBag, RefusesFilesThatAreNotBagsOrWouldOverwrite) {
  const std::string dir = MakeTempDir();
  const std::string active = ActiveBagPath(dir, "junk");
  std::ofstream(active) << "not a bag";
  EXPECT_THROW(RecoverActiveBag(active, "episode"), RecoveryError);
  const std::string other = ActiveBagPath(dir, "twice");
  std::ofstream(other) << "#ROSBAG V2.0\n";
  std::ofstream(EpisodeBagPath(dir, "twice")) << "earlier";
  try {
    RecoverActiveBag(other, "episode");
    FAIL() << "expected RecoveryError";
  } catch (const RecoveryError& e) {
    EXPECT_NE(std::string(e.what()).find("already exists"), std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

TEST(BagSink, CompleteEpisodeIsAPlainBagWithSummary) {
  const std::string dir = MakeTempDir();
  BagSinkOptions options;
  options.dir = dir;
  options.lz4 = true;
  BagSink sink(options);
  EpisodeCutter cutter(CutterOptions(), &sink,
                       [](LogLevel, const std::string&) {});
  EpisodeEventInfo start;
  start.episode_id = "ok";
  start.stamp_ns = ros::Time(10, 0).toNSec();
  cutter.OnEvent(start, Queued("episode", Event(0, 0, 10)), 0);
  EXPECT_TRUE(std::filesystem::exists(ActiveBagPath(dir, "ok")));
  EXPECT_EQ(ReadSummaryFile(EpisodeSummaryPath(dir, "ok")).status,
            EpisodeStatus::kRecording);
  // A 2 Hz stream over the whole episode [10 s, 12 s].
  for (int i = 0; i < 5; ++i) {
    oril_msgs::EpisodeEvent data = Event(0, i, 10);
    data.header.stamp = ros::Time(10.0 + 0.5 * i);
    cutter.OnMessage(Queued("d", data), 0);
  }
  EpisodeEventInfo end = start;
  end.start = false;
  end.outcome = kOutcomeFailure;
  end.stamp_ns = ros::Time(12, 0).toNSec();
  oril_msgs::EpisodeEvent end_msg = Event(1, 0, 12);
  end_msg.outcome = oril_msgs::EpisodeEvent::OUTCOME_FAILURE;
  cutter.OnEvent(end, Queued("episode", end_msg), 0);
  cutter.Shutdown("unused");
  EXPECT_FALSE(std::filesystem::exists(ActiveBagPath(dir, "ok")));
  rosbag::Bag bag(EpisodeBagPath(dir, "ok"), rosbag::bagmode::Read);
  EXPECT_EQ(rosbag::View(bag).size(), 7u);
  const EpisodeSummary s = ReadSummaryFile(EpisodeSummaryPath(dir, "ok"));
  EXPECT_EQ(s.status, EpisodeStatus::kComplete);
  EXPECT_EQ(s.outcome, kOutcomeFailure);
  EXPECT_EQ(s.topics.at("d").count, 5u);
  // A second START of the same id must not overwrite the first bag.
  BagSink again(options);
  EXPECT_THROW(again.Open(s), std::runtime_error);
  bag.close();

  // The inspection side reads the same facts back, with or without YAML.
  const std::string path = EpisodeBagPath(dir, "ok");
  EXPECT_EQ(LoadEpisode(path, "episode").status, EpisodeStatus::kComplete);
  std::filesystem::remove(EpisodeSummaryPath(dir, "ok"));
  const EpisodeSummary from_bag = LoadEpisode(path, "episode");
  EXPECT_EQ(from_bag.status, EpisodeStatus::kComplete);
  EXPECT_EQ(from_bag.outcome, kOutcomeFailure);
  EXPECT_EQ(from_bag.topics.at("d").count, 5u);
  EXPECT_EQ(from_bag.start_ns, start.stamp_ns);
  EXPECT_EQ(from_bag.end_ns, end.stamp_ns);
  std::filesystem::remove_all(dir);
}

TEST(BagSink, UnwritableDirectoryIsAClearError) {
  try {
    CheckWritableDirectory("/proc/oril_no_such_dir");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/proc/oril_no_such_dir"),
              std::string::npos);
  }
}

// A full disk (here: a file size limit, which fails writes the same way)
// ends in an incomplete episode, not a crash and not a "complete" bag.
TEST(BagSink, FullDiskGivesAnIncompleteEpisode) {
  const std::string dir = MakeTempDir();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    signal(SIGXFSZ, SIG_IGN);
    const rlimit limit = {64 * 1024, 64 * 1024};
    setrlimit(RLIMIT_FSIZE, &limit);
    BagSinkOptions options;
    options.dir = dir;
    options.chunk_size = 8 * 1024;
    BagSink sink(options);
    EpisodeCutter cutter(CutterOptions(), &sink,
                         [](LogLevel, const std::string&) {});
    EpisodeEventInfo start;
    start.episode_id = "full";
    start.stamp_ns = ros::Time(10, 0).toNSec();
    cutter.OnEvent(start, Queued("episode", Event(0, 0, 10)), 0);
    for (int i = 0; i < 500; ++i) {
      oril_msgs::EpisodeEvent data = Event(0, i, 11);
      data.task = std::string(kPayloadChars, 'x');
      cutter.OnMessage(Queued("data", data), 0);
    }
    cutter.Shutdown("stopped");
    _exit(cutter.Closed().size() == 1 ? 0 : 3);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "the recorder crashed on a full disk";
  EXPECT_EQ(WEXITSTATUS(status), 0);
  const EpisodeSummary s = ReadSummaryFile(EpisodeSummaryPath(dir, "full"));
  EXPECT_EQ(s.status, EpisodeStatus::kIncomplete);
  EXPECT_GT(s.topics.at("data").write_failed, 0u);
  bool names_write_failure = false;
  for (const auto& p : s.problems) {
    names_write_failure |= p.find("write failed") != std::string::npos;
  }
  EXPECT_TRUE(names_write_failure);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace oril_recorder
