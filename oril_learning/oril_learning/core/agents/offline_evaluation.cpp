#include "oril_learning/core/agents/offline_evaluation.h"

#include <ATen/ATen.h>

#include <algorithm>
#include <stdexcept>

namespace oril_learning {
namespace {

std::string Join(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names)
    text += (text.empty() ? "" : ", ") + name;
  return text;
}

void CheckCompatible(const PolicySpec& spec, const Dataset& dataset) {
  if (!(spec.observation == dataset.spec())) {
    throw std::invalid_argument(
        "offline evaluation: the dataset's observation (" +
        Describe(dataset.spec()) + ") is not the policy's (" +
        Describe(spec.observation) +
        "); evaluate with the dataset config the policy was trained with");
  }
  if (spec.action_names != dataset.action_names()) {
    throw std::invalid_argument("offline evaluation: the dataset's actions (" +
                                Join(dataset.action_names()) +
                                ") are not the policy's (" +
                                Join(spec.action_names) + ")");
  }
}

}  // namespace

ActionErrorReport EvaluateActionError(Policy& policy, const Dataset& dataset,
                                      bool deterministic, int64_t batch_size) {
  const PolicySpec& spec = policy.spec();
  CheckCompatible(spec, dataset);
  const at::Tensor action_std = at::tensor(spec.action_std, at::kFloat);
  ActionErrorReport report;
  double total = 0.0;
  for (const EpisodeInfo& episode : dataset.episodes()) {
    double squared = 0.0;
    for (int64_t first = 0; first < episode.length; first += batch_size) {
      const int64_t count = std::min(batch_size, episode.length - first);
      const at::Tensor steps = at::arange(
          episode.begin + first, episode.begin + first + count, at::kLong);
      const at::Tensor action =
          policy.ActBatch(dataset.Observations(steps), deterministic);
      const at::Tensor error =
          (action - dataset.actions().index_select(0, steps)) / action_std;
      squared += error.pow(2).sum().item<double>();
    }
    const double entries =
        static_cast<double>(episode.length * dataset.action_size());
    report.episodes.push_back({episode.id, episode.label, episode.length,
                               entries > 0 ? squared / entries : 0.0});
    report.steps += episode.length;
    total += squared;
  }
  const double entries =
      static_cast<double>(report.steps * dataset.action_size());
  report.mean_squared_error = entries > 0 ? total / entries : 0.0;
  return report;
}

}  // namespace oril_learning
