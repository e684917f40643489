#include "oril_recorder/arm_motion.h"

#include <oril_msgs/kinova_services.h>
#include <std_srvs/SetBool.h>

#include <utility>

namespace oril_recorder {
namespace {

// "" when `service` answered `srv` with success, else why not.
template <typename Service>
std::string Call(const std::string& service, Service* srv, double timeout) {
  if (!ros::service::waitForService(service,
                                    static_cast<int>(timeout * 1000.0))) {
    return "service " + service + " is not available (waited " +
           std::to_string(timeout) + " s)";
  }
  if (!ros::service::call(service, *srv)) {
    return "call to " + service + " failed";
  }
  return "";
}

}  // namespace

ArmMotion::ArmMotion(std::vector<std::string> gates, std::string driver,
                     double timeout)
    : gates_(std::move(gates)), driver_(std::move(driver)), timeout_(timeout) {
  for (std::string& gate : gates_) gate = ros::names::resolve(gate);
  if (!driver_.empty()) driver_ = ros::names::resolve(driver_);
}

std::string ArmMotion::SetGates(bool on) {
  std::string problems;
  std::vector<std::string> order = gates_;
  if (!on) order.assign(gates_.rbegin(), gates_.rend());
  for (const std::string& gate : order) {
    std_srvs::SetBool srv;
    srv.request.data = on;
    std::string why = Call(gate, &srv, timeout_);
    if (why.empty() && !srv.response.success) {
      why = gate + " refused (" + srv.response.message + ")";
    }
    if (why.empty()) continue;
    problems += (problems.empty() ? "" : "; ") + why;
    if (on) break;
  }
  return problems;
}

std::string ArmMotion::Home() {
  if (driver_.empty()) return "";
  oril_msgs::kinova::Start start;
  std::string why = Call(driver_ + "/in/start", &start, timeout_);
  if (!why.empty()) return why;
  oril_msgs::kinova::HomeArm home;
  why = Call(driver_ + "/in/home_arm", &home, timeout_);
  if (!why.empty()) return why;
  ROS_INFO_STREAM("episode operator: " << driver_ << "/in/home_arm: "
                                       << home.response.result);
  return "";
}

}  // namespace oril_recorder
