#include "oril_recorder/episode_cutter.h"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <set>

#include "oril_recorder/episode_files.h"

namespace oril_recorder {
namespace {

// Evicted pre-roll messages remembered for counting a late START's loss.
constexpr size_t kMaxEvictionsKept = 20000;

std::string Seconds(int64_t ns) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3f", static_cast<double>(ns) / 1e9);
  return text;
}

}  // namespace

EpisodeCutter::EpisodeCutter(const CutterOptions& options, EpisodeSink* sink,
                             LogFn log)
    : options_(options),
      sink_(sink),
      log_(std::move(log)),
      recording_since_ns_(options.recording_since_ns) {}

void EpisodeCutter::NoteReceipt(const MessageInfo& info) {
  // Unknown start (sim time before the first /clock): the first message
  // received on a running clock, at the earlier of its receive and message
  // time, so that delivery lag never makes a fresh START look old.
  if (recording_since_ns_ == 0 && info.receive_ns > 0) {
    recording_since_ns_ = std::min(info.receive_ns, TimeOf(info));
  }
}

int64_t EpisodeCutter::TimeOf(const MessageInfo& info) const {
  return MessageTimeNs(info, options_.use_header_stamps);
}

EpisodeCutter::Episode* EpisodeCutter::Find(int64_t time_ns) {
  // Windows are [START, END): a message stamped at END belongs to the next
  // episode (a lockstep simulator stamps the next episode's first step at the
  // previous one's END), even when it arrives before that episode's START.
  for (auto it = open_.rbegin(); it != open_.rend(); ++it) {
    Episode* e = it->get();
    if (time_ns < e->summary.start_ns) continue;
    if (e->ended && time_ns >= e->summary.end_ns) continue;
    return e;
  }
  return nullptr;
}

void EpisodeCutter::OnEvent(const EpisodeEventInfo& event,
                            const QueuedMessage& message, int64_t wall_ns) {
  NoteReceipt(message.info);
  if (event.start) {
    Start(event, message, wall_ns);
  } else {
    End(event, message, wall_ns);
  }
  Tick(wall_ns);
}

