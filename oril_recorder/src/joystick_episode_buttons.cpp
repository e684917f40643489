#include "oril_recorder/joystick_episode_buttons.h"

#include <map>
#include <stdexcept>
#include <utility>

namespace oril_recorder {

std::string JoystickRequestName(JoystickRequest request) {
  switch (request) {
    case JoystickRequest::kNone:
      return "none";
    case JoystickRequest::kStart:
      return "start";
    case JoystickRequest::kEndSuccess:
      return "end as success";
    case JoystickRequest::kEndFailure:
      return "end as failure";
    case JoystickRequest::kDiscard:
      return "discard";
  }
  return "none";
}

bool JoystickButtonMap::any() const {
  return start >= 0 || success >= 0 || failure >= 0 || discard >= 0;
}

JoystickEpisodeButtons::JoystickEpisodeButtons(const JoystickButtonMap& map)
    : map_(map) {
  std::map<int, std::string> used;
  for (const auto& [name, index] :
       {std::pair<const char*, int>{"start", map.start},
        {"success", map.success},
        {"failure", map.failure},
        {"discard", map.discard}}) {
    if (index < -1) {
      throw std::invalid_argument("joystick button '" + std::string(name) +
                                  "' is " + std::to_string(index) +
                                  " (an index from 0, or -1 for none)");
    }
    if (index < 0) continue;
    if (!used.emplace(index, name).second) {
      throw std::invalid_argument("joystick buttons '" + used[index] +
                                  "' and '" + name + "' are both button " +
                                  std::to_string(index));
    }
  }
}

bool JoystickEpisodeButtons::Down(const std::vector<int>& buttons,
                                  int index) const {
  return index >= 0 && static_cast<size_t>(index) < buttons.size() &&
         buttons[index] != 0;
}

JoystickRequest JoystickEpisodeButtons::Update(
    const std::vector<int>& buttons) {
  JoystickRequest request = JoystickRequest::kNone;
  int pressed = 0;
  for (const auto& [index, meaning] :
       {std::pair<int, JoystickRequest>{map_.start, JoystickRequest::kStart},
        {map_.success, JoystickRequest::kEndSuccess},
        {map_.failure, JoystickRequest::kEndFailure},
        {map_.discard, JoystickRequest::kDiscard}}) {
    if (!Down(buttons, index)) continue;
    ++pressed;
    if (!Down(previous_, index)) request = meaning;
  }
  previous_ = buttons;
  // Two mapped buttons down together: ambiguous, so nothing.
  return pressed == 1 ? request : JoystickRequest::kNone;
}

}  // namespace oril_recorder
