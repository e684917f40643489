cmake_minimum_required(VERSION 3.10)
project(oril_recorder)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS
  message_generation oril_episodes oril_msgs rosbag_storage roscpp roslz4 sensor_msgs
  std_msgs std_srvs topic_tools)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
# oril_dataset preview: decoding camera frames, drawing the PNG.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)

add_service_files(FILES EndEpisode.srv StartEpisode.srv)
generate_messages()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_bag ${PROJECT_NAME}_node
    ${PROJECT_NAME}_preview
  CATKIN_DEPENDS message_runtime oril_episodes oril_msgs rosbag_storage roscpp roslz4 sensor_msgs
    std_msgs std_srvs topic_tools
  DEPENDS YAML_CPP
)

# Warnings are errors in our own targets only.
set(ORIL_WARNINGS -Wall -Wextra -Werror)

# ROS-free recorder core: file naming, accounting, summaries, episode cutting.
add_library(${PROJECT_NAME}_core
  src/coverage.cpp
  src/dataset_report.cpp
  src/episode_cutter.cpp
  src/episode_files.cpp
  src/episode_labels.cpp
  src/episode_operator.cpp
  src/episode_summary.cpp
  src/header_prefix.cpp
  src/joystick_episode_buttons.cpp
  src/robot_router.cpp
  src/topic_stats.cpp
)
target_include_directories(${PROJECT_NAME}_core PUBLIC include)
# oril_msgs/robot_frames.h and oril_episodes/atomic_file.h (no ROS
# libraries: of oril_episodes only its ROS-free report library).
target_include_directories(${PROJECT_NAME}_core SYSTEM PRIVATE
  ${oril_msgs_INCLUDE_DIRS} ${oril_episodes_INCLUDE_DIRS})
set(oril_episodes_report_library ${oril_episodes_LIBRARIES})
list(FILTER oril_episodes_report_library INCLUDE REGEX "oril_episodes_report")
target_compile_options(${PROJECT_NAME}_core PRIVATE ${ORIL_WARNINGS})
target_link_libraries(${PROJECT_NAME}_core PUBLIC yaml-cpp
  PRIVATE nlohmann_json::nlohmann_json ${oril_episodes_report_library})

