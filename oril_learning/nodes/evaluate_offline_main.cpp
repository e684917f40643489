// `rosrun oril_learning evaluate_offline --policy <dir> [--bags ...]`: how
// closely a trained policy's action follows the recorded actions of
// episodes, for example held-out demonstrations. No master, no simulator.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>

#include "oril_learning/core/agents/offline_evaluation.h"
#include "oril_learning/core/data/dataset_cache.h"
#include "oril_learning/core/runtime/torch_runtime.h"
#include "oril_learning/ros/bag_dataset.h"

namespace {

namespace ol = oril_learning;

// The mean error of the episodes with this label and their count.
std::pair<double, int64_t> LabelMean(const ol::ActionErrorReport& report,
                                     ol::EpisodeLabel label) {
  double squared = 0.0;
  int64_t steps = 0, episodes = 0;
  for (const ol::EpisodeActionError& e : report.episodes) {
    if (e.label != label) continue;
    squared += e.mean_squared_error * static_cast<double>(e.steps);
    steps += e.steps;
    ++episodes;
  }
  return {steps > 0 ? squared / static_cast<double>(steps) : 0.0, episodes};
}

void WriteCsv(const std::string& path, const ol::ActionErrorReport& report) {
  std::ofstream out(path);
  out << "episode,label,steps,action_mse\n" << std::setprecision(6);
  for (const ol::EpisodeActionError& e : report.episodes) {
    out << e.id << ',' << ol::EpisodeLabelName(e.label) << ',' << e.steps << ','
        << e.mean_squared_error << '\n';
  }
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Compare a policy's actions with the recorded actions of episodes "
      "(mean squared error in units of the policy's action std)."};
  std::string policy_dir, dataset_path, csv_path, device = "cpu";
  std::vector<std::string> bags;
  bool sampled = false;
  app.add_option("-p,--policy", policy_dir, "policy artifact folder")
      ->required();
  app.add_option("-d,--dataset", dataset_path,
                 "dataset config YAML (default: the policy's dataset.yaml, "
                 "the config it was trained with)");
  app.add_option("-b,--bags", bags,
                 "evaluate on exactly these bag globs (override the "
                 "config's demonstrations and unlabeled bags)");
  app.add_flag("--sampled", sampled,
               "sample the policy's action instead of its deterministic one");
  app.add_option("--csv", csv_path, "write each episode's error here");
  app.add_option("--device", device, "cpu | cuda[:N]");
  CLI11_PARSE(app, argc, argv);
  try {
    ol::RuntimeOptions runtime;
    runtime.device = device;
    ol::ConfigureRuntime(runtime);
    if (dataset_path.empty()) {
      dataset_path =
          (std::filesystem::path(policy_dir) / ol::kPolicyDatasetFile).string();
    }
    ol::DatasetConfig config = ol::LoadDatasetConfig(dataset_path);
    if (!bags.empty()) {
      config.demonstrations.bags = bags;
      config.unlabeled.bags.clear();
    }
    ol::Policy policy(policy_dir, device);
    const ol::CachedDataset data = ol::LoadBagDataset(
        config, [](const std::string& line) { std::cerr << line << '\n'; },
        ol::DatasetPurpose::kEvaluation);
    const ol::ActionErrorReport report =
        ol::EvaluateActionError(policy, data.dataset, !sampled);
    if (!csv_path.empty()) WriteCsv(csv_path, report);
    const auto demos = LabelMean(report, ol::EpisodeLabel::kDemonstration);
    const auto others = LabelMean(report, ol::EpisodeLabel::kUnlabeled);
    std::cout << std::fixed << std::setprecision(4) << policy_dir << " ("
              << policy.spec().agent << ", " << policy.spec().step
              << " updates) on " << report.episodes.size() << " episodes, "
              << report.steps << " steps: action error "
              << report.mean_squared_error << " (mean squared, in action std; "
              << (sampled ? "sampled" : "deterministic") << ")";
    if (bags.empty()) {
      std::cout << "; demonstrations " << demos.first << " (" << demos.second
                << " episodes), unlabeled " << others.first << " ("
                << others.second << " episodes)";
    }
    std::cout << std::endl;
    return 0;
  } catch (const std::exception& error) {
    std::cerr << "evaluate_offline: " << error.what() << std::endl;
    return 1;
  }
}
