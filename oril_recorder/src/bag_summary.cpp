#include "oril_recorder/bag_summary.h"

#include <oril_msgs/EpisodeEvent.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <filesystem>
#include <stdexcept>

#include "oril_recorder/episode_files.h"
#include "oril_recorder/header_prefix.h"

namespace oril_recorder {

EpisodeSummary SummarizeBag(const std::string& bag_path,
                            const std::string& episode_topic) {
  EpisodeSummary s;
  s.episode_id = EpisodeIdOfBag(bag_path);
  s.bag = std::filesystem::path(bag_path).filename().string();
  bool has_start = false;
  bool has_end = false;
  try {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
    for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
      MessageInfo info;
      info.topic = m.getTopic();
      info.datatype = m.getDataType();
      info.bytes = m.size();
      info.receive_ns = static_cast<int64_t>(m.getTime().toNSec());
      if (info.topic == episode_topic) {
        const auto e = m.instantiate<oril_msgs::EpisodeEvent>();
        if (e) {
          info.stamp_ns = static_cast<int64_t>(e->header.stamp.toNSec());
          if (e->event == oril_msgs::EpisodeEvent::START) {
            has_start = true;
            s.start_ns = info.stamp_ns;
            s.task = e->task;
            s.source = e->source;
          } else {
            has_end = true;
            s.end_ns = info.stamp_ns;
            s.outcome = e->outcome;
            if (!e->source.empty()) s.source = e->source;
          }
        }
      } else if (DefinitionStartsWithHeader(m.getMessageDefinition())) {
        std::vector<uint8_t> buffer(m.size());
        ros::serialization::OStream stream(buffer.data(),
                                           static_cast<uint32_t>(m.size()));
        m.write(stream);
        const auto prefix = ParseHeaderPrefix(buffer.data(), buffer.size());
        if (prefix) info.stamp_ns = prefix->stamp_ns;
      }
      s.topics[info.topic].AddRecorded(info, MessageTimeNs(info, true));
    }
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error("cannot read bag '" + bag_path + "': " + e.what());
  }
  if (!has_start) s.problems.push_back("no START event");
  if (!has_end) s.problems.push_back("no END event");
  s.status = s.problems.empty() ? EpisodeStatus::kComplete
                                : EpisodeStatus::kIncomplete;
  return s;
}

EpisodeSummary LoadEpisode(const std::string& bag_path,
                           const std::string& episode_topic) {
  const std::string id = EpisodeIdOfBag(bag_path);
  const std::string yaml =
      (std::filesystem::path(bag_path).parent_path() / (id + ".yaml")).string();
  const EpisodeSummary from_bag = SummarizeBag(bag_path, episode_topic);
  if (!std::filesystem::exists(yaml)) return from_bag;
  EpisodeSummary s;
  try {
    s = ReadSummaryFile(yaml);
  } catch (const SummaryError& e) {
    EpisodeSummary fallback = from_bag;
    fallback.problems.push_back(std::string("summary unreadable: ") + e.what());
    fallback.status = EpisodeStatus::kIncomplete;
    return fallback;
  }
  if (s.TotalMessages() != from_bag.TotalMessages()) {
    s.problems.push_back("summary says " + std::to_string(s.TotalMessages()) +
                         " messages, the bag holds " +
                         std::to_string(from_bag.TotalMessages()));
    if (s.status == EpisodeStatus::kComplete) {
      s.status = EpisodeStatus::kIncomplete;
    }
  }
  return s;
}

}  // namespace oril_recorder
