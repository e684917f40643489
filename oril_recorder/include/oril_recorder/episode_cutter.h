// Cuts a stream of messages into episodes at START/END events: decides
// which messages belong to which episode, keeps the summaries, and reports
// bad event sequences. ROS-free; the bag writing is behind EpisodeSink.
//
// A message belongs to the episode whose [START stamp, END stamp) window
// holds its message time (header.stamp, else receive time). Messages are
// routed by time, not arrival order, because the START event and the first
// observations travel on different connections: a short pre-roll buffer
// holds recent messages for a START that arrives after them, and an
// episode stays open for a post-roll period [wall s] after its END for
// messages still on the way. The last message of every latched connection
// (/tf_static, ...) is written at the start of every episode, so each bag
// stands alone.
//
// A START that arrives late is fine as long as nothing of its episode was
// lost meanwhile: an episode is marked incomplete only for real loss, i.e.
// messages stamped inside it that left the pre-roll buffer (time or byte
// bound, see CutterOptions::preroll_wall_ns) before START arrived, or a
// START older than the recorder itself. An END that arrives after messages
// stamped later than it (a recorder that cannot keep up) leaves those in
// the bag: the summary warns about it (EpisodeSummary::warnings).
// Delivery lag alone (a loaded machine, a simulator far faster than real
// time) does not count. Coverage counts too (coverage.h): an episode ended
// by END is complete only if every topic with a rate covers [START, END),
// whatever the reason a topic started late or paused (e.g. messages
// published before the recorder's subscription connected).
#ifndef ORIL_RECORDER_EPISODE_CUTTER_H_
#define ORIL_RECORDER_EPISODE_CUTTER_H_

#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "oril_recorder/coverage.h"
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
  // `time_ns`: the message's time as the episode files it (its header
  // stamp; the receive time without one), the bag time it is written at, so
  // that `rosbag play` replays the episode on its own clock.
  virtual void Write(const std::string& episode_id,
                     const QueuedMessage& message, int64_t time_ns) = 0;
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
  // Messages kept for a late START, by message time [ns].
  int64_t preroll_ns = 1000000000;
  // ... and by wall-clock receive time [ns]: a message leaves the pre-roll
  // only once it is older than both (or the byte bound is hit). Delivery
  // delays are wall-clock delays; a simulator 50x faster than real time
  // puts 50 s of message time into one wall second. 0 = message time only.
  int64_t preroll_wall_ns = 0;
  // Upper bound of the pre-roll buffer [bytes].
  uint64_t preroll_max_bytes = 64ull << 20;
  // Time an episode stays open after its END [ns, wall clock].
  int64_t postroll_wall_ns = 500000000;
  // Topics listed in every summary, with count 0 (and no type when it
  // never resolved) if nothing arrived: a silent topic is visible.
  std::vector<std::string> expected_topics;
  // ROS time since which the recorder is subscribed [ns]: an episode whose
  // START is older (a latched START replayed to a recorder that joined
  // late) is missing its beginning and is never complete. 0 = unknown (sim
  // time before the first /clock): the first message received on a running
  // clock stands in for it (the earlier of its receive and message time).
  int64_t recording_since_ns = 0;
  // Rates of topics [Hz] for the coverage rule; topics not listed have
  // their rate learned from the episode (coverage.h).
  std::map<std::string, double> topic_rates_hz;
  // Topics the coverage rule leaves out; false: no coverage rule at all
  // (stamps without a period, e.g. wall-clock stamps of a lockstep
  // simulator, which pauses whenever its agent is slow).
  std::set<std::string> coverage_exempt;
  bool check_coverage = true;
  // Robot id (namespace without slashes) written into every summary; empty
  // for a single-robot recorder.
  std::string robot;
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
    // Message times written before END arrived, to find those stamped after
    // it (a recorder falling behind: END arriving late).
    std::vector<int64_t> times_before_end;
    // Message times per topic (not the events, not latched state), for the
    // coverage rule.
    TopicTimes topic_times;
  };

  int64_t TimeOf(const MessageInfo& info) const;
  Episode* Find(int64_t time_ns);
  void Start(const EpisodeEventInfo& event, const QueuedMessage& message,
             int64_t wall_ns);
  void End(const EpisodeEventInfo& event, const QueuedMessage& message,
           int64_t wall_ns);
  // `timed`: the message counts for the coverage rule (not an event).
  void WriteTo(Episode* episode, const QueuedMessage& message, int64_t time_ns,
               bool timed = true);
  void CloseEpisode(Episode* episode);
  void Remember(const QueuedMessage& message, int64_t wall_ns);
  void Evict();
  void NoteReceipt(const MessageInfo& info);
  // Why an episode starting at `start_ns` misses messages; empty if none.
  std::string LostBeginning(const EpisodeEventInfo& event, int64_t lag_ns);
  void CountDrop(Episode* episode, const MessageInfo& info);

  CutterOptions options_;
  EpisodeSink* sink_;
  LogFn log_;
  // Oldest first.
  std::vector<std::unique_ptr<Episode>> open_;
  struct Held {
    QueuedMessage message;
    int64_t wall_ns = 0;  // when it reached the cutter
  };
  std::deque<Held> preroll_;
  // Drops not yet attributed to an episode, for a START that comes later.
  std::deque<MessageInfo> preroll_drops_;
  // Last message per latched (topic, publisher).
  std::map<std::pair<std::string, std::string>, QueuedMessage> latched_;
  uint64_t preroll_bytes_ = 0;
  // options_.recording_since_ns, or as NoteReceipt finds it when unknown.
  int64_t recording_since_ns_ = 0;
  // Message times and topics of messages evicted from the pre-roll buffer,
  // oldest first, at most kMaxEvictionsKept (episode_cutter.cpp);
  // evicted_newest_ns_ still covers what the cap forgot.
  std::deque<std::pair<int64_t, std::string>> evicted_;
  int64_t evicted_newest_ns_ = std::numeric_limits<int64_t>::min();
  std::vector<EpisodeSummary> closed_;
};

}  // namespace oril_recorder

#endif  // ORIL_RECORDER_EPISODE_CUTTER_H_