# Bag side, on rosbag_storage only (no roscpp): writing, recovery, inspection.
add_library(${PROJECT_NAME}_bag
  src/bag_recovery.cpp
  src/bag_sink.cpp
  src/bag_summary.cpp
  src/signal_stats.cpp
)
target_include_directories(${PROJECT_NAME}_bag PUBLIC include)
target_include_directories(${PROJECT_NAME}_bag SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_compile_options(${PROJECT_NAME}_bag PRIVATE ${ORIL_WARNINGS})
target_link_libraries(${PROJECT_NAME}_bag ${PROJECT_NAME}_core
  ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_bag oril_msgs_generate_messages_cpp)

# oril_dataset preview: one episode as a PNG (frames, joints, commands,
# reward).
add_library(${PROJECT_NAME}_preview src/episode_preview.cpp)
target_include_directories(${PROJECT_NAME}_preview PUBLIC include)
target_include_directories(${PROJECT_NAME}_preview SYSTEM PRIVATE
  ${catkin_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_compile_options(${PROJECT_NAME}_preview PRIVATE ${ORIL_WARNINGS})
target_link_libraries(${PROJECT_NAME}_preview ${catkin_LIBRARIES} ${OpenCV_LIBS})
add_dependencies(${PROJECT_NAME}_preview oril_msgs_generate_messages_cpp)

# The recorder node: thin roscpp wiring.
add_library(${PROJECT_NAME}_node src/recorder_node.cpp)
target_include_directories(${PROJECT_NAME}_node PUBLIC include)
target_include_directories(${PROJECT_NAME}_node SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_compile_options(${PROJECT_NAME}_node PRIVATE ${ORIL_WARNINGS})
target_link_libraries(${PROJECT_NAME}_node ${PROJECT_NAME}_bag ${catkin_LIBRARIES})

add_executable(recorder_node src/recorder_main.cpp)
target_include_directories(recorder_node SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_compile_options(recorder_node PRIVATE ${ORIL_WARNINGS})
target_link_libraries(recorder_node ${PROJECT_NAME}_node ${catkin_LIBRARIES})

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_bag ${PROJECT_NAME}_node
  ${PROJECT_NAME}_preview
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
)
# Offline dataset tool (no master): inspect, recover.
add_executable(oril_dataset src/dataset_main.cpp)
target_include_directories(oril_dataset SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_compile_options(oril_dataset PRIVATE ${ORIL_WARNINGS})
target_link_libraries(oril_dataset ${PROJECT_NAME}_bag ${PROJECT_NAME}_preview
  CLI11::CLI11)

# Operator tool for real robots: node with services + command line.
add_executable(episode_operator src/episode_operator_main.cpp
  src/arm_motion.cpp src/last_end_ack_wait.cpp)
add_executable(episode_ctl src/episode_ctl_main.cpp)
foreach(t episode_operator episode_ctl)
  target_include_directories(${t} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_compile_options(${t} PRIVATE ${ORIL_WARNINGS})
  target_link_libraries(${t} ${PROJECT_NAME}_core ${catkin_LIBRARIES} CLI11::CLI11)
  add_dependencies(${t} ${PROJECT_NAME}_generate_messages_cpp
    oril_msgs_generate_messages_cpp)
endforeach()

install(TARGETS recorder_node oril_dataset episode_operator episode_ctl
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
catkin_install_python(PROGRAMS scripts/benchmark.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(DIRECTORY launch
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_core_test
    test/coverage_test.cpp
    test/dataset_report_test.cpp
    test/episode_cutter_test.cpp
    test/episode_operator_test.cpp
    test/episode_files_test.cpp
    test/episode_labels_test.cpp
    test/episode_summary_test.cpp
    test/joystick_episode_buttons_test.cpp
    test/robot_router_test.cpp
    test/topic_stats_test.cpp
  )
  target_include_directories(${PROJECT_NAME}_core_test SYSTEM PRIVATE
    ${catkin_INCLUDE_DIRS})
  target_compile_options(${PROJECT_NAME}_core_test PRIVATE ${ORIL_WARNINGS})
  target_link_libraries(${PROJECT_NAME}_core_test ${PROJECT_NAME}_core GTest::gtest_main
    nlohmann_json::nlohmann_json ${catkin_LIBRARIES})
  add_dependencies(${PROJECT_NAME}_core_test oril_msgs_generate_messages_cpp)

  catkin_add_gtest(${PROJECT_NAME}_bag_test test/bag_recovery_test.cpp
    test/signal_stats_test.cpp test/episode_preview_test.cpp)
  target_include_directories(${PROJECT_NAME}_bag_test SYSTEM PRIVATE
    ${catkin_INCLUDE_DIRS})
  target_compile_options(${PROJECT_NAME}_bag_test PRIVATE ${ORIL_WARNINGS})
  target_include_directories(${PROJECT_NAME}_bag_test SYSTEM PRIVATE
    ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_bag_test ${PROJECT_NAME}_bag
    ${PROJECT_NAME}_preview GTest::gtest_main ${catkin_LIBRARIES} ${OpenCV_LIBS})

  # rostests: a stream of known counts, the recorder node, checks on bags.
  find_package(rostest REQUIRED)
  set(test_include_dirs ${catkin_INCLUDE_DIRS})

  add_library(${PROJECT_NAME}_test_support STATIC
    test/bag_checks.cpp test/stream_publisher.cpp)
  target_include_directories(${PROJECT_NAME}_test_support SYSTEM PRIVATE ${test_include_dirs})
  target_include_directories(${PROJECT_NAME}_test_support PUBLIC include)
  target_compile_options(${PROJECT_NAME}_test_support PRIVATE ${ORIL_WARNINGS})
  target_link_libraries(${PROJECT_NAME}_test_support ${catkin_LIBRARIES})
  add_dependencies(${PROJECT_NAME}_test_support oril_msgs_generate_messages_cpp)

  add_executable(stream_publisher_node test/stream_publisher_node.cpp)
  target_include_directories(stream_publisher_node SYSTEM PRIVATE ${test_include_dirs})
  target_compile_options(stream_publisher_node PRIVATE ${ORIL_WARNINGS})
  target_link_libraries(stream_publisher_node ${PROJECT_NAME}_test_support
    ${catkin_LIBRARIES})
  add_dependencies(tests stream_publisher_node recorder_node episode_operator
    episode_ctl oril_dataset)

  add_rostest_gtest(record_episodes_test test/record_episodes.test
    test/record_episodes_test.cpp)
  add_rostest_gtest(record_crash_test test/record_crash.test
    test/record_crash_test.cpp)
  add_rostest_gtest(operator_test test/operator.test test/operator_test.cpp)
  foreach(t record_episodes_test record_crash_test operator_test)
    target_include_directories(${t} SYSTEM PRIVATE ${test_include_dirs})
    target_compile_options(${t} PRIVATE ${ORIL_WARNINGS})
    target_link_libraries(${t} ${PROJECT_NAME}_test_support ${PROJECT_NAME}_core
      ${catkin_LIBRARIES})
  endforeach()
  add_rostest(test/operator_acks.test)
endif()
