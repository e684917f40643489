// Labels given to recorded episodes after the fact, kept in one file beside
// the bags (<dir>/labels.yaml) so that no bag is ever rewritten: an
// episode's role (a demonstration, or discarded) and an outcome that
// overrides the one its END carried. The episode_label tool and the
// operator's discard button write it; datasets read it (a discarded episode
// is in no dataset; `labels:` in a dataset's bag selection picks episodes by
// role or outcome). ROS-free.
#ifndef ORIL_RECORDER_EPISODE_LABELS_H_
#define ORIL_RECORDER_EPISODE_LABELS_H_

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace oril_recorder {

constexpr char kLabelsFile[] = "labels.yaml";
constexpr char kRoleDemonstration[] = "demonstration";
constexpr char kRoleDiscard[] = "discard";

// Thrown for a labels file that cannot be read or written, or a bad value;
// the message names the file or the value.
class LabelsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct EpisodeLabel {
  std::string role;            // "", kRoleDemonstration or kRoleDiscard
  std::optional<int> outcome;  // kOutcome* of episode_summary.h; none = END's

  bool empty() const { return role.empty() && !outcome; }
  bool discarded() const { return role == kRoleDiscard; }
};

// <dir>/labels.yaml.
std::string LabelsPath(const std::string& dir);

// The names a dataset's `labels:` selection may use: kRoleDemonstration
// and the outcome names (OutcomeName of success, failure, unknown). Inline:
// the learner's ROS-free config parser checks names with it, header-only.
inline const std::vector<std::string>& SelectableLabels() {
  static const std::vector<std::string> names = {kRoleDemonstration, "success",
                                                 "failure", "unknown"};
  return names;
}

// Whether an episode with label `label` (nullptr: none) and END outcome
// `recorded_outcome` is picked by `selection` (SelectableLabels() names):
// its role or its outcome (the label's, else the recorded one) is in it. An
// empty selection picks every episode that is not discarded; a discarded
// one is never picked.
bool LabelSelected(const std::vector<std::string>& selection,
                   const EpisodeLabel* label, int recorded_outcome);

class EpisodeLabels {
 public:
  // The labels of `dir`; none when it has no labels file. Throws
  // LabelsError naming the file when it is not a map of id ->
  // {role, outcome} with known values.
  static EpisodeLabels Load(const std::string& dir);

  // nullptr when `episode_id` has no label.
  const EpisodeLabel* Find(const std::string& episode_id) const;
  // Sets (an empty label removes) the label of `episode_id`; throws
  // LabelsError for a role that is not one of the roles or an invalid id.
  void Set(const std::string& episode_id, const EpisodeLabel& label);
  const std::map<std::string, EpisodeLabel>& all() const { return labels_; }

  // YAML text: a comment saying what the file is, one line per episode.
  std::string ToYaml() const;
  // Writes <dir>/labels.yaml atomically; throws LabelsError naming it.
  void Save(const std::string& dir) const;

 private:
  std::map<std::string, EpisodeLabel> labels_;
};

}  // namespace oril_recorder

#endif  // ORIL_RECORDER_EPISODE_LABELS_H_
