// Makes the episode operator's START wait for the recorder's
// acknowledgement of the last END (its ~acks), so that no episode starts
// while the recorder is still behind on the last one: the new episode's
// beginning could be lost to it. A recorder without acknowledgements
// (`rosbag record`) is not waited for. roscpp.
#ifndef ORIL_RECORDER_LAST_END_ACK_WAIT_H_
#define ORIL_RECORDER_LAST_END_ACK_WAIT_H_

#include <memory>
#include <optional>
#include <string>

#include "oril_episodes/recorder_acks.h"

namespace oril_recorder {

class LastEndAckWait {
 public:
  // `recorder`: the recorder node ("" = none); `timeout` [s, wall] for the
  // acknowledgement (0 = never wait); `connect_timeout` [s, wall].
  LastEndAckWait(const std::string& recorder, double timeout,
                 double connect_timeout);

  // END of `episode_id` was published; also notes which recorder process
  // it went to, since a restarted recorder never acknowledges it.
  void RememberEnd(const std::string& episode_id);

  // "" when a START may go ahead, else why not. The END is forgotten
  // either way, so a refused START can be repeated at once.
  std::string WaitForLastEndAck();

  // Takes in the acknowledgements that arrived meanwhile (from a timer).
  void Poll();

 private:
  using Connection = oril_episodes::RecorderAcks::Connection;

  // Asked at every START (a recorder may come, go or be replaced by
  // `rosbag record`); said once per change of the answer.
  bool Connected();

  std::string recorder_;  // resolved; "" = none
  double timeout_;
  double connect_timeout_;
  std::unique_ptr<oril_episodes::RecorderAcks> acks_;
  std::optional<Connection> last_connection_;
  std::string end_id_;  // the last END, until the next START
  std::string end_recorder_uri_;
};

}  // namespace oril_recorder

#endif  // ORIL_RECORDER_LAST_END_ACK_WAIT_H_
