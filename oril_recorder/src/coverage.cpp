#include "oril_recorder/coverage.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace oril_recorder {
namespace {

constexpr double kNsPerSecond = 1e9;
constexpr size_t kMinMessagesForRate = 3;
constexpr double kTolerancePeriods = 0.5;
constexpr double kMaxGapPeriods = 3.0;

// Median interval of sorted times [ns]; 0 when they are all equal.
double MedianInterval(const std::vector<int64_t>& sorted) {
  std::vector<int64_t> intervals;
  for (size_t i = 1; i < sorted.size(); ++i) {
    intervals.push_back(sorted[i] - sorted[i - 1]);
  }
  std::nth_element(intervals.begin(), intervals.begin() + intervals.size() / 2,
                   intervals.end());
  return static_cast<double>(intervals[intervals.size() / 2]);
}

enum class Shortfall { kStart, kEnd, kGap };

// E.g. "/joint_states starts 0.20 s after START: ~4 messages missing".
std::string Problem(const std::string& topic, Shortfall kind, double span_ns,
                    double period_ns) {
  // Messages a stream of this period sends in the span; a gap between two
  // messages holds one fewer.
  const long in_span = std::lround(span_ns / period_ns);
  const long missing =
      std::max(1L, kind == Shortfall::kGap ? in_span - 1 : in_span);
  const char* format =
      kind == Shortfall::kStart
          ? "%s starts %.2f s after START: ~%ld messages missing"
      : kind == Shortfall::kEnd
          ? "%s ends %.2f s before END: ~%ld messages missing"
          : "%s has a gap of %.2f s: ~%ld messages missing";
  char text[256];
  std::snprintf(text, sizeof(text), format, topic.c_str(),
                span_ns / kNsPerSecond, missing);
  return text;
}

}  // namespace

std::vector<std::string> CoverageProblems(
    const TopicTimes& times, int64_t start_ns, int64_t end_ns,
    const std::map<std::string, double>& rates_hz) {
  std::vector<std::string> problems;
  for (const auto& [topic, unsorted] : times) {
    std::vector<int64_t> sorted = unsorted;
    std::sort(sorted.begin(), sorted.end());
    double period_ns = 0.0;
    const auto configured = rates_hz.find(topic);
    if (configured != rates_hz.end() && configured->second > 0.0) {
      period_ns = kNsPerSecond / configured->second;
    } else if (sorted.size() >= kMinMessagesForRate) {
      period_ns = MedianInterval(sorted);
    }
    if (period_ns <= 0.0) continue;  // no rate to hold it to
    const double slack = (1.0 + kTolerancePeriods) * period_ns;
    if (sorted.empty()) {
      problems.push_back(topic + " has no message in the episode");
      continue;
    }
    const double late = static_cast<double>(sorted.front() - start_ns);
    if (late > slack) {
      problems.push_back(Problem(topic, Shortfall::kStart, late, period_ns));
    }
    const double early = static_cast<double>(end_ns - sorted.back());
    if (early > slack) {
      problems.push_back(Problem(topic, Shortfall::kEnd, early, period_ns));
    }
    double widest = 0.0;
    for (size_t i = 1; i < sorted.size(); ++i) {
      widest = std::max(widest, static_cast<double>(sorted[i] - sorted[i - 1]));
    }
    if (widest > (kMaxGapPeriods + kTolerancePeriods) * period_ns) {
      problems.push_back(Problem(topic, Shortfall::kGap, widest, period_ns));
    }
  }
  return problems;
}

}  // namespace oril_recorder
