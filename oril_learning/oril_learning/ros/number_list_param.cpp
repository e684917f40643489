#include "oril_learning/ros/number_list_param.h"

#include <yaml-cpp/yaml.h>

#include <stdexcept>

namespace oril_learning {

namespace {

std::vector<double> Parse(const XmlRpc::XmlRpcValue& value,
                          const std::string& error) {
  std::vector<double> out;
  if (value.getType() == XmlRpc::XmlRpcValue::TypeString) {
    try {
      const YAML::Node list =
          YAML::Load(static_cast<std::string>(XmlRpc::XmlRpcValue(value)));
      if (!list.IsSequence()) throw std::invalid_argument(error);
      for (const YAML::Node& v : list) out.push_back(v.as<double>());
      return out;
    } catch (const YAML::Exception&) {
      throw std::invalid_argument(error);
    }
  }
  if (value.getType() != XmlRpc::XmlRpcValue::TypeArray) {
    throw std::invalid_argument(error);
  }
  XmlRpc::XmlRpcValue list = value;  // operator[] is not const
  for (int i = 0; i < list.size(); ++i) {
    const bool is_int = list[i].getType() == XmlRpc::XmlRpcValue::TypeInt;
    if (!is_int && list[i].getType() != XmlRpc::XmlRpcValue::TypeDouble) {
      throw std::invalid_argument(error);
    }
    out.push_back(is_int ? static_cast<int>(list[i])
                         : static_cast<double>(list[i]));
  }
  return out;
}

}  // namespace

std::vector<double> NumberListParam(const ros::NodeHandle& nh,
                                    const std::string& name,
                                    const std::vector<double>& fallback,
                                    const std::string& unit, size_t size) {
  XmlRpc::XmlRpcValue value;
  if (!nh.getParam(name, value)) return fallback;
  std::string error =
      "parameter '" + nh.resolveName(name) + "' must be a list of " +
      (size > 0 ? std::to_string(size) + " " : "") + "numbers " + unit;
  std::vector<double> out = Parse(value, error);
  if (size > 0 && out.size() != size) {
    throw std::invalid_argument(error + ", got " + std::to_string(out.size()));
  }
  return out;
}

}  // namespace oril_learning