void EpisodeCutter::Start(const EpisodeEventInfo& event,
                          const QueuedMessage& message, int64_t wall_ns) {
  try {
    CheckEpisodeId(event.episode_id);
  } catch (const InvalidEpisodeId& e) {
    log_(LogLevel::kError,
         std::string("START ignored, nothing recorded: ") + e.what());
    return;
  }
  for (const auto& open : open_) {
    if (open->summary.episode_id == event.episode_id) {
      log_(LogLevel::kError, "START of episode '" + event.episode_id +
                                 "' while it is already open: ignored");
      return;
    }
  }
  for (const EpisodeSummary& done : closed_) {
    if (done.episode_id == event.episode_id) {
      log_(LogLevel::kError, "START of episode '" + event.episode_id +
                                 "', which was already recorded: ignored " +
                                 "(episode ids must be unique)");
      return;
    }
  }
  for (auto& open : open_) {
    if (open->ended) continue;
    // The running episode never got its END: keep what it has, say so.
    const std::string problem = "interrupted by START of episode '" +
                                event.episode_id + "' before its END";
    log_(LogLevel::kWarn, "START of episode '" + event.episode_id +
                              "' while recording '" + open->summary.episode_id +
                              "': '" + open->summary.episode_id +
                              "' is closed as incomplete");
    open->summary.problems.push_back(problem);
    open->ended = true;
    open->summary.end_ns = event.stamp_ns;
    open->close_at_wall_ns = wall_ns + options_.postroll_wall_ns;
  }

  auto episode = std::make_unique<Episode>();
  EpisodeSummary& s = episode->summary;
  s.episode_id = event.episode_id;
  s.task = event.task;
  s.source = event.source;
  s.status = EpisodeStatus::kRecording;
  s.start_ns = event.stamp_ns;
  s.bag = event.episode_id + ".bag";
  s.compression = options_.compression;
  s.chunk_size = options_.chunk_size;
  for (const std::string& topic : options_.expected_topics) s.topics[topic];
  // A topic of a configured rate that sends nothing is a gap too.
  for (const auto& [topic, rate] : options_.topic_rates_hz) {
    episode->topic_times[topic];
  }
  s.robot = options_.robot;
  const int64_t lag_ns = message.info.receive_ns - event.stamp_ns;
  const std::string lost = LostBeginning(event, lag_ns);
  if (!lost.empty()) {
    s.problems.push_back(lost);
    log_(LogLevel::kWarn, "episode '" + event.episode_id + "': " + lost +
                              "; it will be marked incomplete");
  } else if (lag_ns > options_.preroll_ns) {
    // Late but lossless (e.g. a loaded machine and a simulator far faster
    // than real time): worth knowing, not a defect of the episode.
    log_(LogLevel::kInfo, "episode '" + event.episode_id + "': START reached " +
                              "the recorder " + Seconds(lag_ns) +
                              " s (message time) after its stamp; nothing " +
                              "of the episode left the pre-roll meanwhile");
  }
  try {
    sink_->Open(s);
  } catch (const std::exception& e) {
    log_(LogLevel::kError, "episode '" + event.episode_id +
                               "' is NOT being recorded: " + e.what());
    return;
  }
  log_(LogLevel::kInfo, "episode '" + event.episode_id + "' started (task '" +
                            event.task + "', source '" + event.source + "')");
  Episode* e = episode.get();
  open_.push_back(std::move(episode));
  WriteTo(e, message, event.stamp_ns, /*timed=*/false);
  // Latched state published before the episode (/tf_static, ...).
  for (const auto& [key, held] : latched_) {
    if (TimeOf(held.info) < s.start_ns) WriteTo(e, held, TimeOf(held.info));
  }
  // Messages that arrived before the START but belong to the episode.
  for (const Held& held : preroll_) {
    const int64_t time_ns = TimeOf(held.message.info);
    if (Find(time_ns) == e) WriteTo(e, held.message, time_ns);
  }
  for (auto it = preroll_drops_.begin(); it != preroll_drops_.end();) {
    if (Find(TimeOf(*it)) == e) {
      CountDrop(e, *it);
      it = preroll_drops_.erase(it);
    } else {
      ++it;
    }
  }
}

std::string EpisodeCutter::LostBeginning(const EpisodeEventInfo& event,
                                         int64_t lag_ns) {
  if (event.stamp_ns < recording_since_ns_) {
    // E.g. a latched START delivered when the recorder connected.
    return "joined late: START is stamped " +
           Seconds(recording_since_ns_ - event.stamp_ns) +
           " s before the recorder started recording; the beginning of the " +
           "episode was never received";
  }
  if (evicted_newest_ns_ < event.stamp_ns) return "";
  uint64_t count = 0;
  std::set<std::string> topics;
  for (const auto& [time_ns, topic] : evicted_) {
    if (time_ns < event.stamp_ns) continue;
    ++count;
    topics.insert(topic);
  }
  std::string names;
  for (const std::string& topic : topics) {
    names += (names.empty() ? "" : ", ") + topic;
  }
  return "lost its beginning: " +
         (count > 0 ? std::to_string(count) : std::string("some")) +
         " messages stamped after START" +
         (names.empty() ? "" : " (" + names + ")") +
         " left the pre-roll buffer before START reached the recorder, " +
         Seconds(lag_ns) +
         " s after its stamp (pre-roll: " + Seconds(options_.preroll_ns) +
         " s of message time and " + Seconds(options_.preroll_wall_ns) +
         " s wall, at most " + std::to_string(options_.preroll_max_bytes) +
         " bytes)";
}

