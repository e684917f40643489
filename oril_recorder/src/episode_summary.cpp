#include "oril_recorder/episode_summary.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "oril_episodes/atomic_file.h"

namespace oril_recorder {
namespace {

constexpr double kNsPerSecond = 1e9;

double ToSeconds(int64_t ns) { return static_cast<double>(ns) / kNsPerSecond; }
int64_t FromSeconds(double s) { return std::llround(s * kNsPerSecond); }

}  // namespace

std::string OutcomeName(int outcome) {
  switch (outcome) {
    case kOutcomeUnknown:
      return "unknown";
    case kOutcomeFailure:
      return "failure";
    case kOutcomeSuccess:
      return "success";
    default:
      return "invalid(" + std::to_string(outcome) + ")";
  }
}

int OutcomeFromName(const std::string& name) {
  if (name == "unknown") return kOutcomeUnknown;
  if (name == "failure") return kOutcomeFailure;
  if (name == "success") return kOutcomeSuccess;
  throw std::invalid_argument("outcome '" + name +
                              "' is not one of unknown, failure, success");
}

std::string StatusName(EpisodeStatus status) {
  switch (status) {
    case EpisodeStatus::kRecording:
      return "recording";
    case EpisodeStatus::kComplete:
      return "complete";
    case EpisodeStatus::kIncomplete:
      return "incomplete";
    case EpisodeStatus::kRecovered:
      return "recovered";
  }
  return "incomplete";
}

EpisodeStatus StatusFromName(const std::string& name) {
  if (name == "recording") return EpisodeStatus::kRecording;
  if (name == "complete") return EpisodeStatus::kComplete;
  if (name == "incomplete") return EpisodeStatus::kIncomplete;
  if (name == "recovered") return EpisodeStatus::kRecovered;
  throw SummaryError("status '" + name + "' is not one of recording, " +
                     "complete, incomplete, recovered");
}

uint64_t EpisodeSummary::TotalMessages() const {
  uint64_t total = 0;
  for (const auto& [topic, stats] : topics) total += stats.count;
  return total;
}

uint64_t EpisodeSummary::TotalDropped() const {
  uint64_t total = 0;
  for (const auto& [topic, stats] : topics) {
    total += stats.dropped + stats.write_failed;
  }
  return total;
}

uint64_t EpisodeSummary::TotalSeqMissing() const {
  uint64_t total = 0;
  for (const auto& [topic, stats] : topics) total += stats.seq_missing;
  return total;
}

double EpisodeSummary::DurationS() const {
  return end_ns > start_ns ? ToSeconds(end_ns - start_ns) : 0.0;
}

std::string SummaryToYaml(const EpisodeSummary& s) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "episode_id" << YAML::Value << s.episode_id;
  out << YAML::Key << "task" << YAML::Value << s.task;
  out << YAML::Key << "source" << YAML::Value << s.source;
  out << YAML::Key << "robot" << YAML::Value << s.robot;
  out << YAML::Key << "outcome" << YAML::Value << OutcomeName(s.outcome);
  out << YAML::Key << "status" << YAML::Value << StatusName(s.status);
  out << YAML::Key << "complete" << YAML::Value << s.complete();
  out << YAML::Key << "problems" << YAML::Value << YAML::BeginSeq;
  for (const std::string& problem : s.problems) out << problem;
  out << YAML::EndSeq;
  out << YAML::Key << "warnings" << YAML::Value << YAML::BeginSeq;
  for (const std::string& warning : s.warnings) out << warning;
  out << YAML::EndSeq;
  out << YAML::Key << "start_stamp" << YAML::Value << ToSeconds(s.start_ns);
  out << YAML::Key << "end_stamp" << YAML::Value << ToSeconds(s.end_ns);
  out << YAML::Key << "duration" << YAML::Value << s.DurationS();
  out << YAML::Key << "bag" << YAML::Value << s.bag;
  out << YAML::Key << "compression" << YAML::Value << s.compression;
  out << YAML::Key << "chunk_size" << YAML::Value << s.chunk_size;
  out << YAML::Key << "messages" << YAML::Value << s.TotalMessages();
  out << YAML::Key << "dropped" << YAML::Value << s.TotalDropped();
  out << YAML::Key << "seq_missing" << YAML::Value << s.TotalSeqMissing();
  out << YAML::Key << "topics" << YAML::Value << YAML::BeginMap;
  for (const auto& [topic, t] : s.topics) {
    out << YAML::Key << topic << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "type" << YAML::Value << t.datatype;
    out << YAML::Key << "count" << YAML::Value << t.count;
    out << YAML::Key << "bytes" << YAML::Value << t.bytes;
    out << YAML::Key << "first_stamp" << YAML::Value << ToSeconds(t.first_ns);
    out << YAML::Key << "last_stamp" << YAML::Value << ToSeconds(t.last_ns);
    out << YAML::Key << "rate_hz" << YAML::Value << t.RateHz();
    out << YAML::Key << "seq_gaps" << YAML::Value << t.seq_gaps;
    out << YAML::Key << "seq_missing" << YAML::Value << t.seq_missing;
    out << YAML::Key << "dropped" << YAML::Value << t.dropped;
    out << YAML::Key << "write_failed" << YAML::Value << t.write_failed;
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

EpisodeSummary SummaryFromYaml(const std::string& text,
                               const std::string& origin) {
  try {
    const YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) throw SummaryError(origin + ": not a YAML map");
    EpisodeSummary s;
    s.episode_id = root["episode_id"].as<std::string>();
    s.task = root["task"].as<std::string>("");
    s.source = root["source"].as<std::string>("");
    s.robot = root["robot"].as<std::string>("");
    s.outcome = OutcomeFromName(root["outcome"].as<std::string>("unknown"));
    s.status = StatusFromName(root["status"].as<std::string>());
    if (root["problems"]) {
      for (const auto& p : root["problems"]) {
        s.problems.push_back(p.as<std::string>());
      }
    }
    if (root["warnings"]) {
      for (const auto& w : root["warnings"]) {
        s.warnings.push_back(w.as<std::string>());
      }
    }
    s.start_ns = FromSeconds(root["start_stamp"].as<double>(0.0));
    s.end_ns = FromSeconds(root["end_stamp"].as<double>(0.0));
    s.bag = root["bag"].as<std::string>("");
    s.compression = root["compression"].as<std::string>("none");
    s.chunk_size = root["chunk_size"].as<uint64_t>(0);
    if (root["topics"]) {
      for (const auto& entry : root["topics"]) {
        const YAML::Node& n = entry.second;
        TopicStats t;
        t.datatype = n["type"].as<std::string>("");
        t.count = n["count"].as<uint64_t>(0);
        t.bytes = n["bytes"].as<uint64_t>(0);
        t.first_ns = FromSeconds(n["first_stamp"].as<double>(0.0));
        t.last_ns = FromSeconds(n["last_stamp"].as<double>(0.0));
        t.seq_gaps = n["seq_gaps"].as<uint64_t>(0);
        t.seq_missing = n["seq_missing"].as<uint64_t>(0);
        t.dropped = n["dropped"].as<uint64_t>(0);
        t.write_failed = n["write_failed"].as<uint64_t>(0);
        s.topics[entry.first.as<std::string>()] = t;
      }
    }
    return s;
  } catch (const YAML::Exception& e) {
    throw SummaryError(origin + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw SummaryError(origin + ": " + e.what());
  }
}

void WriteSummaryFile(const EpisodeSummary& summary, const std::string& path) {
  try {
    oril_episodes::WriteFileAtomically(path, SummaryToYaml(summary));
  } catch (const std::runtime_error& error) {
    throw SummaryError(std::string("summary: ") + error.what());
  }
}

EpisodeSummary ReadSummaryFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SummaryError("cannot read summary '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  return SummaryFromYaml(text.str(), path);
}

std::string FormatSummary(const EpisodeSummary& s) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2);
  out << "episode '" << s.episode_id << "' " << StatusName(s.status) << ": "
      << (s.robot.empty() ? "" : "robot '" + s.robot + "', ") << "task '"
      << s.task << "', source '" << s.source << "', outcome "
      << OutcomeName(s.outcome) << ", " << s.DurationS() << " s, "
      << s.TotalMessages() << " messages, " << s.TotalDropped() << " dropped, "
      << s.TotalSeqMissing() << " missing by header.seq";
  for (const auto& [topic, t] : s.topics) {
    out << "\n  " << topic << " ["
        << (t.datatype.empty() ? "type unresolved: no publisher" : t.datatype)
        << "]: " << t.count << " msgs, " << t.RateHz() << " Hz";
    if (t.dropped + t.write_failed + t.seq_missing > 0) {
      out << ", dropped " << t.dropped + t.write_failed << ", seq missing "
          << t.seq_missing << " in " << t.seq_gaps << " gaps";
    }
  }
  for (const std::string& problem : s.problems)
    out << "\n  problem: " << problem;
  for (const std::string& warning : s.warnings)
    out << "\n  warning: " << warning;
  return out.str();
}

}  // namespace oril_recorder
