// Percentiles of the last N samples (inference latency, loop period) for
// the policy node's diagnostics and the latency benchmark. ROS-free.
#ifndef ORIL_LEARNING_SAFETY_LATENCY_STATS_H_
#define ORIL_LEARNING_SAFETY_LATENCY_STATS_H_

#include <cstddef>
#include <vector>

namespace oril_learning {

class LatencyWindow {
 public:
  // Keeps the last `capacity` samples (>= 1).
  explicit LatencyWindow(size_t capacity);

  void Add(double value);
  // Nearest-rank percentile of the window, q in [0, 1]; 0 when empty.
  double Percentile(double q) const;
  double last() const { return last_; }
  size_t size() const { return samples_.size(); }
  void Clear();

 private:
  size_t capacity_;
  size_t next_ = 0;
  double last_ = 0.0;
  std::vector<double> samples_;
};

// Nearest-rank percentile of `values` (copied), q in [0, 1]; 0 when empty.
double Percentile(std::vector<double> values, double q);

}  // namespace oril_learning

#endif  // ORIL_LEARNING_SAFETY_LATENCY_STATS_H_