void EpisodeCutter::End(const EpisodeEventInfo& event,
                        const QueuedMessage& message, int64_t wall_ns) {
  Episode* recording = nullptr;
  for (auto& open : open_) {
    if (!open->ended) recording = open.get();
  }
  if (recording == nullptr) {
    log_(LogLevel::kWarn, "END of episode '" + event.episode_id +
                              "' without START: ignored, nothing recorded");
    return;
  }
  if (recording->summary.episode_id != event.episode_id) {
    log_(LogLevel::kError, "END of episode '" + event.episode_id +
                               "' while recording '" +
                               recording->summary.episode_id + "': ignored, '" +
                               recording->summary.episode_id + "' goes on");
    return;
  }
  EpisodeSummary& s = recording->summary;
  s.end_ns = std::max(event.stamp_ns, s.start_ns);
  s.outcome = event.outcome;
  if (!event.source.empty()) s.source = event.source;
  if (!event.task.empty()) s.task = event.task;
  uint64_t after_end = 0;
  int64_t latest = s.end_ns;
  for (const int64_t t : recording->times_before_end) {
    if (t < s.end_ns) continue;
    ++after_end;
    latest = std::max(latest, t);
  }
  recording->times_before_end.clear();
  if (after_end > 0) {
    // Nothing of the episode is lost, but its bag also holds messages of
    // the next one (the converter cuts by the events and ignores them).
    s.warnings.push_back(
        "END arrived late: " + std::to_string(after_end) +
        " messages stamped after END (up to " + Seconds(latest - s.end_ns) +
        " s after it, of the next episode) had already been written into " +
        "this bag; the recorder fell behind its topics (slow the source " +
        "down, e.g. the simulator's ~max_step_rate)");
    log_(LogLevel::kWarn,
         "episode '" + s.episode_id + "': " + s.warnings.back());
  }
  WriteTo(recording, message, s.end_ns, /*timed=*/false);
  recording->ended = true;
  recording->close_at_wall_ns = wall_ns + options_.postroll_wall_ns;
}

void EpisodeCutter::OnMessage(const QueuedMessage& message, int64_t wall_ns) {
  NoteReceipt(message.info);
  const int64_t time_ns = TimeOf(message.info);
  Episode* episode = Find(time_ns);
  if (episode != nullptr) WriteTo(episode, message, time_ns);
  if (message.info.latched) {
    latched_[{message.info.topic, message.info.publisher}] = message;
  }
  Remember(message, wall_ns);
  Tick(wall_ns);
}

void EpisodeCutter::OnDropped(const MessageInfo& info) {
  NoteReceipt(info);
  const int64_t time_ns = TimeOf(info);
  Episode* episode = Find(time_ns);
  if (episode != nullptr) {
    CountDrop(episode, info);
    return;
  }
  // Maybe it belongs to an episode whose START is still on the way.
  preroll_drops_.push_back(info);
  while (!preroll_drops_.empty() &&
         TimeOf(preroll_drops_.front()) < time_ns - options_.preroll_ns) {
    preroll_drops_.pop_front();
  }
}

void EpisodeCutter::CountDrop(Episode* episode, const MessageInfo& info) {
  TopicStats& stats = episode->summary.topics[info.topic];
  if (stats.datatype.empty()) stats.datatype = info.datatype;
  ++stats.dropped;
  // A header.seq gap seen just before the dropped message still counts.
  if (info.seq_missing_before > 0) {
    stats.seq_missing += info.seq_missing_before;
    ++stats.seq_gaps;
  }
}

void EpisodeCutter::WriteTo(Episode* episode, const QueuedMessage& message,
                            int64_t time_ns, bool timed) {
  TopicStats& stats = episode->summary.topics[message.info.topic];
  if (episode->failed) {
    if (stats.datatype.empty()) stats.datatype = message.info.datatype;
    ++stats.write_failed;
    return;
  }
  try {
    sink_->Write(episode->summary.episode_id, message, time_ns);
    stats.AddRecorded(message.info, time_ns);
    if (!episode->ended) episode->times_before_end.push_back(time_ns);
    // A message without a stamp (/clock, std_msgs) is placed by when it
    // arrived, which says nothing about its stream's coverage.
    if (timed && !message.info.latched && message.info.stamp_ns != 0 &&
        options_.coverage_exempt.count(message.info.topic) == 0) {
      episode->topic_times[message.info.topic].push_back(time_ns);
    }
  } catch (const std::exception& e) {
    episode->failed = true;
    if (stats.datatype.empty()) stats.datatype = message.info.datatype;
    ++stats.write_failed;
    const std::string problem = std::string("write failed: ") + e.what();
    episode->summary.problems.push_back(problem);
    log_(LogLevel::kError, "episode '" + episode->summary.episode_id +
                               "': " + problem +
                               "; the rest of the episode is lost and it " +
                               "will be marked incomplete");
  }
}

