#include "oril_learning/core/training/training_run.h"

#include <ATen/ATen.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "oril_episodes/atomic_file.h"
#include "oril_learning/core/config/config_keys.h"
#include "oril_learning/core/config/resume_settings.h"
#include "oril_learning/core/data/dataset_config.h"
#include "oril_learning/core/runtime/csv_field.h"
#include "oril_learning/core/runtime/text_file.h"
#include "oril_learning/core/training/distributed.h"
#include "oril_learning/core/training/reward_diagnostics.h"

namespace oril_learning {
namespace {

namespace fs = std::filesystem;

constexpr char kCheckpointDir[] = "checkpoint";
constexpr char kCheckpointNew[] = "checkpoint.new";
constexpr char kCheckpointOld[] = "checkpoint.old";
constexpr char kMetricsFile[] = "metrics.csv";
constexpr char kMetricsHeader[] = "step,metric,value";
constexpr char kResolvedConfigFile[] = "resolved_config.yaml";
// The learning settings a checkpoint was trained with, inside its folder so
// that it moves with the checkpoint (renames, the .old repair, copies).
constexpr char kCheckpointSettingsFile[] = "settings.yaml";

// Keeps the metrics rows up to `step`: after a crash, rows logged past the
// last checkpoint would otherwise appear twice once the run resumes.
void TruncateMetrics(const fs::path& path, int64_t step) {
  std::ifstream in(path);
  if (!in) return;
  std::string line, kept;
  std::getline(in, line);
  kept = line + "\n";
  while (std::getline(in, line)) {
    if (std::stoll(line.substr(0, line.find(','))) <= step) kept += line + "\n";
  }
  in.close();
  oril_episodes::WriteFileAtomically(path.string(), kept);
}

std::string DatasetReport(const CachedDataset& data) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "cache" << YAML::Value << data.path;
  out << YAML::Key << "steps" << YAML::Value << data.dataset.num_steps();
  if (!data.action_source.empty()) {
    out << YAML::Key << "actions" << YAML::Value << data.action_source;
  }
  out << YAML::Key << "episodes" << YAML::Value << YAML::BeginSeq;
  for (const EpisodeRecord& e : data.episodes) {
    out << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "id" << YAML::Value << e.id;
    out << YAML::Key << "label" << YAML::Value << EpisodeLabelName(e.label);
    out << YAML::Key << "source" << YAML::Value << e.source;
    if (!e.robot.empty()) {
      out << YAML::Key << "robot" << YAML::Value << e.robot;
    }
    out << YAML::Key << "length" << YAML::Value << e.length;
    out << YAML::Key << "bag" << YAML::Value << e.bag;
    if (e.dropped_steps > 0) {
      out << YAML::Key << "dropped_steps" << YAML::Value << e.dropped_steps;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  // What the policy was trained on: how old each stream's messages were at
  // the steps that used them (median of the episodes' medians, the worst
  // episode's p99, the maximum) [s].
  std::map<std::string, std::vector<StreamAge>> ages;
  std::vector<std::string> topics;
  for (const EpisodeRecord& e : data.episodes) {
    for (const StreamAge& a : e.ages) {
      if (ages[a.topic].empty()) topics.push_back(a.topic);
      ages[a.topic].push_back(a);
    }
  }
  out << YAML::Key << "observation_ages" << YAML::Value << YAML::BeginSeq;
  for (const std::string& topic : topics) {
    std::vector<StreamAge>& per_episode = ages[topic];
    std::vector<double> p50;
    double p99 = 0.0, max = 0.0;
    for (const StreamAge& a : per_episode) {
      p50.push_back(a.p50);
      p99 = std::max(p99, a.p99);
      max = std::max(max, a.max);
    }
    std::nth_element(p50.begin(), p50.begin() + p50.size() / 2, p50.end());
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "topic" << YAML::Value
        << topic << YAML::Key << "p50_median_s" << YAML::Value
        << p50[p50.size() / 2] << YAML::Key << "p99_worst_s" << YAML::Value
        << p99 << YAML::Key << "max_s" << YAML::Value << max << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "skipped" << YAML::Value << YAML::BeginSeq;
  for (const SkippedBag& s : data.skipped) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "bag" << YAML::Value
        << s.bag << YAML::Key << "reason" << YAML::Value << s.reason
        << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

// Each episode's part of Algorithm 1's data: D_E, or D_U^1 / D_U^2 when the
// agent splits D_U (the reward model contrasts D_E with D_U^1), else D_U.
std::vector<std::string> DatasetParts(const Agent& agent,
                                      const CachedDataset& data) {
  std::vector<std::string> parts;
  for (const EpisodeRecord& e : data.episodes) {
    parts.push_back(e.label == EpisodeLabel::kUnlabeled ? "D_U" : "D_E");
  }
  if (const UnlabeledSplit* split = agent.unlabeled_split()) {
    for (const int64_t index : split->first) parts[index] = "D_U^1";
    for (const int64_t index : split->second) parts[index] = "D_U^2";
  }
  return parts;
}

}  // namespace

std::string SnapshotDir(const std::string& output_dir, int64_t step) {
  char name[32];
  std::snprintf(name, sizeof(name), "step_%08lld",
                static_cast<long long>(step));
  return (fs::path(output_dir) / "snapshots" / name).string();
}

TrainingRun::TrainingRun(TrainingOptions options, const AgentConfig& config,
                         std::shared_ptr<const CachedDataset> data,
                         std::shared_ptr<DataParallel> parallel)
    : options_(std::move(options)),
      config_(config),
      data_(std::move(data)),
      parallel_(std::move(parallel)) {
  if (parallel_ && parallel_->world_size() == 1) parallel_.reset();
  primary_ = !parallel_ || parallel_->is_primary();
  if (options_.output_dir.empty()) {
    throw std::invalid_argument("training option 'output_dir' must be set");
  }
  if (options_.steps < 1 || options_.log_every < 1 ||
      options_.checkpoint_every < 1) {
    throw std::invalid_argument(
        "training options 'steps', 'log_every' and 'checkpoint_every' must "
        "be >= 1");
  }
  if (options_.snapshot_every < 0) {
    throw std::invalid_argument(
        "training option 'snapshot_every' must be >= 0 (0 = no snapshots)");
  }
  const fs::path out(options_.output_dir);
  if (primary_) {
    std::error_code error;
    fs::create_directories(out, error);
    if (error) {
      throw std::invalid_argument("cannot create output_dir '" + out.string() +
                                  "': " + error.message());
    }
  }
  agent_ =
      MakeAgent(config_, std::shared_ptr<const Dataset>(data_, &data_->dataset),
                parallel_);

  if (primary_ && !options_.resume) {
    // A fresh run drops the old checkpoint now, not at its first save: a run
    // killed before that would otherwise leave the old weights beside the
    // new resolved_config.yaml.
    for (const char* dir : {kCheckpointDir, kCheckpointOld, kCheckpointNew}) {
      fs::remove_all(out / dir);
    }
  }
  // A crash between the renames of SaveCheckpoint leaves only .old.
  if (primary_ && !fs::exists(out / kCheckpointDir) &&
      fs::exists(out / kCheckpointOld)) {
    fs::rename(out / kCheckpointOld, out / kCheckpointDir);
  }
  if (parallel_) parallel_->Barrier();  // rank 0 has repaired the folder
  bool loaded = false;
  if (options_.resume && fs::exists(out / kCheckpointDir / kCheckpointFile)) {
    agent_->LoadCheckpoint((out / kCheckpointDir).string());
    resumed_from_ = agent_->step();
    loaded = true;
  }
  if (parallel_) {
    // -min = max of -x: one collective tells whether all ranks agree.
    const int64_t most = parallel_->Max(resumed_from_);
    const int64_t least = -parallel_->Max(-resumed_from_);
    if (most != least) {
      throw std::runtime_error(
          "distributed: rank " + std::to_string(parallel_->rank()) +
          " resumes from step " + std::to_string(resumed_from_) +
          " but the ranks range over steps " + std::to_string(least) + ".." +
          std::to_string(most) +
          ": every rank must see rank 0's checkpoint "
          "in '" +
          out.string() + "' (a shared folder, or a copy)");
    }
  }
  CheckResumedSettings(out.string(), loaded);
  if (!primary_) return;  // rank 0 alone writes the run folder
  if (resumed_from_ > 0) {
    TruncateMetrics(out / kMetricsFile, resumed_from_);
  } else {
    oril_episodes::WriteFileAtomically((out / kMetricsFile).string(),
                                       std::string(kMetricsHeader) + "\n");
  }
  YAML::Emitter schedule;
  schedule << YAML::BeginMap;
  KeyWriter keys(&schedule);
  keys.Section("training", [this](auto& training) {
    VisitTrainingScheduleKeys(options_, training);
  });
  schedule << YAML::EndMap;
  std::string resolved =
      AgentConfigToYaml(config_) + "\n" + schedule.c_str() + "\n";
  if (parallel_) {
    // Batch sizes above are global; each rank draws 1/world_size of them.
    resolved += "distributed:\n  world_size: " +
                std::to_string(parallel_->world_size()) + "\n";
  }
  oril_episodes::WriteFileAtomically((out / kResolvedConfigFile).string(),
                                     resolved);
  oril_episodes::WriteFileAtomically((out / "dataset_report.yaml").string(),
                                     DatasetReport(*data_));
}

void TrainingRun::CheckResumedSettings(const std::string& out_dir,
                                       bool loaded) const {
  // Every rank reads the checkpoint it loaded (a shared folder, or a copy),
  // then all refuse together: a rank that threw alone would leave the
  // others waiting in the next collective.
  const fs::path out(out_dir);
  // Checkpoints written before settings.yaml existed are described by the
  // run folder's resolved_config.yaml.
  fs::path earlier = out / kCheckpointDir / kCheckpointSettingsFile;
  if (!fs::exists(earlier)) earlier = out / kResolvedConfigFile;
  std::string refusal;
  if (loaded && fs::exists(earlier)) {
    const std::string where = "'" + earlier.string() + "'";
    try {
      const std::vector<std::string> changes = ChangedLearningSettings(
          ReadTextFile(earlier.string()), AgentConfigToYaml(config_));
      if (!changes.empty()) {
        refusal = where + ": the checkpoint at update " +
                  std::to_string(resumed_from_) +
                  " was trained with other learning settings (checkpoint's "
                  "-> this run's: ";
        for (size_t i = 0; i < changes.size(); ++i) {
          refusal += (i ? "; " : "") + changes[i];
        }
        refusal +=
            "). Resume with the checkpoint's settings, or start a new run "
            "(another output_dir, or `train --fresh` / training.resume: "
            "false)";
      }
    } catch (const std::runtime_error& error) {
      refusal = where + " is unreadable (" + error.what() +
                "), so the checkpoint's learning settings are unknown; "
                "restore it, or start a new run (`train --fresh`)";
    }
  }
  const bool any = parallel_ ? parallel_->Max(refusal.empty() ? 0 : 1) != 0
                             : !refusal.empty();
  if (!any) return;
  if (refusal.empty()) {
    refusal =
        "distributed: another rank refused to resume the checkpoint in '" +
        out.string() +
        "' under these learning settings (rank 0's log names them)";
  }
  throw std::runtime_error(refusal);
}

void TrainingRun::ExportPolicy(const std::string& dir) const {
  agent_->ExportPolicy(dir, options_.artifact_dataset_yaml);
}

void TrainingRun::SaveCheckpoint() {
  const fs::path out(options_.output_dir);
  fs::remove_all(out / kCheckpointNew);
  agent_->SaveCheckpoint((out / kCheckpointNew).string());
  oril_episodes::WriteFileAtomically(
      (out / kCheckpointNew / kCheckpointSettingsFile).string(),
      AgentConfigToYaml(config_));
  fs::remove_all(out / kCheckpointOld);
  if (fs::exists(out / kCheckpointDir)) {
    fs::rename(out / kCheckpointDir, out / kCheckpointOld);
  }
  fs::rename(out / kCheckpointNew, out / kCheckpointDir);
  fs::remove_all(out / kCheckpointOld);
}

bool TrainingRun::Run(const ProgressCallback& on_progress,
                      const AnnotationCallback& on_annotation,
                      const std::atomic<bool>* stop) {
  const fs::path out(options_.output_dir);
  std::ofstream metrics;
  if (primary_) metrics.open(out / kMetricsFile, std::ios::app);
  using Clock = std::chrono::steady_clock;
  Clock::time_point window_start = Clock::now();
  int64_t window_steps = 0;
  while (agent_->step() < options_.steps) {
    bool stopping = stop && stop->load();
    // Any rank's Ctrl-C stops every rank after the same update.
    if (parallel_) stopping = parallel_->Max(stopping ? 1 : 0) != 0;
    if (stopping) {
      agent_->GatherRankStates();
      if (primary_) SaveCheckpoint();
      return false;
    }
    Metrics step_metrics = agent_->Step();
    ++window_steps;
    const int64_t step = agent_->step();
    if (step % options_.log_every == 0 || step == options_.steps) {
      if (parallel_) {
        // Same keys on every rank (same code path), in map order.
        std::vector<double> values;
        for (const auto& item : step_metrics) values.push_back(item.second);
        values = parallel_->Mean(values);
        size_t i = 0;
        for (auto& item : step_metrics) item.second = values[i++];
      }
      if (primary_) {
        for (const auto& [name, value] : step_metrics) {
          if (name != "step")
            metrics << step << ',' << name << ',' << value << '\n';
        }
        metrics.flush();
      }
      const double seconds =
          std::chrono::duration<double>(Clock::now() - window_start).count();
      TrainingProgress progress;
      progress.step = step;
      progress.total = options_.steps;
      progress.steps_per_second = seconds > 0 ? window_steps / seconds : 0.0;
      progress.eta_seconds =
          progress.steps_per_second > 0
              ? (options_.steps - step) / progress.steps_per_second
              : 0.0;
      progress.metrics = step_metrics;
      if (on_progress && primary_) on_progress(progress);
      window_start = Clock::now();
      window_steps = 0;
    }
    // Snapshot before the checkpoint: a run resumed from this checkpoint
    // never misses the snapshot of its step.
    if (primary_ && options_.snapshot_every > 0 &&
        step % options_.snapshot_every == 0) {
      ExportPolicy(SnapshotDir(options_.output_dir, step));
    }
    if (step % options_.checkpoint_every == 0) {
      agent_->GatherRankStates();
      if (primary_) SaveCheckpoint();
    }
  }
  agent_->GatherRankStates();
  if (!primary_) return true;
  SaveCheckpoint();
  ExportPolicy((out / "policy").string());
  if (agent_->has_reward_model()) WriteAnnotations(on_annotation);
  return true;
}

void TrainingRun::WriteAnnotations(const AnnotationCallback& on_annotation) {
  const fs::path dir = fs::path(options_.output_dir) / "annotations";
  fs::create_directories(dir);
  std::ostringstream summary;
  summary << "episode,label,source,outcome,length,mean_reward,part\n";
  const std::vector<std::string> parts = DatasetParts(*agent_, *data_);
  std::vector<EpisodeRewards> diagnostic_input;
  const Dataset& dataset = data_->dataset;
  for (size_t index = 0; index < data_->episodes.size(); ++index) {
    const EpisodeRecord& e = data_->episodes[index];
    EpisodeAnnotation annotation;
    annotation.episode = &e;
    const at::Tensor reward = AnnotateEpisode(*agent_, data_->dataset, index)
                                  .to(at::kCPU)
                                  .to(at::kFloat)
                                  .contiguous();
    annotation.reward.assign(reward.data_ptr<float>(),
                             reward.data_ptr<float>() + reward.numel());
    const at::Tensor stamps =
        data_->stamps.slice(0, e.begin, e.begin + e.length);
    annotation.stamps.assign(stamps.data_ptr<int64_t>(),
                             stamps.data_ptr<int64_t>() + e.length);
    std::ostringstream csv;
    csv << "step,stamp_ns,reward\n";
    double sum = 0.0;
    for (int64_t t = 0; t < e.length; ++t) {
      csv << t << ',' << annotation.stamps[t] << ',';
      if (t + 1 < e.length) {
        csv << annotation.reward[t];
        sum += annotation.reward[t];
      }
      csv << '\n';
    }
    oril_episodes::WriteFileAtomically((dir / (e.id + ".csv")).string(),
                                       csv.str());
    EpisodeRewards rewards;
    rewards.unlabeled = e.label == EpisodeLabel::kUnlabeled;
    rewards.outcome = e.outcome;
    rewards.learned = annotation.reward;
    if (dataset.has_rewards() && e.length > 1) {
      const at::Tensor truth = dataset.rewards()
                                   .slice(0, e.begin, e.begin + e.length - 1)
                                   .to(at::kFloat)
                                   .contiguous();
      rewards.truth.assign(truth.data_ptr<float>(),
                           truth.data_ptr<float>() + truth.numel());
    }
    diagnostic_input.push_back(std::move(rewards));
    summary << CsvField(e.id) << ',' << EpisodeLabelName(e.label) << ','
            << CsvField(e.source) << ',' << e.outcome << ',' << e.length << ','
            << (e.length > 1 ? sum / (e.length - 1) : 0.0) << ','
            << parts[index] << '\n';
    if (on_annotation) on_annotation(annotation);
  }
  oril_episodes::WriteFileAtomically((dir / "summary.csv").string(),
                                     summary.str());
  oril_episodes::WriteFileAtomically(
      (dir / kRewardDiagnosticsFile).string(),
      RewardDiagnosticsToJson(ComputeRewardDiagnostics(diagnostic_input)) +
          "\n");
}

}  // namespace oril_learning
