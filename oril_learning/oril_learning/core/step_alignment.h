// Time alignment of observation streams to control steps
// (oril_learning/README.md, "From bags to a trained policy"): the observation
// of the step at stamp t is the latest message of each stream stamped in [t -
// tolerance, t]. ROS-free; stamps in nanoseconds so equal ROS stamps compare
// equal.
#ifndef ORIL_LEARNING_CORE_STEP_ALIGNMENT_H_
#define ORIL_LEARNING_CORE_STEP_ALIGNMENT_H_

#include <cstdint>
#include <vector>

namespace oril_learning {

// Index into `stamps` (ascending [ns]) of the latest stamp in
// [t - tolerance, t], or -1 when there is none.
int64_t LatestAtOrBefore(const std::vector<int64_t>& stamps, int64_t t,
                         int64_t tolerance);

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_STEP_ALIGNMENT_H_
