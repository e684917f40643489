cmake_minimum_required(VERSION 3.10)
project(oril_msgs)

find_package(catkin REQUIRED COMPONENTS actionlib_msgs message_generation
  std_msgs)

add_message_files(FILES
  ActionCommand.msg
  EpisodeEvent.msg
  TaskStatus.msg
  TrainingProgress.msg
)
add_service_files(FILES ResetEpisode.srv)
generate_messages(DEPENDENCIES std_msgs)

# include/ (header-only, as sensor_msgs ships image_encodings.h):
# oril_msgs/robot_frames.h, the multi-robot naming rule, and the kinova-ros
# driver's types (kinova_services.h, kinova_finger_action.h).
catkin_package(INCLUDE_DIRS include
  CATKIN_DEPENDS actionlib_msgs message_runtime std_msgs)

install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(roscpp_serialization REQUIRED)
  catkin_add_gtest(oril_msgs_serialization_test test/serialization_test.cpp
    test/robot_frames_test.cpp test/kinova_finger_action_test.cpp)
  target_include_directories(oril_msgs_serialization_test PRIVATE include)
  target_include_directories(oril_msgs_serialization_test SYSTEM PRIVATE
    ${catkin_INCLUDE_DIRS} ${roscpp_serialization_INCLUDE_DIRS})
  target_compile_options(oril_msgs_serialization_test PRIVATE
    -Wall -Wextra -Werror)
  target_link_libraries(oril_msgs_serialization_test
    ${roscpp_serialization_LIBRARIES}
    GTest::gtest_main)
  add_dependencies(oril_msgs_serialization_test ${PROJECT_NAME}_generate_messages_cpp)
  if(TARGET actionlib_msgs_generate_messages_cpp)
    add_dependencies(oril_msgs_serialization_test actionlib_msgs_generate_messages_cpp)
  endif()
endif()
