#include "oril_sim_bridge/command.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace oril_sim_bridge {

std::string ParseCommand(const std::vector<std::string>& names,
                         const std::vector<double>& velocities,
                         JointVector* velocity) {
  velocity->fill(0.0);
  if (names.size() != velocities.size()) {
    std::ostringstream out;
    out << "name has " << names.size() << " entries but velocity has "
        << velocities.size();
    return out.str();
  }
  JointVector result{};
  std::array<bool, kNumJoints> seen{};
  for (std::size_t k = 0; k < names.size(); ++k) {
    const auto it = std::find(kJointNames.begin(), kJointNames.end(), names[k]);
    if (it == kJointNames.end()) {
      return "unknown joint name '" + names[k] +
             "' (expected j2n6s300_joint_1..6, j2n6s300_joint_finger_1..3)";
    }
    const auto i = static_cast<std::size_t>(it - kJointNames.begin());
    if (seen[i]) return "joint '" + names[k] + "' named twice";
    seen[i] = true;
    if (!std::isfinite(velocities[k])) {
      return "velocity of '" + names[k] + "' is not finite";
    }
    result[i] =
        std::clamp(velocities[k], -kVelocityLimits[i], kVelocityLimits[i]);
  }
  *velocity = result;
  return "";
}

}  // namespace oril_sim_bridge
