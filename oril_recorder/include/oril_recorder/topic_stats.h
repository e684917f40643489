// Per-topic accounting of one episode: counts, stamps, sequence gaps and
// queue drops. ROS-free: times are integer nanoseconds [ns] of ROS time.
#ifndef ORIL_RECORDER_TOPIC_STATS_H_
#define ORIL_RECORDER_TOPIC_STATS_H_

#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <utility>

namespace oril_recorder {

// What the recorder knows about one received message, without its payload.
struct MessageInfo {
  std::string topic;
  std::string datatype;
  // Node that published it (connection header "callerid").
  std::string publisher;
  // ROS time at which the recorder received it [ns].
  int64_t receive_ns = 0;
  // header.stamp [ns]; 0 when the type has no Header or the stamp is unset.
  int64_t stamp_ns = 0;
  // Messages missing before this one according to header.seq (0 when the
  // type has no Header).
  uint64_t seq_missing_before = 0;
  // Serialized size [bytes].
  uint64_t bytes = 0;
  // Published latched (connection header "latching=1"), e.g. /tf_static.
  bool latched = false;
};

// The time that places a message in an episode [ns]: header.stamp when set
// (and wanted), else the receive time.
int64_t MessageTimeNs(const MessageInfo& info, bool use_header_stamps);

// Counts of one topic within one episode.
struct TopicStats {
  std::string datatype;
  uint64_t count = 0;
  uint64_t bytes = 0;
  // Message times of the first and last recorded message [ns].
  int64_t first_ns = 0;
  int64_t last_ns = 0;
  // Messages that header.seq says never reached the recorder.
  uint64_t seq_missing = 0;
  // Number of places where header.seq jumped (one gap may miss many).
  uint64_t seq_gaps = 0;
  // Messages received but dropped because the write queue was full.
  uint64_t dropped = 0;
  // Messages received but not written because the bag failed (disk full).
  uint64_t write_failed = 0;

  // Accounts one recorded message whose message time is `time_ns`.
  void AddRecorded(const MessageInfo& info, int64_t time_ns);
  // Average rate between first and last message [Hz]; 0 below 2 messages.
  double RateHz() const;
};

// Detects header.seq gaps per (topic, publisher). Thread-safe: called from
// the subscription callbacks, before the write queue, so the gaps it finds
// are losses upstream of the recorder (network, subscriber queue), disjoint
// from the recorder's own queue drops.
class SeqTracker {
 public:
  // Returns how many messages are missing between the previous seq seen from
  // this publisher on this topic and `seq`. A first message, or a seq that
  // does not move forward (a restarted publisher), counts 0.
  uint64_t Observe(const std::string& topic, const std::string& publisher,
                   uint32_t seq);

 private:
  std::mutex mutex_;
  std::map<std::pair<std::string, std::string>, uint32_t> last_seq_;
};

}  // namespace oril_recorder

#endif  // ORIL_RECORDER_TOPIC_STATS_H_
