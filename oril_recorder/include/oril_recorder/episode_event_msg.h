// EpisodeEventInfo (the ROS-free core's event) as an oril_msgs/EpisodeEvent:
// what the episode operator publishes and the recorder acknowledges.
#ifndef ORIL_RECORDER_EPISODE_EVENT_MSG_H_
#define ORIL_RECORDER_EPISODE_EVENT_MSG_H_

#include <oril_msgs/EpisodeEvent.h>

#include <cstdint>

#include "oril_recorder/episode_cutter.h"

namespace oril_recorder {

inline oril_msgs::EpisodeEvent ToEpisodeEventMsg(const EpisodeEventInfo& e) {
  oril_msgs::EpisodeEvent msg;
  msg.header.stamp.fromNSec(static_cast<uint64_t>(e.stamp_ns));
  msg.event =
      e.start ? oril_msgs::EpisodeEvent::START : oril_msgs::EpisodeEvent::END;
  msg.episode_id = e.episode_id;
  msg.task = e.task;
  msg.source = e.source;
  msg.outcome = static_cast<int8_t>(e.outcome);
  return msg;
}

}  // namespace oril_recorder

#endif  // ORIL_RECORDER_EPISODE_EVENT_MSG_H_
