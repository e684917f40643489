#include "oril_recorder/episode_operator.h"

#include <algorithm>
#include <cctype>
#include <utility>

#include "oril_recorder/episode_files.h"

namespace oril_recorder {

EpisodeOperator::EpisodeOperator(std::string id_prefix,
                                 std::string default_task,
                                 std::string default_source, int first_number)
    : id_prefix_(std::move(id_prefix)),
      default_task_(std::move(default_task)),
      default_source_(std::move(default_source)),
      next_number_(first_number) {}

OperatorResult EpisodeOperator::Start(const std::string& id,
                                      const std::string& task,
                                      const std::string& source,
                                      int64_t stamp_ns) {
  OperatorResult r;
  if (has_running_) {
    r.message = "episode '" + running_.episode_id +
                "' is running; end it before starting another";
    return r;
  }
  EpisodeEventInfo e;
  e.start = true;
  e.episode_id =
      id.empty() ? id_prefix_ + "_" + std::to_string(next_number_) : id;
  e.task = task.empty() ? default_task_ : task;
  e.source = source.empty() ? default_source_ : source;
  e.stamp_ns = stamp_ns;
  try {
    CheckEpisodeId(e.episode_id);
  } catch (const InvalidEpisodeId& error) {
    r.message = error.what();
    return r;
  }
  if (e.source.empty()) {
    r.message =
        "no source given and ~source is empty: say who acts "
        "(teleop, scripted/expert, ...)";
    return r;
  }
  if (id.empty()) ++next_number_;
  has_running_ = true;
  running_ = e;
  r.ok = true;
  r.message = "started episode '" + e.episode_id + "'";
  r.event = e;
  return r;
}

OperatorResult EpisodeOperator::End(int outcome, const std::string& source,
                                    int64_t stamp_ns) {
  OperatorResult r;
  if (!has_running_) {
    r.message = "no episode is running; start one first";
    return r;
  }
  if (outcome < kOutcomeUnknown || outcome > kOutcomeSuccess) {
    r.message = "outcome " + std::to_string(outcome) +
                " is not -1 (unknown), 0 (failure) or 1 (success)";
    return r;
  }
  EpisodeEventInfo e = running_;
  e.start = false;
  e.outcome = outcome;
  if (!source.empty()) e.source = source;
  e.stamp_ns = stamp_ns;
  has_running_ = false;
  running_ = EpisodeEventInfo();
  r.ok = true;
  r.message =
      "ended episode '" + e.episode_id + "' (" + OutcomeName(outcome) + ")";
  r.event = e;
  return r;
}

int NextEpisodeNumber(const std::string& dir, const std::string& prefix) {
  int next = 0;
  const std::string head = prefix + "_";
  for (const std::string& bag : FindBags(dir)) {
    const std::string id = EpisodeIdOfBag(bag);
    if (id.compare(0, head.size(), head) != 0 || id.size() == head.size()) {
      continue;
    }
    const std::string digits = id.substr(head.size());
    if (!std::all_of(digits.begin(), digits.end(),
                     [](char c) { return std::isdigit(c) != 0; }) ||
        digits.size() > 9) {
      continue;
    }
    next = std::max(next, std::stoi(digits) + 1);
  }
  return next;
}

}  // namespace oril_recorder
