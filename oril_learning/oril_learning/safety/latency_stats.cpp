#include "oril_learning/safety/latency_stats.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace oril_learning {

LatencyWindow::LatencyWindow(size_t capacity) : capacity_(capacity) {
  if (capacity == 0) throw std::invalid_argument("LatencyWindow: capacity 0");
  samples_.reserve(capacity);
}

void LatencyWindow::Add(double value) {
  last_ = value;
  if (samples_.size() < capacity_) {
    samples_.push_back(value);
  } else {
    samples_[next_] = value;
  }
  next_ = (next_ + 1) % capacity_;
}

double LatencyWindow::Percentile(double q) const {
  return oril_learning::Percentile(samples_, q);
}

void LatencyWindow::Clear() {
  samples_.clear();
  next_ = 0;
  last_ = 0.0;
}

double Percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  q = std::clamp(q, 0.0, 1.0);
  // Nearest rank: the smallest value with at least q of the samples <= it.
  size_t rank = static_cast<size_t>(std::ceil(q * values.size()));
  rank = std::clamp<size_t>(rank, 1, values.size());
  std::nth_element(values.begin(), values.begin() + (rank - 1), values.end());
  return values[rank - 1];
}

}  // namespace oril_learning
