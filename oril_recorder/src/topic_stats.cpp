#include "oril_recorder/topic_stats.h"

namespace oril_recorder {
namespace {
constexpr double kNsPerSecond = 1e9;
}  // namespace

int64_t MessageTimeNs(const MessageInfo& info, bool use_header_stamps) {
  return use_header_stamps && info.stamp_ns > 0 ? info.stamp_ns
                                                : info.receive_ns;
}

void TopicStats::AddRecorded(const MessageInfo& info, int64_t time_ns) {
  if (datatype.empty()) datatype = info.datatype;
  if (count == 0 || time_ns < first_ns) first_ns = time_ns;
  if (count == 0 || time_ns > last_ns) last_ns = time_ns;
  ++count;
  bytes += info.bytes;
  if (info.seq_missing_before > 0) {
    seq_missing += info.seq_missing_before;
    ++seq_gaps;
  }
}

double TopicStats::RateHz() const {
  if (count < 2 || last_ns <= first_ns) return 0.0;
  return static_cast<double>(count - 1) * kNsPerSecond /
         static_cast<double>(last_ns - first_ns);
}

uint64_t SeqTracker::Observe(const std::string& topic,
                             const std::string& publisher, uint32_t seq) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto key = std::make_pair(topic, publisher);
  const auto it = last_seq_.find(key);
  uint64_t missing = 0;
  if (it != last_seq_.end() && seq > it->second) {
    missing = static_cast<uint64_t>(seq) - it->second - 1;
  }
  last_seq_[key] = seq;
  return missing;
}

}  // namespace oril_recorder
