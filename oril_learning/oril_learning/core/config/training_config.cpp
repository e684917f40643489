#include "oril_learning/core/config/training_config.h"

#include <filesystem>

#include "oril_learning/core/config/config_keys.h"
#include "oril_learning/core/config/yaml_map_reader.h"
#include "oril_learning/core/runtime/text_file.h"

namespace oril_learning {
namespace {

namespace fs = std::filesystem;

std::string ReadFile(const std::string& path, const std::string& what) {
  std::optional<std::string> text = TryReadTextFile(path);
  if (!text) {
    throw std::invalid_argument("cannot read " + what + " '" + path + "'");
  }
  return *std::move(text);
}

// `path` relative to `base`, unless absolute or starting with '~'.
std::string Resolve(const fs::path& base, const std::string& path) {
  if (path.empty() || path[0] == '/' || path[0] == '~') return path;
  return (base / path).lexically_normal().string();
}

}  // namespace

TrainingJobConfig LoadTrainingJobConfig(const std::string& path) {
  const fs::path base = fs::absolute(path).parent_path();
  const YAML::Node root =
      YamlMapReader::Parse(ReadFile(path, "training config"), path);
  YamlMapReader top(root, "", path);
  TrainingJobConfig job;

  if (!top.Has("dataset")) {
    throw std::invalid_argument(path + ": key 'dataset' must be set");
  }
  fs::path dataset_base = base;
  {
    std::string dataset_file;
    if (root["dataset"].IsScalar()) {
      top.Read("dataset", &dataset_file);
      dataset_file = Resolve(base, dataset_file);
      dataset_base = fs::absolute(dataset_file).parent_path();
      job.dataset = LoadDatasetConfig(dataset_file);
    } else {
      top.Child("dataset");  // parsed whole below
      job.dataset =
          ParseDatasetConfig(YAML::Dump(root["dataset"]), path + ": dataset");
    }
    YAML::Node agent = root["agent"];
    top.Child("agent");
    job.agent =
        AgentConfigFromYaml(agent ? YAML::Dump(agent) : "{}", path + ": agent");
  }
  for (std::string& glob : job.dataset.demonstrations.bags)
    glob = Resolve(dataset_base, glob);
  for (std::string& glob : job.dataset.unlabeled.bags)
    glob = Resolve(dataset_base, glob);
  job.dataset.cache_dir = Resolve(dataset_base, job.dataset.cache_dir);

  KeyReader training(top.Child("training"));
  training.Key("output_dir", job.training.output_dir);
  VisitTrainingScheduleKeys(job.training, training);
  training.Key("resume", job.training.resume);
  training.Finish();
  job.training.output_dir = Resolve(base, job.training.output_dir);
  top.Read("annotate_bags", &job.annotate_bags);
  YamlMapReader distributed = top.Child("distributed");
  distributed.Read("world_size", &job.distributed.world_size);
  distributed.Read("rank", &job.distributed.rank);
  distributed.Read("master_addr", &job.distributed.master_addr);
  distributed.Read("master_port", &job.distributed.master_port);
  distributed.Read("backend", &job.distributed.backend);
  distributed.Read("timeout", &job.distributed.timeout);
  distributed.Finish();
  ValidateDistributedOptions(job.distributed, path + ": distributed.");
  top.Finish();
  return job;
}

}  // namespace oril_learning
