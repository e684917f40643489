// rostest: the real recorder under what a lab meets. Stopped mid-episode:
// SIGINT/SIGTERM give a valid bag (no .active) marked incomplete holding
// every message; SIGKILL then a restart gives a recovered bag holding every
// closed chunk, the loss bounded by the chunk size. Its completeness rule:
// a full write queue, topics starting late, loss upstream (header.seq), a
// recorder started mid-episode and a START later than the pre-roll are
// counted and make the episode incomplete; an unwritable directory is a
// clear error. Two publishers of one topic are both recorded.
// This test publishes the stream itself and runs the recorder as a child
// process, so it can signal and restart it.
#include <gtest/gtest.h>
#include <oril_msgs/EpisodeEvent.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/JointState.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "bag_checks.h"
#include "oril_episodes/listener_wait.h"
#include "oril_recorder/episode_files.h"
#include "oril_recorder/episode_summary.h"
#include "stream_publisher.h"

namespace oril_recorder {
namespace {

constexpr char kRecorderName[] = "/crash_recorder";
constexpr int kChunkSize = 64 * 1024;  // [bytes]
constexpr int kImages = 60;
constexpr int kJoints = 120;
constexpr double kJointRateHz = 200.0;  // [Hz]
constexpr int kImageBytes = 64 * 64 * 3;
constexpr double kStartTimeoutS = 20.0;
constexpr double kDefaultBufferMb = 256.0;
// A write queue smaller than one image [MB]: every image overflows it.
constexpr double kTinyBufferMb = 0.005;
constexpr double kExitTimeoutS = 15.0;
// Time for the recorder to write what was published [s].
constexpr double kDrainS = 1.5;

std::string TestDir(const std::string& name) {
  const std::string dir =
      "/tmp/oril_crash_test_" + std::to_string(getpid()) + "_" + name;
  std::filesystem::remove_all(dir);
  return dir;
}

// Parameters a case changes from the recorder's defaults.
struct RecorderExtras {
  double preroll_s = -1.0;    // < 0: the default
  std::string episode_topic;  // "": the default
};

// Sets the recorder's parameters and starts it; returns its pid.
pid_t SpawnRecorder(const std::string& dir, bool lz4, const std::string& log,
                    double buffer_mb = kDefaultBufferMb,
                    const RecorderExtras& extras = {}) {
  const std::string ns = kRecorderName;
  ros::param::del(ns + "/preroll");
  ros::param::del(ns + "/episode_topic");
  if (extras.preroll_s >= 0.0)
    ros::param::set(ns + "/preroll", extras.preroll_s);
  if (!extras.episode_topic.empty()) {
    ros::param::set(ns + "/episode_topic", extras.episode_topic);
  }
  ros::param::set(std::string(kRecorderName) + "/dir", dir);
  ros::param::set(std::string(kRecorderName) + "/buffer_size", buffer_mb);
  ros::param::set(std::string(kRecorderName) + "/topics",
                  std::vector<std::string>{"camera/image_raw", "joint_states"});
  ros::param::set(std::string(kRecorderName) + "/lz4", lz4);
  ros::param::set(std::string(kRecorderName) + "/chunk_size", kChunkSize);
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string name = std::string("__name:=") + (kRecorderName + 1);
    if (freopen(log.c_str(), "w", stdout) == nullptr ||
        dup2(fileno(stdout), STDERR_FILENO) < 0) {
      _exit(127);
    }
    execlp("rosrun", "rosrun", "oril_recorder", "recorder_node", name.c_str(),
           static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// Exit status of `pid`, or -1 if it is still running after `timeout_s`.
int WaitExit(pid_t pid, double timeout_s) {
  const ros::WallTime deadline =
      ros::WallTime::now() + ros::WallDuration(timeout_s);
  int status = 0;
  while (ros::WallTime::now() < deadline) {
    if (waitpid(pid, &status, WNOHANG) == pid) return status;
    ros::WallDuration(0.05).sleep();
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return -1;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class RecordCrash : public ::testing::Test {
 protected:
  RecordCrash() : publisher_(ros::NodeHandle(), Options()) {}

  static StreamOptions Options() {
    StreamOptions o;
    o.images_per_episode = kImages;
    o.joints_per_episode = kJoints;
    o.joint_rate_hz = kJointRateHz;
    return o;
  }

  void StopWith(pid_t pid, int signal) {
    ASSERT_EQ(kill(pid, signal), 0);
    const int status = WaitExit(pid, kExitTimeoutS);
    ASSERT_NE(status, -1) << "recorder did not exit";
    if (signal == SIGKILL) {
      EXPECT_TRUE(WIFSIGNALED(status));
    } else {
      ASSERT_TRUE(WIFEXITED(status));
      EXPECT_EQ(WEXITSTATUS(status), 0);
    }
  }

  // Stops the recorder with `signal` mid-episode; checks a complete-less,
  // valid bag holding everything that was published.
  void CheckCleanStop(int signal, const std::string& name) {
    const std::string dir = TestDir(name);
    const pid_t pid = SpawnRecorder(dir, false, dir + ".log");
    ASSERT_TRUE(publisher_.WaitForSubscribers(1, kStartTimeoutS));
    ros::WallDuration(0.5).sleep();
    publisher_.PublishEpisode(name, /*send_end=*/false, 0);
    ros::WallDuration(kDrainS).sleep();
    StopWith(pid, signal);

    EXPECT_TRUE(FindActiveBags(dir).empty()) << ".active left behind";
    const std::string bag = EpisodeBagPath(dir, name);
    ASSERT_TRUE(std::filesystem::exists(bag));
    auto counts = CountByTopic(bag);
    EXPECT_EQ(counts["/camera/image_raw"], kImages);
    EXPECT_EQ(counts["/joint_states"], kJoints);
    EXPECT_EQ(counts["/episode"], 1);
    const EpisodeSummary s = ReadSummaryFile(EpisodeSummaryPath(dir, name));
    EXPECT_EQ(s.status, EpisodeStatus::kIncomplete);
    ASSERT_FALSE(s.problems.empty());
    const std::string signal_name = signal == SIGINT ? "SIGINT" : "SIGTERM";
    EXPECT_NE(s.problems[0].find(signal_name), std::string::npos)
        << s.problems[0];
    std::string out;
    EXPECT_TRUE(RosbagCheckPasses(bag, &out)) << out;
    EXPECT_EQ(PythonRosbagCount(bag), kImages + kJoints + 1);
    std::filesystem::remove_all(dir);
  }

  StreamPublisher publisher_;
};

TEST_F(RecordCrash, SigintMidEpisodeGivesAValidBagMarkedIncomplete) {
  CheckCleanStop(SIGINT, "sigint_ep");
}

TEST_F(RecordCrash, SigtermMidEpisodeGivesAValidBagMarkedIncomplete) {
  CheckCleanStop(SIGTERM, "sigterm_ep");
}

TEST_F(RecordCrash, SigkillThenRestartRecoversEveryClosedChunk) {
  const std::string dir = TestDir("sigkill");
  const std::string id = "sigkill_ep";
  const pid_t first = SpawnRecorder(dir, /*lz4=*/true, dir + "_1.log");
  ASSERT_TRUE(publisher_.WaitForSubscribers(1, kStartTimeoutS));
  ros::WallDuration(0.5).sleep();
  publisher_.PublishEpisode(id, /*send_end=*/false, 0);
  ros::WallDuration(kDrainS).sleep();
  StopWith(first, SIGKILL);
  ASSERT_TRUE(std::filesystem::exists(ActiveBagPath(dir, id)));
  EXPECT_EQ(ReadSummaryFile(EpisodeSummaryPath(dir, id)).status,
            EpisodeStatus::kRecording);

  // The restarted recorder recovers the leftover before it records.
  const std::string log = dir + "_2.log";
  const pid_t second = SpawnRecorder(dir, true, log);
  const std::string bag = EpisodeBagPath(dir, id);
  ASSERT_TRUE(WaitForFile(bag, kStartTimeoutS)) << ReadText(log);
  ASSERT_TRUE(publisher_.WaitForSubscribers(1, kStartTimeoutS));
  EXPECT_FALSE(std::filesystem::exists(ActiveBagPath(dir, id)));
  StopWith(second, SIGINT);
  EXPECT_NE(ReadText(log).find("recovered"), std::string::npos);

  auto counts = CountByTopic(bag);
  const int images = counts["/camera/image_raw"];
  const int joints = counts["/joint_states"];
  EXPECT_EQ(counts["/episode"], 1) << "START is in the first chunk";
  EXPECT_LE(images, kImages);
  EXPECT_LE(joints, kJoints);
  EXPECT_GT(images, 0);
  // At most the open chunk is lost: its bytes are below the threshold plus
  // the message that would have closed it.
  const int lost_bytes = (kImages - images) * kImageBytes;
  EXPECT_LE(lost_bytes, kChunkSize + kImageBytes)
      << images << " of " << kImages << " images recovered";
  const EpisodeSummary s = ReadSummaryFile(EpisodeSummaryPath(dir, id));
  EXPECT_EQ(s.status, EpisodeStatus::kRecovered);
  EXPECT_FALSE(s.complete());
  EXPECT_EQ(s.source, "scripted/test");
  EXPECT_EQ(s.topics.at("/camera/image_raw").count,
            static_cast<uint64_t>(images));
  std::string out;
  EXPECT_TRUE(RosbagCheckPasses(bag, &out)) << out;
  EXPECT_EQ(PythonRosbagCount(bag), images + joints + 1);
  std::filesystem::remove_all(dir);
}

TEST_F(RecordCrash, QueueOverflowIsCountedNeverSilent) {
  const std::string dir = TestDir("overflow");
  const std::string log = dir + ".log";
  const pid_t pid = SpawnRecorder(dir, false, log, kTinyBufferMb);
  ASSERT_TRUE(publisher_.WaitForSubscribers(1, kStartTimeoutS));
  ros::WallDuration(0.5).sleep();
  publisher_.PublishEpisode("overflow_ep", /*send_end=*/true, 1);
  ros::WallDuration(kDrainS).sleep();
  StopWith(pid, SIGINT);
  const EpisodeSummary s =
      ReadSummaryFile(EpisodeSummaryPath(dir, "overflow_ep"));
  // Every image is larger than the queue, so none can be written. Whether a
  // small joint_states message also meets a full queue depends on how fast
  // the writer drains it on this machine: the promise is that every
  // published message is either in the bag or counted as dropped.
  const TopicStats& images = s.topics.at("/camera/image_raw");
  const TopicStats& joints = s.topics.at("/joint_states");
  EXPECT_EQ(images.count, 0u);
  EXPECT_EQ(images.dropped, static_cast<uint64_t>(kImages));
  EXPECT_EQ(joints.count + joints.dropped, static_cast<uint64_t>(kJoints));
  EXPECT_EQ(s.TotalDropped(), images.dropped + joints.dropped);
  auto counts = CountByTopic(EpisodeBagPath(dir, "overflow_ep"));
  EXPECT_EQ(counts["/camera/image_raw"], 0);
  EXPECT_EQ(static_cast<uint64_t>(counts["/joint_states"]), joints.count)
      << "the summary counts what the bag holds";
  EXPECT_NE(ReadText(log).find("write queue full"), std::string::npos);
  std::filesystem::remove_all(dir);
  std::filesystem::remove(log);
}

// Two nodes publish one topic (two connections of one subscription): both
// are recorded, and header.seq is followed per publisher, so their
// interleaved sequences are no loss.
TEST_F(RecordCrash, TwoPublishersOfOneTopicAreBothRecordedWithoutFalseLoss) {
  const std::string dir = TestDir("two_publishers");
  const pid_t pid = SpawnRecorder(dir, false, dir + ".log");
  ASSERT_TRUE(publisher_.WaitForSubscribers(1, kStartTimeoutS));
  const pid_t other = fork();
  if (other == 0) {
    execlp("rostopic", "rostopic", "pub", "-s", "-r", "50", "/joint_states",
           "sensor_msgs/JointState",
           "{header: {stamp: now}, name: [other], position: [1.0]}",
           "__name:=other_joint_publisher", static_cast<char*>(nullptr));
    _exit(127);
  }
  // The second publisher is up and the recorder connected to it.
  oril_episodes::Listeners listeners;
  listeners.actors = {"/other_joint_publisher"};
  listeners.command_topic = "/joint_states";
  listeners.command_listener = kRecorderName;
  ASSERT_TRUE(oril_episodes::WaitForListeners(listeners, kStartTimeoutS, "test")
                  .empty());
  publisher_.PublishEpisode("two_publishers_ep", /*send_end=*/true, 0);
  ros::WallDuration(kDrainS).sleep();
  kill(other, SIGINT);
  WaitExit(other, kExitTimeoutS);
  StopWith(pid, SIGINT);

  rosbag::Bag bag(EpisodeBagPath(dir, "two_publishers_ep"));
  int ours = 0, theirs = 0;
  for (const rosbag::MessageInstance& m :
       rosbag::View(bag, rosbag::TopicQuery("/joint_states"))) {
    const auto joint = m.instantiate<sensor_msgs::JointState>();
    ASSERT_TRUE(joint);
    if (m.getCallerId() == "/other_joint_publisher") {
      EXPECT_EQ(joint->name, std::vector<std::string>{"other"});
      ++theirs;
    } else {
      ++ours;
    }
  }
  bag.close();
  EXPECT_EQ(ours, kJoints);
  EXPECT_GT(theirs, 0) << "the second publisher's messages are missing";
  const EpisodeSummary s =
      ReadSummaryFile(EpisodeSummaryPath(dir, "two_publishers_ep"));
  EXPECT_EQ(s.TotalSeqMissing(), 0u);
  EXPECT_EQ(s.topics.at("/joint_states").count,
            static_cast<uint64_t>(ours + theirs));
  std::filesystem::remove_all(dir);
  std::filesystem::remove(dir + ".log");
}

// Streams that start late (the first 0.2 s missing: published before the
// recorder's subscription connected) make the episode incomplete, in its
// summary and in `oril_dataset inspect`, though the recorder lost nothing.
TEST_F(RecordCrash, TopicsStartingLateMakeTheEpisodeIncomplete) {
  StreamOptions options = Options();
  options.late_steps = 40;  // 0.2 s of the 200 Hz joint states
  StreamPublisher late(ros::NodeHandle(), options);
  const std::string dir = TestDir("late");
  const pid_t pid = SpawnRecorder(dir, false, dir + ".log");
  ASSERT_TRUE(late.WaitForSubscribers(1, kStartTimeoutS));
  ros::WallDuration(0.5).sleep();
  late.PublishEpisode("late_ep", /*send_end=*/true, 1);
  ros::WallDuration(kDrainS).sleep();
  StopWith(pid, SIGINT);
  const EpisodeSummary s = ReadSummaryFile(EpisodeSummaryPath(dir, "late_ep"));
  EXPECT_EQ(s.status, EpisodeStatus::kIncomplete);
  EXPECT_EQ(s.topics.at("/joint_states").dropped, 0u);
  std::string problems;
  for (const std::string& p : s.problems) problems += p + "\n";
  EXPECT_NE(problems.find("/joint_states starts 0.20 s after START: ~40 "
                          "messages missing"),
            std::string::npos)
      << problems;
  EXPECT_NE(problems.find("/camera/image_raw starts 0.20 s after START"),
            std::string::npos)
      << problems;
  const std::string inspect = dir + "_inspect.txt";
  ASSERT_EQ(std::system(("rosrun oril_recorder oril_dataset inspect " + dir +
                         " > " + inspect + " 2>&1")
                            .c_str()),
            0);
  EXPECT_NE(ReadText(inspect).find("/joint_states starts 0.20 s after START"),
            std::string::npos)
      << ReadText(inspect);
  std::filesystem::remove_all(dir);
  std::filesystem::remove(inspect);
}

// Joint states stamped `start` + k / kJointRateHz, k in [from, to), at
// that rate.
void PublishJoints(ros::Publisher& pub, const ros::Time& start, int from,
                   int to) {
  ros::WallRate rate(kJointRateHz);
  for (int k = from; k < to; ++k) {
    sensor_msgs::JointState joints;
    joints.header.stamp = start + ros::Duration(k / kJointRateHz);
    joints.name = {"joint_1"};
    joints.position = {0.0};
    pub.publish(joints);
    rate.sleep();
  }
}

oril_msgs::EpisodeEvent Event(bool start, const std::string& id,
                              const ros::Time& stamp) {
  oril_msgs::EpisodeEvent event;
  event.header.stamp = stamp;
  event.event =
      start ? oril_msgs::EpisodeEvent::START : oril_msgs::EpisodeEvent::END;
  event.episode_id = id;
  event.task = "stream_test";
  event.source = "scripted/test";
  return event;
}

std::string Problems(const EpisodeSummary& s) {
  std::string all;
  for (const std::string& p : s.problems) all += p + "\n";
  return all;
}

// A parameter on the test's master from construction until the end of the
// scope (also when an assertion ends the test early).
class ScopedParam {
 public:
  ScopedParam(std::string name, int value) : name_(std::move(name)) {
    ros::param::set(name_, value);
  }
  ~ScopedParam() { ros::param::del(name_); }
  ScopedParam(const ScopedParam&) = delete;
  ScopedParam& operator=(const ScopedParam&) = delete;

 private:
  std::string name_;
};

// Loss upstream of the recorder: a burst larger than its subscriber queue
// (roscpp drops the oldest there, before the recorder sees them). roscpp
// numbers header.seq per publisher, so the jumps tell: every published
// message is in the bag or counted as missing, and none counts as the
// recorder's own drop.
TEST_F(RecordCrash, UpstreamLossIsCountedByHeaderSeq) {
  ros::NodeHandle nh;
  constexpr int kBurst = 2000;
  ros::Publisher joints =
      nh.advertise<sensor_msgs::JointState>("joint_states", kBurst);
  ros::Publisher events = nh.advertise<oril_msgs::EpisodeEvent>("episode", 10);
  const std::string dir = TestDir("seq_loss");
  // For this recorder only, and set until the test ends: it reads them at
  // start, whenever its process gets there.
  const ScopedParam queue(std::string(kRecorderName) + "/subscriber_queue", 1);
  const ScopedParam threads(std::string(kRecorderName) + "/callback_threads",
                            1);
  const pid_t pid = SpawnRecorder(dir, false, dir + ".log");
  ASSERT_TRUE(publisher_.WaitForSubscribers(1, kStartTimeoutS));
  ros::WallDuration(0.5).sleep();
  const ros::Time start = ros::Time::now();
  events.publish(Event(true, "seq_ep", start));
  ros::WallDuration(0.2).sleep();     // START first: the burst is its content
  for (int k = 0; k < kBurst; ++k) {  // as fast as roscpp takes them
    sensor_msgs::JointState msg;
    msg.header.stamp = start + ros::Duration(k / kJointRateHz);
    msg.name = {"joint_1"};
    msg.position = {0.0};
    joints.publish(msg);
  }
  ros::WallDuration(kDrainS).sleep();
  events.publish(
      Event(false, "seq_ep", start + ros::Duration(kBurst / kJointRateHz)));
  ros::WallDuration(kDrainS).sleep();
  StopWith(pid, SIGINT);
  const EpisodeSummary s = ReadSummaryFile(EpisodeSummaryPath(dir, "seq_ep"));
  const TopicStats& t = s.topics.at("/joint_states");
  // The first message has no predecessor to measure a jump from: a loss
  // before it is invisible to seq (and shows as a late start instead). How
  // late the first one comes depends on the machine's load (1302 of 2000
  // beside two training runs), so only its being within the burst is
  // asserted; from it on, every message is counted or missing.
  ASSERT_GT(t.count, 0u) << "the recorder saw none of the burst (seq_missing "
                         << t.seq_missing << ")";
  EXPECT_GT(t.seq_missing, 0u) << "a queue of 1 took a burst of " << kBurst;
  EXPECT_GT(t.seq_gaps, 0u);
  EXPECT_EQ(t.dropped, 0u) << "not the recorder's own loss";
  EXPECT_EQ(s.TotalSeqMissing(), t.seq_missing);
  EXPECT_EQ(static_cast<uint64_t>(
                CountByTopic(EpisodeBagPath(dir, "seq_ep"))["/joint_states"]),
            t.count);
  EXPECT_NE(ReadText(dir + ".log").find("header.seq jumped"), std::string::npos)
      << ReadText(dir + ".log");
  std::filesystem::remove_all(dir);
  std::filesystem::remove(dir + ".log");
}

// A recorder started while an episode runs gets the latched START (as the
// simulator latches it) but not the episode's beginning: never complete.
TEST_F(RecordCrash, RecorderStartedMidEpisodeNeverMarksItComplete) {
  ros::NodeHandle nh;
  ros::Publisher joints =
      nh.advertise<sensor_msgs::JointState>("joint_states", kJoints);
  ros::Publisher events = nh.advertise<oril_msgs::EpisodeEvent>(
      "latched_episode", 10, /*latch=*/true);
  const ros::Time start = ros::Time::now();
  events.publish(Event(true, "mid_ep", start));
  PublishJoints(joints, start, 0, kJoints / 2);  // nobody records these
  const std::string dir = TestDir("mid_episode");
  RecorderExtras extras;
  extras.episode_topic = "latched_episode";
  const pid_t pid =
      SpawnRecorder(dir, false, dir + ".log", kDefaultBufferMb, extras);
  const ros::WallTime deadline =
      ros::WallTime::now() + ros::WallDuration(kStartTimeoutS);
  while ((FindActiveBags(dir).empty() || joints.getNumSubscribers() == 0) &&
         ros::WallTime::now() < deadline) {
    ros::WallDuration(0.05).sleep();
  }
  EXPECT_FALSE(FindActiveBags(dir).empty())
      << "the latched START did not open the episode";
  PublishJoints(joints, start, kJoints / 2, kJoints);
  events.publish(
      Event(false, "mid_ep", start + ros::Duration(kJoints / kJointRateHz)));
  ros::WallDuration(kDrainS).sleep();
  StopWith(pid, SIGINT);
  const EpisodeSummary s = ReadSummaryFile(EpisodeSummaryPath(dir, "mid_ep"));
  EXPECT_EQ(s.status, EpisodeStatus::kIncomplete);
  EXPECT_NE(Problems(s).find("joined late"), std::string::npos) << Problems(s);
  std::filesystem::remove_all(dir);
  std::filesystem::remove(dir + ".log");
}

// A START that reaches the recorder after the episode's first messages
// have left its pre-roll buffer: the episode lost its beginning.
TEST_F(RecordCrash, StartAfterPrerollEvictionMakesTheEpisodeIncomplete) {
  ros::NodeHandle nh;
  ros::Publisher joints =
      nh.advertise<sensor_msgs::JointState>("joint_states", kJoints);
  ros::Publisher events = nh.advertise<oril_msgs::EpisodeEvent>("episode", 10);
  const std::string dir = TestDir("preroll");
  RecorderExtras extras;
  extras.preroll_s = 0.1;  // [s]; START comes 0.6 s late
  const pid_t pid =
      SpawnRecorder(dir, false, dir + ".log", kDefaultBufferMb, extras);
  ASSERT_TRUE(publisher_.WaitForSubscribers(1, kStartTimeoutS));
  ros::WallDuration(0.5).sleep();
  const ros::Time start = ros::Time::now();
  PublishJoints(joints, start, 0, kJoints);  // 0.6 s at 200 Hz
  events.publish(Event(true, "evicted_ep", start));
  events.publish(Event(false, "evicted_ep",
                       start + ros::Duration(kJoints / kJointRateHz)));
  ros::WallDuration(kDrainS).sleep();
  StopWith(pid, SIGINT);
  const EpisodeSummary s =
      ReadSummaryFile(EpisodeSummaryPath(dir, "evicted_ep"));
  EXPECT_EQ(s.status, EpisodeStatus::kIncomplete);
  EXPECT_NE(Problems(s).find("lost its beginning"), std::string::npos)
      << Problems(s);
  EXPECT_NE(Problems(s).find("/joint_states"), std::string::npos)
      << Problems(s);
  std::filesystem::remove_all(dir);
  std::filesystem::remove(dir + ".log");
}

TEST_F(RecordCrash, UnwritableDirectoryIsAClearErrorNotACrash) {
  const std::string dir = "/proc/oril_not_writable";
  const std::string log = TestDir("unwritable") + ".log";
  const pid_t pid = SpawnRecorder(dir, false, log);
  const int status = WaitExit(pid, kExitTimeoutS);
  ASSERT_NE(status, -1);
  ASSERT_TRUE(WIFEXITED(status)) << "crashed";
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_NE(ReadText(log).find(dir), std::string::npos) << ReadText(log);
  std::filesystem::remove(log);
}

}  // namespace
}  // namespace oril_recorder

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "record_crash_test");
  ros::NodeHandle nh;  // keeps the node up between tests
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
