// Wires up ROS topics to the episode recorder: generic subscriptions (any
// type, as `rosbag record`) feed a bounded write queue; a writer thread
// runs the EpisodeCutter, which writes one bag per episode via BagSink.
#ifndef ORIL_RECORDER_RECORDER_NODE_H_
#define ORIL_RECORDER_RECORDER_NODE_H_

#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <topic_tools/shape_shifter.h>

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "oril_episodes/acks_topic.h"
#include "oril_recorder/bag_sink.h"
#include "oril_recorder/episode_cutter.h"
#include "oril_recorder/raw_message.h"
#include "oril_recorder/robot_router.h"
#include "oril_recorder/topic_stats.h"

namespace oril_recorder {

// Default relative names, expected to be remapped.
constexpr char kDefaultEpisodeTopic[] = "episode";

// Parameters of the node (see README: ~dir, ~topics, ...).
struct RecorderOptions {
  std::string dir;
  std::vector<std::string> topics;
  std::string episode_topic = kDefaultEpisodeTopic;
  bool lz4 = false;
  uint32_t chunk_size = 768 * 1024;  // [bytes]
  // roscpp subscriber queue per topic [messages].
  int subscriber_queue = 1000;
  // Write queue between callbacks and the writer [bytes].
  uint64_t buffer_bytes = 256ull << 20;
  double preroll_s = 1.0;   // [s]
  double postroll_s = 0.5;  // [s, wall]
  bool use_header_stamps = true;
  // Warn about topics with no publisher after this long [s].
  double type_timeout_s = 5.0;
  int callback_threads = 2;
  // Rates [Hz] of topics for the coverage rule (coverage.h), as named in
  // `topics`; other topics have their rate learned from each episode.
  std::map<std::string, double> topic_rates_hz;
  // Topics the coverage rule leaves out (bursty ones, e.g. diagnostics);
  // check_coverage false: no coverage rule (see CutterOptions).
  std::vector<std::string> coverage_exempt;
  bool check_coverage = true;
  // Multi-robot recording: robot namespaces (relative names resolve in the
  // node's namespace). Empty = one robot, the node's own namespace. With
  // robots, every relative entry of `topics` (and the episode topic) is
  // recorded once per robot, in its namespace, and each robot's episodes
  // are cut at its own EpisodeEvents; absolute topics are shared: tf goes
  // to the robot its child frames' prefix names ("robot_1/..."), anything
  // else (and tf of no robot's frames) into every robot's open episode.
  std::vector<std::string> robots;
};

// Reads ~parameters; throws std::invalid_argument naming the parameter.
RecorderOptions LoadRecorderOptions(const ros::NodeHandle& private_nh);

class RecorderNode {
 public:
  RecorderNode(const RecorderOptions& options, ros::NodeHandle nh);
  ~RecorderNode();

  // Stops subscriptions, writes everything queued, closes open episodes
  // (an episode without END becomes incomplete with `reason`).
  void Shutdown(const std::string& reason);

 private:
  // Where a subscribed topic's messages go: one robot's cutter, or
  // (robot < 0) every cutter, tf by its frames.
  struct Route {
    int robot = -1;
    bool episode = false;  // the robot's EpisodeEvents
  };
  struct Item {
    enum Kind { kMessage, kEvent, kDrop } kind = kMessage;
    QueuedMessage message;
    EpisodeEventInfo event;
    // Cutters it goes to; empty = every cutter.
    std::vector<size_t> cutters;
  };

  // The type facts of a subscription's connections, by connection header
  // (one per publisher connection; holding the header keeps its address
  // from being reused while it is a key). roscpp runs one subscription's
  // callbacks one at a time, so each subscription's cache is touched by one
  // thread at a time.
  struct ConnectionType {
    boost::shared_ptr<std::map<std::string, std::string>> header;
    std::shared_ptr<const MessageType> type;
  };
  using ConnectionTypes =
      std::map<const std::map<std::string, std::string>*, ConnectionType>;

  // Drops the entries of connections roscpp has closed, so publishers that
  // come and go do not grow a cache.
  static void ForgetClosedConnections(ConnectionTypes* types);
  void RecoverLeftovers();
  void Subscribe(const std::string& topic, const Route& route);
  void OnMessage(const ros::MessageEvent<topic_tools::ShapeShifter const>& ev,
                 const std::string& topic, const Route& route,
                 ConnectionTypes* types);
  void Push(Item item, bool droppable);
  void WriterLoop();
  void CheckTopics(const ros::WallTimerEvent&);
  void Log(LogLevel level, const std::string& text);

  RecorderOptions options_;
  ros::NodeHandle nh_;
  ros::CallbackQueue callback_queue_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;
  std::vector<ros::Subscriber> subscribers_;
  // ~acks: every EpisodeEvent once the writer has processed it (see
  // recorder_acks.h).
  ros::Publisher acks_pub_;
  ros::WallTimer topic_check_timer_;
  // Resolved episode topic per cutter (one cutter per robot).
  std::vector<std::string> episode_topics_;
  std::unique_ptr<RobotRouter> router_;  // null: one robot

  SeqTracker seq_tracker_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Item> queue_;
  uint64_t queued_bytes_ = 0;
  bool stopping_ = false;
  std::map<std::string, uint64_t> dropped_total_;
  std::set<std::string> seen_topics_;
  std::set<std::string> warned_topics_;
  ros::WallTime started_;

  // One sink and cutter per robot (index = router_ robot), or one.
  std::vector<std::unique_ptr<BagSink>> sinks_;
  std::vector<std::unique_ptr<EpisodeCutter>> cutters_;
  std::thread writer_;
  bool shut_down_ = false;
};

}  // namespace oril_recorder

#endif  // ORIL_RECORDER_RECORDER_NODE_H_
