#include "oril_recorder/episode_labels.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "oril_episodes/atomic_file.h"
#include "oril_recorder/episode_files.h"
#include "oril_recorder/episode_summary.h"

namespace oril_recorder {
namespace {

void CheckRole(const std::string& role, const std::string& where) {
  if (!role.empty() && role != kRoleDemonstration && role != kRoleDiscard) {
    throw LabelsError(where + ": role '" + role + "' is not '" +
                      kRoleDemonstration + "' or '" + kRoleDiscard + "'");
  }
}

}  // namespace

std::string LabelsPath(const std::string& dir) {
  return (std::filesystem::path(dir) / kLabelsFile).string();
}

bool LabelSelected(const std::vector<std::string>& selection,
                   const EpisodeLabel* label, int recorded_outcome) {
  if (label && label->discarded()) return false;
  if (selection.empty()) return true;
  const auto has = [&selection](const std::string& name) {
    return std::find(selection.begin(), selection.end(), name) !=
           selection.end();
  };
  if (label && !label->role.empty() && has(label->role)) return true;
  const int outcome =
      label && label->outcome ? *label->outcome : recorded_outcome;
  return has(OutcomeName(outcome));
}

EpisodeLabels EpisodeLabels::Load(const std::string& dir) {
  EpisodeLabels labels;
  const std::string path = LabelsPath(dir);
  if (!std::filesystem::exists(path)) return labels;
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& error) {
    throw LabelsError("labels file '" + path +
                      "' is not valid YAML: " + error.what());
  }
  if (root.IsNull()) return labels;
  if (!root.IsMap()) {
    throw LabelsError("labels file '" + path +
                      "' is not a map of episode id -> {role, outcome}");
  }
  for (const auto& entry : root) {
    const std::string where = "labels file '" + path + "'";
    try {
      const std::string id = entry.first.as<std::string>();
      const YAML::Node& value = entry.second;
      if (!value.IsMap()) {
        throw LabelsError("episode '" + id + "': not a map");
      }
      EpisodeLabel label;
      for (const auto& field : value) {
        const std::string key = field.first.as<std::string>();
        const std::string text = field.second.as<std::string>();
        if (key == "role") {
          label.role = text;
        } else if (key == "outcome") {
          label.outcome = OutcomeFromName(text);
        } else {
          throw LabelsError("episode '" + id + "': unknown key '" + key +
                            "' (role, outcome)");
        }
      }
      labels.Set(id, label);  // checks the id and the role
    } catch (const LabelsError& error) {
      throw LabelsError(where + ": " + error.what());
    } catch (const std::invalid_argument& error) {  // an outcome's name
      throw LabelsError(where + ": " + error.what());
    } catch (const YAML::Exception& error) {  // a list where text belongs
      throw LabelsError(where + ": " + error.what());
    }
  }
  return labels;
}

const EpisodeLabel* EpisodeLabels::Find(const std::string& episode_id) const {
  const auto it = labels_.find(episode_id);
  return it == labels_.end() ? nullptr : &it->second;
}

void EpisodeLabels::Set(const std::string& episode_id,
                        const EpisodeLabel& label) {
  try {
    CheckEpisodeId(episode_id);
  } catch (const InvalidEpisodeId& error) {
    throw LabelsError(error.what());
  }
  CheckRole(label.role, "episode '" + episode_id + "'");
  if (label.outcome &&
      (*label.outcome < kOutcomeUnknown || *label.outcome > kOutcomeSuccess)) {
    throw LabelsError("episode '" + episode_id + "': outcome " +
                      OutcomeName(*label.outcome));
  }
  if (label.empty()) {
    labels_.erase(episode_id);
  } else {
    labels_[episode_id] = label;
  }
}

std::string EpisodeLabels::ToYaml() const {
  std::ostringstream out;
  out << "# Episode labels given after recording (rosrun oril_recorder "
         "episode_label);\n# the bags are not rewritten. role: "
      << kRoleDemonstration << " | " << kRoleDiscard
      << "; outcome (overrides the END's): success | failure | unknown.\n";
  for (const auto& [id, label] : labels_) {
    YAML::Emitter line;
    line << YAML::Flow << YAML::BeginMap;
    if (!label.role.empty())
      line << YAML::Key << "role" << YAML::Value << label.role;
    if (label.outcome) {
      line << YAML::Key << "outcome" << YAML::Value
           << OutcomeName(*label.outcome);
    }
    line << YAML::EndMap;
    out << id << ": " << line.c_str() << "\n";
  }
  return out.str();
}

void EpisodeLabels::Save(const std::string& dir) const {
  try {
    oril_episodes::WriteFileAtomically(LabelsPath(dir), ToYaml());
  } catch (const std::runtime_error& error) {
    throw LabelsError(std::string("labels file: ") + error.what());
  }
}

}  // namespace oril_recorder
