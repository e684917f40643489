// oril_dataset: offline tools for a folder of episode bags (no master).
//   oril_dataset inspect <dir> [--episode-topic /episode] [--no-signals]
//   oril_dataset recover <dir> [--episode-topic /episode]
//   oril_dataset preview <bag> [-o episode.png]
//   oril_dataset label <dir> [<episode_id>...] [--role demonstration|discard|
//       none] [--outcome success|failure|unknown|recorded]
#include <CLI/CLI.hpp>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "oril_recorder/bag_recovery.h"
#include "oril_recorder/bag_summary.h"
#include "oril_recorder/dataset_report.h"
#include "oril_recorder/episode_files.h"
#include "oril_recorder/episode_labels.h"
#include "oril_recorder/episode_preview.h"
#include "oril_recorder/signal_stats.h"

namespace {

constexpr char kDefaultEpisodeTopic[] = "/episode";

int Inspect(const std::string& dir, const std::string& episode_topic,
            bool signals) {
  std::vector<oril_recorder::EpisodeSummary> episodes;
  oril_recorder::SignalStats stats;
  int unreadable = 0;
  for (const std::string& bag : oril_recorder::FindBags(dir)) {
    try {
      episodes.push_back(oril_recorder::LoadEpisode(bag, episode_topic));
      if (signals) oril_recorder::AddBagSignals(bag, &stats);
    } catch (const std::exception& e) {
      std::cerr << "oril_dataset: " << e.what() << "\n";
      ++unreadable;
    }
  }
  const auto report =
      oril_recorder::BuildReport(episodes, oril_recorder::FindActiveBags(dir));
  std::cout << oril_recorder::FormatReport(report, dir);
  if (signals) std::cout << oril_recorder::FormatSignals(stats);
  if (unreadable > 0) std::cout << unreadable << " unreadable bags\n";
  return unreadable > 0 ? 1 : 0;
}

int Preview(const std::string& bag, std::string png,
            const oril_recorder::PreviewOptions& options) {
  if (png.empty()) {
    const size_t dot = bag.rfind(".bag");
    png =
        (dot == std::string::npos ? bag : bag.substr(0, dot)) + ".preview.png";
  }
  try {
    const auto c = oril_recorder::WriteEpisodePreview(bag, png, options);
    std::cout << "wrote " << png << ": " << c.frames << " camera frames, "
              << c.joints << " joints, " << c.command_dimensions
              << " command dimensions"
              << (c.reward ? ", learned reward" : ", no reward topic") << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "oril_dataset: " << e.what() << "\n";
    return 1;
  }
}

int Recover(const std::string& dir, const std::string& episode_topic) {
  int failed = 0;
  const auto actives = oril_recorder::FindActiveBags(dir);
  if (actives.empty()) std::cout << "no .bag.active files in " << dir << "\n";
  for (const std::string& active : actives) {
    try {
      const auto r = oril_recorder::RecoverActiveBag(active, episode_topic);
      std::cout << "recovered " << active << " -> " << r.bag_path << ": "
                << r.messages << " messages, " << r.chunks_intact
                << " closed chunks, " << r.bytes_lost << " bytes lost\n";
    } catch (const std::exception& e) {
      std::cerr << "oril_dataset: " << e.what() << "\n";
      ++failed;
    }
  }
  return failed > 0 ? 1 : 0;
}

// Labels episodes of `dir` after recording (labels.yaml; no bag is
// rewritten), or lists the labels when no id is given.
int Label(const std::string& dir, const std::vector<std::string>& ids,
          const std::string& role, const std::string& outcome) {
  try {
    oril_recorder::EpisodeLabels labels =
        oril_recorder::EpisodeLabels::Load(dir);
    if (ids.empty()) {
      for (const auto& [id, label] : labels.all()) {
        std::cout << id << ": " << (label.role.empty() ? "-" : label.role)
                  << ", outcome "
                  << (label.outcome ? oril_recorder::OutcomeName(*label.outcome)
                                    : std::string("as recorded"))
                  << "\n";
      }
      if (labels.all().empty()) std::cout << "no labels in " << dir << "\n";
      return 0;
    }
    if (role.empty() && outcome.empty()) {
      std::cerr << "oril_dataset label: give --role or --outcome\n";
      return 2;
    }
    for (const std::string& id : ids) {
      if (!std::filesystem::exists(oril_recorder::EpisodeBagPath(dir, id))) {
        std::cerr << "oril_dataset label: no episode '" << id << "' ("
                  << oril_recorder::EpisodeBagPath(dir, id)
                  << " does not exist); nothing labelled\n";
        return 1;
      }
      oril_recorder::EpisodeLabel label;
      if (const auto* old = labels.Find(id)) label = *old;
      if (!role.empty()) label.role = role == "none" ? "" : role;
      if (outcome == "recorded") {
        label.outcome.reset();
      } else if (!outcome.empty()) {
        label.outcome = oril_recorder::OutcomeFromName(outcome);
      }
      labels.Set(id, label);
    }
    labels.Save(dir);
    std::cout << "labelled " << ids.size() << " episodes in "
              << oril_recorder::LabelsPath(dir) << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "oril_dataset: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Inspect, preview or recover ORIL episode bags"};
  app.require_subcommand(1);
  std::string dir;
  std::string episode_topic = kDefaultEpisodeTopic;
  auto* inspect = app.add_subcommand(
      "inspect",
      "episodes per source and outcome, lengths, topic rates, incomplete; "
      "per-dimension statistics of joint states, commands and images");
  inspect->add_option("dir", dir, "folder of <episode_id>.bag files")
      ->required()
      ->check(CLI::ExistingDirectory);
  inspect->add_option("--episode-topic", episode_topic,
                      "topic of the EpisodeEvents in the bags");
  bool no_signals = false;
  inspect->add_flag("--no-signals", no_signals,
                    "skip the per-dimension statistics (joint states, "
                    "commands, image sizes), which read every message");
  auto* recover = app.add_subcommand(
      "recover", "rebuild leftover .bag.active files as indexed bags");
  recover->add_option("dir", dir, "folder of episode bags")
      ->required()
      ->check(CLI::ExistingDirectory);
  recover->add_option("--episode-topic", episode_topic,
                      "topic of the EpisodeEvents in the bags");
  std::string bag, png;
  oril_recorder::PreviewOptions preview_options;
  auto* preview = app.add_subcommand(
      "preview",
      "one episode as a PNG: camera frames, joint positions, commands and "
      "the learned reward of an annotated bag");
  preview->add_option("bag", bag, "an episode bag")
      ->required()
      ->check(CLI::ExistingFile);
  preview->add_option("-o,--output", png,
                      "PNG to write (default: <bag>.preview.png)");
  preview->add_option("--image-topic", preview_options.image_topic,
                      "camera topic (default: the first image topic)");
  preview->add_option("--joints-topic", preview_options.joints_topic,
                      "joint state topic (default: the first)");
  preview->add_option("--command-topic", preview_options.command_topic,
                      "command topic (default: the first)");
  preview
      ->add_option("--frames", preview_options.frames,
                   "camera frames in the strip")
      ->check(CLI::Range(1, 32));
  auto* label = app.add_subcommand(
      "label",
      "label episodes after recording (demonstration, discard, outcome) in "
      "<dir>/labels.yaml without rewriting bags; without ids: list labels");
  std::vector<std::string> ids;
  std::string role, outcome;
  label->add_option("dir", dir, "folder of episode bags")->required();
  label->add_option("episode_ids", ids, "episodes to label");
  label->add_option("--role", role, "demonstration, discard or none")
      ->check(CLI::IsMember({"demonstration", "discard", "none"}));
  label
      ->add_option("--outcome", outcome,
                   "success, failure, unknown, or recorded (the END's)")
      ->check(CLI::IsMember({"success", "failure", "unknown", "recorded"}));
  CLI11_PARSE(app, argc, argv);
  if (label->parsed()) return Label(dir, ids, role, outcome);
  if (preview->parsed()) return Preview(bag, png, preview_options);
  if (inspect->parsed()) return Inspect(dir, episode_topic, !no_signals);
  return Recover(dir, episode_topic);
}
