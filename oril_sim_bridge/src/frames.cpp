#include "oril_sim_bridge/frames.h"

namespace oril_sim_bridge {

std::string PrefixedFrame(const std::string& prefix, const std::string& frame) {
  const size_t begin = prefix.find_first_not_of('/');
  if (begin == std::string::npos) return frame;
  const size_t end = prefix.find_last_not_of('/');
  return prefix.substr(begin, end - begin + 1) + "/" + frame;
}

}  // namespace oril_sim_bridge
