// Joystick episode control: a press is one request, holding or chording
// buttons is none, and a bad mapping is refused.
#include "oril_recorder/joystick_episode_buttons.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace oril_recorder {
namespace {

using R = JoystickRequest;

TEST(JoystickEpisodeButtons, EachPressIsOneRequest) {
  JoystickEpisodeButtons buttons({0, 1, 2, 3});
  EXPECT_EQ(buttons.Update({0, 0, 0, 0}), R::kNone);
  EXPECT_EQ(buttons.Update({1, 0, 0, 0}), R::kStart);
  EXPECT_EQ(buttons.Update({1, 0, 0, 0}), R::kNone);  // held
  EXPECT_EQ(buttons.Update({0, 0, 0, 0}), R::kNone);
  EXPECT_EQ(buttons.Update({0, 1, 0, 0}), R::kEndSuccess);
  EXPECT_EQ(buttons.Update({0, 0, 0, 0}), R::kNone);
  EXPECT_EQ(buttons.Update({0, 0, 1, 0}), R::kEndFailure);
  EXPECT_EQ(buttons.Update({0, 0, 0, 1}), R::kDiscard);
}

TEST(JoystickEpisodeButtons, TwoButtonsTogetherAreNoRequest) {
  JoystickEpisodeButtons buttons({0, 1, 2, 3});
  EXPECT_EQ(buttons.Update({0, 1, 1, 0}), R::kNone);
  EXPECT_EQ(buttons.Update({0, 1, 0, 0}), R::kNone);  // still held
}

TEST(JoystickEpisodeButtons, UnmappedAndShortMessagesAreIgnored) {
  JoystickButtonMap map;
  map.start = 7;
  map.success = 4;
  JoystickEpisodeButtons buttons(map);
  EXPECT_EQ(buttons.Update({1, 1, 1, 1}), R::kNone);  // no button 4 or 7
  EXPECT_EQ(buttons.Update({0, 0, 0, 0, 0, 0, 0, 1}), R::kStart);
  EXPECT_FALSE(JoystickButtonMap{}.any());
}

TEST(JoystickEpisodeButtons, SharedOrNegativeButtonsAreRefused) {
  EXPECT_THROW(JoystickEpisodeButtons({0, 0, 2, 3}), std::invalid_argument);
  EXPECT_THROW(JoystickEpisodeButtons({-2, 1, 2, 3}), std::invalid_argument);
}

}  // namespace
}  // namespace oril_recorder
