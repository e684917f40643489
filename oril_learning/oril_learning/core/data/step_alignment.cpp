#include "oril_learning/core/data/step_alignment.h"

#include <algorithm>

namespace oril_learning {

int64_t LatestAtOrBefore(const std::vector<int64_t>& stamps, int64_t t,
                         int64_t tolerance) {
  // First stamp after t; the one before it is the latest at or before t.
  const auto after = std::upper_bound(stamps.begin(), stamps.end(), t);
  if (after == stamps.begin()) return -1;
  const int64_t index = (after - stamps.begin()) - 1;
  return t - stamps[index] <= tolerance ? index : -1;
}

std::vector<std::pair<int64_t, int64_t>> StepTimes(
    const std::vector<int64_t>& command_stamps, int64_t begin, int64_t end,
    int64_t period) {
  std::vector<std::pair<int64_t, int64_t>> steps;
  const auto first =
      std::lower_bound(command_stamps.begin(), command_stamps.end(), begin);
  const auto stop =
      std::lower_bound(command_stamps.begin(), command_stamps.end(), end);
  if (period <= 0) {
    for (auto it = first; it != stop; ++it) {
      // Of several commands at one stamp, the first: the answer a lockstep
      // simulator executed (a policy node's watchdog zeros after the last
      // step of a launch carry that step's stamp too).
      if (it != first && *it == *(it - 1)) continue;
      steps.emplace_back(*it, it - command_stamps.begin());
    }
    return steps;
  }
  if (first == stop) return steps;
  const int64_t last = *(stop - 1);
  for (int64_t t = *first; t <= last; t += period) {
    steps.emplace_back(t, LatestAtOrBefore(command_stamps, t, period - 1));
  }
  return steps;
}

}  // namespace oril_learning
