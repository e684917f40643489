// Which learning settings a resumed run would change. A checkpoint holds
// weights and optimiser moments trained under one set of learning rates,
// batch sizes, reward and CRR settings; resuming it under others silently
// mixes two experiments into one metrics.csv.
#pragma once

#include <string>
#include <vector>

namespace oril_learning {

// Compares two resolved agent configs (AgentConfigToYaml, as in
// resolved_config.yaml) and returns one line per setting that differs,
// "crr.learning_rate: 0.0003 -> 0.001", in file order. Numbers compare by
// value; a setting newer than the earlier file takes the value older runs
// had (crr.n_step: 1). Not compared, because they may change on
// a resume without changing what is learned: the device and thread counts
// (the update's numbers do not depend on them), `training` (the budget may
// be extended; logging and checkpoint periods) and `distributed`.
// Throws std::runtime_error when either text is not a YAML map.
std::vector<std::string> ChangedLearningSettings(const std::string& before,
                                                 const std::string& now);

}  // namespace oril_learning
