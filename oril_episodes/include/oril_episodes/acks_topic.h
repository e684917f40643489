// The recorder's acknowledgements topic, shared by the recorder (which
// publishes it) and by sources that wait on it (recorder_acks.h).
#ifndef ORIL_EPISODES_ACKS_TOPIC_H_
#define ORIL_EPISODES_ACKS_TOPIC_H_

namespace oril_episodes {

// Private topic of the recorder (oril_msgs/EpisodeEvent, latched): every
// EpisodeEvent once its writer has processed it, whatever the outcome.
constexpr char kAcksTopic[] = "acks";

}  // namespace oril_episodes

#endif  // ORIL_EPISODES_ACKS_TOPIC_H_
