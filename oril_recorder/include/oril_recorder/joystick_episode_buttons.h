// Episode control from a joystick (sensor_msgs/Joy buttons): which button
// starts an episode, ends it as a success or a failure, or discards it. A
// request is a press (up in the previous message, down now) of exactly one
// mapped button, so holding a button or pressing two at once never repeats
// or mixes requests. ROS-free: the operator node feeds it each message.
#ifndef ORIL_RECORDER_JOYSTICK_EPISODE_BUTTONS_H_
#define ORIL_RECORDER_JOYSTICK_EPISODE_BUTTONS_H_

#include <string>
#include <vector>

namespace oril_recorder {

enum class JoystickRequest {
  kNone,
  kStart,
  kEndSuccess,
  kEndFailure,
  kDiscard
};
std::string JoystickRequestName(JoystickRequest request);

// Button indices into sensor_msgs/Joy.buttons; -1 = not mapped.
struct JoystickButtonMap {
  int start = -1;
  int success = -1;
  int failure = -1;
  int discard = -1;

  bool any() const;
};

class JoystickEpisodeButtons {
 public:
  // Throws std::invalid_argument naming the buttons when two requests share
  // one button or an index is below -1.
  explicit JoystickEpisodeButtons(const JoystickButtonMap& map);

  // The request of this message's buttons (kNone most of the time). A
  // button beyond the message's length counts as up.
  JoystickRequest Update(const std::vector<int>& buttons);

 private:
  bool Down(const std::vector<int>& buttons, int index) const;

  JoystickButtonMap map_;
  std::vector<int> previous_;
};

}  // namespace oril_recorder

#endif  // ORIL_RECORDER_JOYSTICK_EPISODE_BUTTONS_H_
