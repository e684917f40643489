// Cuts a stream of messages into episodes at START/END events: decides
// which messages belong to which episode, keeps the summaries, and reports
// bad event sequences. ROS-free; the bag writing is behind EpisodeSink.
//
// A message belongs to the episode whose [START stamp, END stamp] window
// holds its message time (header.stamp, else receive time). Messages are
// routed by time, not arrival order, because the START event and the first
// observations travel on different connections: a short pre-roll buffer
// holds recent messages for a START that arrives after them, and an
// episode stays open for a post-roll period [wall s] after its END for
// messages still on the way. The last message of every latched connection
// (/tf_static, ...) is written at the start of every episode, so each bag
// stands alone.
#ifndef ORIL_RECORDER_EPISODE_CUTTER_H_
#define ORIL_RECORDER_EPISODE_CUTTER_H_

#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "oril_recorder/episode_summary.h"
#include "oril_recorder/topic_stats.h"

namespace oril_recorder {

// One message on its way to a bag. The payload is opaque to the core.
struct QueuedMessage {
  MessageInfo info;
  std::shared_ptr<const void> payload;
};

// An oril_msgs/EpisodeEvent, ROS-free.
struct EpisodeEventInfo {
  bool start = true;
  std::string episode_id;
  std::string task;
  std::string source;
  int outcome = kOutcomeUnknown;
  // header.stamp [ns] (receive time when unset).
  int64_t stamp_ns = 0;
};

// Writes episodes somewhere (a bag per episode). Methods throw
// std::exception with a message naming the file on failure.
class EpisodeSink {
 public:
  virtual ~EpisodeSink() = default;
  // Creates the episode's files; `summary` is the provisional one (status
  // recording), written so that a crash leaves no file claiming complete.
  virtual void Open(const EpisodeSummary& summary) = 0;
  virtual void Write(const std::string& episode_id,
                     const QueuedMessage& message) = 0;
  // Closes the bag and writes the final summary.
  virtual void Close(const EpisodeSummary& summary) = 0;
};

enum class LogLevel { kInfo, kWarn, kError };
using LogFn = std::function<void(LogLevel, const std::string&)>;

struct CutterOptions {
  // Topic of the EpisodeEvents (recorded in every episode's bag).
  std::string episode_topic = "episode";
  // Place messages by header.stamp (true) or by receive time only.
  bool use_header_stamps = true;
  // Messages no episode claims yet are kept for a START still on its way:
  // all of them since the latest END (a lockstep simulator runs far ahead
  // of real time, so a START delayed 50 ms of wall time can be seconds of
  // message time late), and before any END the last preroll_ns of message
  // time [ns].
  int64_t preroll_ns = 1000000000;
  // Upper bound of the pre-roll buffer [bytes].
  uint64_t preroll_max_bytes = 64ull << 20;
  // Time an episode stays open after its END [ns, wall clock].
  int64_t postroll_wall_ns = 500000000;
  // Topics listed in every summary, with count 0 (and no type when it
  // never resolved) if nothing arrived: a silent topic is visible.
  std::vector<std::string> expected_topics;
  // ROS time since which the recorder is subscribed [ns]: an episode whose
  // START is older (a latched START replayed to a recorder that joined
  // late) is missing its beginning and is never complete.
  int64_t recording_since_ns = 0;
  // Written into summaries.
  std::string compression = "none";
  uint64_t chunk_size = 0;
};

class EpisodeCutter {
 public:
  EpisodeCutter(const CutterOptions& options, EpisodeSink* sink, LogFn log);

  // A START or END event; `message` is the event itself, written into the
  // bag. `wall_ns` is the wall clock now [ns].
  void OnEvent(const EpisodeEventInfo& event, const QueuedMessage& message,
               int64_t wall_ns);
  // Any other recorded message.
  void OnMessage(const QueuedMessage& message, int64_t wall_ns);
  // A message dropped before the cutter saw it (write queue full).
  void OnDropped(const MessageInfo& info);
  // Closes episodes whose post-roll has passed.
  void Tick(int64_t wall_ns);
  // Closes every open episode now; one without END becomes incomplete
  // with `reason` (e.g. "recorder stopped by SIGINT").
  void Shutdown(const std::string& reason);

  // Ids of episodes with an open bag (recording or in post-roll).
  std::vector<std::string> OpenEpisodes() const;
  // Id of the episode that has had START but no END; empty if none.
  std::string RecordingEpisode() const;
  // Summaries of the episodes closed so far, in closing order.
  const std::vector<EpisodeSummary>& Closed() const { return closed_; }

 private:
  struct Episode {
    EpisodeSummary summary;
    bool ended = false;
    bool failed = false;
    int64_t close_at_wall_ns = 0;
  };

  int64_t TimeOf(const MessageInfo& info) const;
  Episode* Find(int64_t time_ns);
  void Start(const EpisodeEventInfo& event, const QueuedMessage& message,
             int64_t wall_ns);
  void End(const EpisodeEventInfo& event, const QueuedMessage& message,
           int64_t wall_ns);
  void WriteTo(Episode* episode, const QueuedMessage& message, int64_t time_ns);
  void CloseEpisode(Episode* episode);
  void Remember(const QueuedMessage& message);
  void CountDrop(Episode* episode, const MessageInfo& info);

  CutterOptions options_;
  EpisodeSink* sink_;
  LogFn log_;
  // Oldest first.
  std::vector<std::unique_ptr<Episode>> open_;
  std::deque<QueuedMessage> preroll_;
  // Drops not yet attributed to an episode, for a START that comes later.
  std::deque<MessageInfo> preroll_drops_;
  // Last message per latched (topic, publisher).
  std::map<std::pair<std::string, std::string>, QueuedMessage> latched_;
  uint64_t preroll_bytes_ = 0;
  // Newest END stamp seen [ns]: unclaimed messages before it belong to no
  // future episode (one at it may: a START can share the END's instant).
  int64_t last_end_ns_ = std::numeric_limits<int64_t>::min();
  // Newest stamp of an unclaimed message the byte bound evicted [ns]: an
  // episode starting at or before it lost messages.
  int64_t preroll_evicted_ns_ = std::numeric_limits<int64_t>::min();
  std::vector<EpisodeSummary> closed_;
};

}  // namespace oril_recorder

#endif  // ORIL_RECORDER_EPISODE_CUTTER_H_
