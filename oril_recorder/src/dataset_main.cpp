// oril_dataset: offline tools for a folder of episode bags (no master).
//   oril_dataset inspect <dir> [--episode-topic /episode]
//   oril_dataset recover <dir> [--episode-topic /episode]
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "oril_recorder/bag_recovery.h"
#include "oril_recorder/bag_summary.h"
#include "oril_recorder/dataset_report.h"
#include "oril_recorder/episode_files.h"

namespace {

constexpr char kDefaultEpisodeTopic[] = "/episode";

int Inspect(const std::string& dir, const std::string& episode_topic) {
  std::vector<oril_recorder::EpisodeSummary> episodes;
  int unreadable = 0;
  for (const std::string& bag : oril_recorder::FindBags(dir)) {
    try {
      episodes.push_back(oril_recorder::LoadEpisode(bag, episode_topic));
    } catch (const std::exception& e) {
      std::cerr << "oril_dataset: " << e.what() << "\n";
      ++unreadable;
    }
  }
  const auto report =
      oril_recorder::BuildReport(episodes, oril_recorder::FindActiveBags(dir));
  std::cout << oril_recorder::FormatReport(report, dir);
  if (unreadable > 0) std::cout << unreadable << " unreadable bags\n";
  return unreadable > 0 ? 1 : 0;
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Inspect or recover a folder of ORIL episode bags"};
  app.require_subcommand(1);
  std::string dir;
  std::string episode_topic = kDefaultEpisodeTopic;
  auto* inspect = app.add_subcommand(
      "inspect",
      "episodes per source and outcome, lengths, topic rates, incomplete");
  inspect->add_option("dir", dir, "folder of <episode_id>.bag files")
      ->required()
      ->check(CLI::ExistingDirectory);
  inspect->add_option("--episode-topic", episode_topic,
                      "topic of the EpisodeEvents in the bags");
  auto* recover = app.add_subcommand(
      "recover", "rebuild leftover .bag.active files as indexed bags");
  recover->add_option("dir", dir, "folder of episode bags")
      ->required()
      ->check(CLI::ExistingDirectory);
  recover->add_option("--episode-topic", episode_topic,
                      "topic of the EpisodeEvents in the bags");
  CLI11_PARSE(app, argc, argv);
  if (inspect->parsed()) return Inspect(dir, episode_topic);
  return Recover(dir, episode_topic);
}
