#include "oril_learning/core/config/resume_settings.h"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <cstdlib>
#include <map>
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

// Settings added after runs were made without them, with the value those
// runs had: a one-step critic before crr.n_step existed, a reward pass per
// sampled state before crr.reward_cache, the last weights exported before
// policy_average, the target reward network the last online weights before
// reward.average, ORIL_P the log loss before reward.pu_loss, the training
// seed's split of D_U and initial weights before unlabeled_split_seed and
// init_seed.
const std::map<std::string, std::string>& ImpliedInOlderRuns() {
  static const std::map<std::string, std::string> keys = {
      {"crr.n_step", "1"},       {"crr.reward_cache", "false"},
      {"policy_average", "0"},   {"reward.average", "0"},
      {"reward.pu_loss", "log"}, {"unlabeled_split_seed", "-1"},
      {"init_seed", "-1"},
  };
  return keys;
}

bool AsNumber(const std::string& text, double* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  *value = std::strtod(text.c_str(), &end);
  return *end == '\0';
}

// The shortest text that reads back as the same double: 0.0003, not
// yaml-cpp's 0.00029999999999999997.
std::string Shortest(double value) {
  char text[32];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(text, sizeof(text), "%.*g", digits, value);
    if (std::strtod(text, nullptr) == value) break;
  }
  return text;
}

std::string Flow(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "(absent)";
  if (node.IsScalar()) {
    double value;
    return AsNumber(node.Scalar(), &value) ? Shortest(value) : node.Scalar();
  }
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
  const auto implied = ImpliedInOlderRuns().find(path);
  const std::string a =
      !before.IsDefined() && implied != ImpliedInOlderRuns().end()
          ? implied->second
          : Flow(before);
  const std::string b = Flow(now);
  if (a != b) changes->push_back(path + ": " + a + " -> " + b);
}

YAML::Node ParseMap(const std::string& text, const char* which) {
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& error) {
    throw std::runtime_error(std::string("the ") + which +
                             " settings are not YAML: " + error.what());
  }
  if (!node.IsMap()) {
    throw std::runtime_error(std::string("the ") + which +
                             " settings are not a YAML map (empty or "
                             "truncated?)");
  }
  return node;
}

}  // namespace

std::vector<std::string> ChangedLearningSettings(const std::string& before,
                                                 const std::string& now) {
  std::vector<std::string> changes;
  Compare(ParseMap(before, "earlier"), ParseMap(now, "new"), "", true,
          &changes);
  return changes;
}

}  // namespace oril_learning
