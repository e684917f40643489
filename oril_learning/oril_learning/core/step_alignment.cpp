#include "oril_learning/core/step_alignment.h"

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

}  // namespace oril_learning
