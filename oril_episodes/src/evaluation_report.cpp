#include "oril_episodes/evaluation_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "oril_episodes/atomic_file.h"

namespace oril_episodes {
namespace {

// A CSV field, quoted when it holds a separator, quote or line break.
std::string CsvField(const std::string& value) {
  if (value.find_first_of(",\"\n\r") == std::string::npos) return value;
  std::string quoted = "\"";
  for (char c : value) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

nlohmann::json StatisticsJson(const ReportStatistics& s) {
  return {{"episodes", s.episodes},         {"successes", s.successes},
          {"return_mean", s.return_mean},   {"return_std", s.return_std},
          {"return_min", s.return_min},     {"return_max", s.return_max},
          {"success_rate", s.success_rate}, {"length_mean", s.length_mean}};
}

}  // namespace

ReportStatistics Summarize(const std::vector<EpisodeResult>& results) {
  ReportStatistics s;
  s.episodes = static_cast<int>(results.size());
  if (results.empty()) return s;
  double sum = 0.0, length_sum = 0.0;
  s.return_min = s.return_max = results.front().episode_return;
  for (const EpisodeResult& r : results) {
    sum += r.episode_return;
    length_sum += r.length;
    s.successes += r.success ? 1 : 0;
    s.return_min = std::min(s.return_min, r.episode_return);
    s.return_max = std::max(s.return_max, r.episode_return);
  }
  const double n = static_cast<double>(results.size());
  s.return_mean = sum / n;
  s.length_mean = length_sum / n;
  s.success_rate = s.successes / n;
  if (results.size() > 1) {
    double squares = 0.0;
    for (const EpisodeResult& r : results) {
      squares += (r.episode_return - s.return_mean) *
                 (r.episode_return - s.return_mean);
    }
    s.return_std = std::sqrt(squares / (n - 1.0));
  }
  return s;
}

std::map<std::string, ReportStatistics> SummarizeBySource(
    const std::vector<EpisodeResult>& results) {
  std::map<std::string, std::vector<EpisodeResult>> groups;
  for (const EpisodeResult& r : results) groups[r.source].push_back(r);
  std::map<std::string, ReportStatistics> stats;
  for (const auto& [source, group] : groups) stats[source] = Summarize(group);
  return stats;
}

void RewardTally::Add(std::int64_t stamp, double reward) {
  rewards_.emplace(stamp, reward);  // a republished step keeps its first
}

int RewardTally::CountIn(std::int64_t begin, std::int64_t end) const {
  if (end <= begin) return 0;
  return static_cast<int>(
      std::distance(rewards_.lower_bound(begin), rewards_.lower_bound(end)));
}

std::pair<double, int> RewardTally::Take(std::int64_t begin, std::int64_t end) {
  double sum = 0.0;
  int count = 0;
  if (end > begin) {
    for (auto it = rewards_.lower_bound(begin);
         it != rewards_.end() && it->first < end; ++it) {
      sum += it->second;
      ++count;
    }
  }
  rewards_.erase(rewards_.begin(), rewards_.lower_bound(end));
  return {sum, count};
}

std::string EpisodesCsv(const std::vector<EpisodeResult>& results) {
  std::ostringstream out;
  out << "index,episode_id,task,source,seed,length,return,success\n";
  for (const EpisodeResult& r : results) {
    char number[32];
    std::snprintf(number, sizeof(number), "%.6g", r.episode_return);
    out << r.index << ',' << CsvField(r.episode_id) << ',' << CsvField(r.task)
        << ',' << CsvField(r.source) << ',' << r.seed << ',' << r.length << ','
        << number << ',' << (r.success ? 1 : 0) << '\n';
  }
  return out.str();
}

std::string SummaryJson(const ReportInfo& info,
                        const std::vector<EpisodeResult>& results) {
  nlohmann::json json = StatisticsJson(Summarize(results));
  json["label"] = info.label;
  json["task"] = info.task;
  json["base_seed"] = info.base_seed;
  json["episode_length"] = info.episode_length;
  nlohmann::json by_source = nlohmann::json::object();
  for (const auto& [source, stats] : SummarizeBySource(results)) {
    by_source[source] = StatisticsJson(stats);
  }
  json["by_source"] = by_source;
  return json.dump(2) + "\n";
}

std::string SummaryLine(const ReportInfo& info, const ReportStatistics& s) {
  char line[512];
  if (std::isnan(s.return_mean)) {
    std::snprintf(line, sizeof(line),
                  "%s on %s: %d episodes, return unknown, success %d/%d "
                  "(%.2f), mean length %.1f steps",
                  info.label.c_str(), info.task.c_str(), s.episodes,
                  s.successes, s.episodes, s.success_rate, s.length_mean);
    return line;
  }
  std::snprintf(line, sizeof(line),
                "%s on %s: %d episodes, return %.2f +/- %.2f (%.0f .. %.0f), "
                "success %d/%d (%.2f), mean length %.1f steps",
                info.label.c_str(), info.task.c_str(), s.episodes,
                s.return_mean, s.return_std, s.return_min, s.return_max,
                s.successes, s.episodes, s.success_rate, s.length_mean);
  return line;
}

void WriteReport(const std::string& dir, const ReportInfo& info,
                 const std::vector<EpisodeResult>& results) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) {
    throw std::runtime_error("evaluation report: cannot create '" + dir +
                             "': " + error.message());
  }
  const std::filesystem::path root(dir);
  try {
    WriteFileAtomically((root / "episodes.csv").string(), EpisodesCsv(results));
    WriteFileAtomically((root / "summary.json").string(),
                        SummaryJson(info, results));
  } catch (const std::runtime_error& error) {
    throw std::runtime_error(std::string("evaluation report: ") + error.what());
  }
}

}  // namespace oril_episodes