void EpisodeCutter::Remember(const QueuedMessage& message, int64_t wall_ns) {
  preroll_.push_back({message, wall_ns});
  preroll_bytes_ += message.info.bytes;
  const int64_t newest = TimeOf(message.info);
  while (!preroll_.empty()) {
    const Held& oldest = preroll_.front();
    const bool old_in_message_time =
        TimeOf(oldest.message.info) < newest - options_.preroll_ns;
    const bool old_in_wall_time =
        options_.preroll_wall_ns <= 0 ||
        oldest.wall_ns < wall_ns - options_.preroll_wall_ns;
    if (preroll_bytes_ <= options_.preroll_max_bytes &&
        !(old_in_message_time && old_in_wall_time)) {
      break;
    }
    Evict();
  }
}

void EpisodeCutter::Evict() {
  const MessageInfo& info = preroll_.front().message.info;
  const int64_t time_ns = TimeOf(info);
  evicted_newest_ns_ = std::max(evicted_newest_ns_, time_ns);
  evicted_.emplace_back(time_ns, info.topic);
  if (evicted_.size() > kMaxEvictionsKept) evicted_.pop_front();
  preroll_bytes_ -= info.bytes;
  preroll_.pop_front();
}

void EpisodeCutter::Tick(int64_t wall_ns) {
  for (size_t i = 0; i < open_.size();) {
    Episode* e = open_[i].get();
    if (e->ended && wall_ns >= e->close_at_wall_ns) {
      CloseEpisode(e);
      open_.erase(open_.begin() + static_cast<std::ptrdiff_t>(i));
    } else {
      ++i;
    }
  }
}

void EpisodeCutter::CloseEpisode(Episode* e) {
  EpisodeSummary& s = e->summary;
  if (!e->ended) {
    s.problems.push_back("no END event");
  } else if (options_.check_coverage) {
    // Only [START, END) counts: a late END leaves the next episode's first
    // messages in this bag.
    TopicTimes inside;
    for (const auto& [topic, times] : e->topic_times) {
      std::vector<int64_t>& kept = inside[topic];
      for (const int64_t t : times) {
        if (t >= s.start_ns && t < s.end_ns) kept.push_back(t);
      }
    }
    for (const std::string& problem : CoverageProblems(
             inside, s.start_ns, s.end_ns, options_.topic_rates_hz)) {
      s.problems.push_back(problem);
    }
  }
  s.status = s.problems.empty() ? EpisodeStatus::kComplete
                                : EpisodeStatus::kIncomplete;
  try {
    sink_->Close(s);
  } catch (const std::exception& ex) {
    s.problems.push_back(std::string("closing failed: ") + ex.what());
    s.status = EpisodeStatus::kIncomplete;
    log_(LogLevel::kError,
         "episode '" + s.episode_id + "': closing failed: " + ex.what());
  }
  const bool lossy = s.TotalDropped() + s.TotalSeqMissing() > 0;
  log_(s.complete() && !lossy ? LogLevel::kInfo : LogLevel::kWarn,
       FormatSummary(s));
  closed_.push_back(s);
}

void EpisodeCutter::Shutdown(const std::string& reason) {
  for (auto& open : open_) {
    if (!open->ended) {
      open->summary.problems.push_back(reason);
      open->ended = true;
    }
    CloseEpisode(open.get());
  }
  open_.clear();
}

std::vector<std::string> EpisodeCutter::OpenEpisodes() const {
  std::vector<std::string> ids;
  for (const auto& open : open_) ids.push_back(open->summary.episode_id);
  return ids;
}

std::string EpisodeCutter::RecordingEpisode() const {
  for (const auto& open : open_) {
    if (!open->ended) return open->summary.episode_id;
  }
  return "";
}

}  // namespace oril_recorder
