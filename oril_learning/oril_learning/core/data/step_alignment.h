// Time alignment of observation streams to control steps
// (oril_learning/README.md, "From bags to a trained policy"): the observation
// of the step at stamp t is the latest message of each stream stamped in [t -
// tolerance, t]. ROS-free; stamps in nanoseconds so equal ROS stamps compare
// equal.
#ifndef ORIL_LEARNING_CORE_DATA_STEP_ALIGNMENT_H_
#define ORIL_LEARNING_CORE_DATA_STEP_ALIGNMENT_H_

#include <algorithm>
#include <cstdint>
#include <deque>
#include <limits>
#include <utility>
#include <vector>

namespace oril_learning {

// Index into `stamps` (ascending [ns]) of the latest stamp in
// [t - tolerance, t], or -1 when there is none.
int64_t LatestAtOrBefore(const std::vector<int64_t>& stamps, int64_t t,
                         int64_t tolerance);

// The control steps of one episode, [begin, end) [ns], over the command
// stamps (ascending): each step's stamp and the index of its command.
// period 0: one step per command stamp in the span (of several commands at
// one stamp, the first). period > 0 [ns]: a step every
// period from the span's first command to its last, each taking the latest
// command in (t - period, t] (held between commands), or -1 when there is
// none (a pause in the commands).
std::vector<std::pair<int64_t, int64_t>> StepTimes(
    const std::vector<int64_t>& command_stamps, int64_t begin, int64_t end,
    int64_t period);

// One observation stream's entries in stamp order [ns]: every message of a
// bag for the converter, the newest `capacity` of a live topic for the
// policy node. Usually added in order; a late entry goes to its place, and
// one with the stamp of a kept entry replaces it, so of several messages
// at one stamp the last added is the one found, as LatestAtOrBefore finds
// the last of equal stamps.
template <typename Value>
class StampedStream {
 public:
  explicit StampedStream(size_t capacity = std::numeric_limits<size_t>::max())
      : capacity_(std::max<size_t>(capacity, 1)) {}

  void Add(int64_t stamp, Value value) {
    size_t at = stamps_.size();
    while (at > 0 && stamps_[at - 1] > stamp) --at;
    if (at > 0 && stamps_[at - 1] == stamp) {
      values_[at - 1] = std::move(value);  // a republished step
    } else {
      stamps_.insert(stamps_.begin() + at, stamp);
      values_.insert(values_.begin() + at, std::move(value));
    }
    while (stamps_.size() > capacity_) {
      stamps_.pop_front();
      values_.pop_front();
    }
  }

  // Index of the latest entry stamped in [t - max_age, t]; -1 when none.
  int64_t Latest(int64_t t, int64_t max_age) const {
    const auto after = std::upper_bound(stamps_.begin(), stamps_.end(), t);
    if (after == stamps_.begin()) return -1;
    const int64_t index = (after - stamps_.begin()) - 1;
    return t - stamps_[index] <= max_age ? index : -1;
  }

  size_t size() const { return stamps_.size(); }
  bool empty() const { return stamps_.empty(); }
  int64_t stamp(size_t i) const { return stamps_[i]; }
  const Value& value(size_t i) const { return values_[i]; }
  const std::deque<int64_t>& stamps() const { return stamps_; }

 private:
  size_t capacity_;
  std::deque<int64_t> stamps_;
  std::deque<Value> values_;
};

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_DATA_STEP_ALIGNMENT_H_
