#include "oril_recorder/dataset_report.h"

#include <algorithm>
#include <iomanip>
#include <sstream>

namespace oril_recorder {

void Spread::Add(double value) {
  if (n == 0) {
    min = max = mean = value;
  } else {
    min = std::min(min, value);
    max = std::max(max, value);
    mean += (value - mean) / static_cast<double>(n + 1);
  }
  ++n;
}

DatasetReport BuildReport(const std::vector<EpisodeSummary>& episodes,
                          const std::vector<std::string>& active_files) {
  DatasetReport r;
  r.active_files = active_files;
  for (const EpisodeSummary& s : episodes) {
    ++r.episodes;
    if (s.complete()) ++r.complete;
    ++r.by_source_outcome[{s.source.empty() ? "(none)" : s.source,
                           OutcomeName(s.outcome)}];
    if (!s.robot.empty()) {
      auto& [n, complete] = r.by_robot[s.robot];
      ++n;
      if (s.complete()) ++complete;
    }
    if (s.end_ns > s.start_ns) r.duration_s.Add(s.DurationS());
    r.messages.Add(static_cast<double>(s.TotalMessages()));
    for (const auto& [topic, t] : s.topics) {
      if (t.count >= 2) r.topic_rate_hz[topic].Add(t.RateHz());
    }
    r.dropped += s.TotalDropped();
    r.seq_missing += s.TotalSeqMissing();
    if (!s.complete()) {
      std::string why = StatusName(s.status);
      for (const std::string& p : s.problems) why += "; " + p;
      r.incomplete.emplace_back(s.episode_id, why);
    }
  }
  return r;
}

std::string FormatReport(const DatasetReport& r, const std::string& dir) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2);
  out << "dataset " << dir << ": " << r.episodes << " episodes, " << r.complete
      << " complete, " << r.episodes - r.complete << " incomplete, "
      << r.dropped << " messages dropped, " << r.seq_missing
      << " missing by header.seq\n";
  out << "episodes by source and outcome:\n";
  for (const auto& [key, n] : r.by_source_outcome) {
    out << "  " << std::left << std::setw(28) << key.first << std::setw(10)
        << key.second << std::right << n << "\n";
  }
  if (!r.by_robot.empty()) {
    out << "episodes by robot (complete / all):\n";
    for (const auto& [robot, counts] : r.by_robot) {
      out << "  " << std::left << std::setw(28) << robot << std::right
          << counts.second << " / " << counts.first << "\n";
    }
  }
  out << "length: duration [s] min " << r.duration_s.min << " mean "
      << r.duration_s.mean << " max " << r.duration_s.max << " (over "
      << r.duration_s.n << " ended episodes); messages min "
      << static_cast<int64_t>(r.messages.min) << " mean "
      << std::setprecision(1) << r.messages.mean << std::setprecision(2)
      << " max " << static_cast<int64_t>(r.messages.max) << "\n";
  out << "topic rates [Hz] (min / mean / max over episodes):\n";
  for (const auto& [topic, s] : r.topic_rate_hz) {
    out << "  " << std::left << std::setw(28) << topic << std::right << s.min
        << " / " << s.mean << " / " << s.max << "\n";
  }
  if (!r.incomplete.empty()) {
    out << "incomplete episodes:\n";
    for (const auto& [id, why] : r.incomplete) {
      out << "  " << id << ": " << why << "\n";
    }
  }
  if (!r.active_files.empty()) {
    out << "leftover .bag.active files (run `oril_dataset recover " << dir
        << "` or start the recorder):\n";
    for (const std::string& f : r.active_files) out << "  " << f << "\n";
  }
  return out.str();
}

}  // namespace oril_recorder
