#include "oril_learning/core/resume_settings.h"

#include <yaml-cpp/yaml.h>

#include <set>
#include <stdexcept>

namespace oril_learning {
namespace {

const std::set<std::string>& FreeOnResume() {
  static const std::set<std::string> keys = {"device",       "intra_op_threads",
                                             "blas_threads", "update_threads",
                                             "training",     "distributed"};
  return keys;
}

std::string Flow(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "(absent)";
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

void Compare(const YAML::Node& before, const YAML::Node& now,
             const std::string& path, bool top,
             std::vector<std::string>* changes) {
  // A key on one side only is an undefined node on the other (which throws
  // on IsMap()).
  if (before.IsDefined() && now.IsDefined() && before.IsMap() && now.IsMap()) {
    std::set<std::string> seen;
    auto visit = [&](const std::string& key) {
      if (!seen.insert(key).second) return;
      if (top && FreeOnResume().count(key)) return;
      Compare(before[key], now[key], path.empty() ? key : path + "." + key,
              false, changes);
    };
    for (const auto& entry : before) visit(entry.first.Scalar());
    for (const auto& entry : now) visit(entry.first.Scalar());
    return;
  }
  const std::string a = Flow(before), b = Flow(now);
  if (a != b) changes->push_back(path + ": " + a + " -> " + b);
}

YAML::Node Parse(const std::string& text, const char* which) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& error) {
    throw std::runtime_error(std::string("the ") + which +
                             " resolved config is not YAML: " + error.what());
  }
}

}  // namespace

std::vector<std::string> ChangedLearningSettings(const std::string& before,
                                                 const std::string& now) {
  std::vector<std::string> changes;
  Compare(Parse(before, "earlier"), Parse(now, "new"), "", true, &changes);
  return changes;
}

}  // namespace oril_learning
