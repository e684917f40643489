cmake_minimum_required(VERSION 3.10)
project(oril_bringup)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED)

# The Python package oril_bringup (src/oril_bringup, setup.py): what run_demo
# and oril_study's run_study share. Must come before catkin_package().
catkin_python_setup()

catkin_package()

# The demo pipeline (record -> split -> train -> evaluate in simulation) and
# the flywheel (rounds of deploy -> record -> retrain -> evaluate).
catkin_install_python(PROGRAMS scripts/run_demo scripts/flywheel
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch config
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# Warnings are errors in our own targets only.
set(ORIL_WARNINGS -Wall -Wextra -Werror)

if(CATKIN_ENABLE_TESTING)
  find_package(oril_msgs REQUIRED)
  find_package(roscpp REQUIRED)
  find_package(rostest REQUIRED)
  set(test_include_dirs ${oril_msgs_INCLUDE_DIRS} ${roscpp_INCLUDE_DIRS})

  # Every message type between two nodes.
  add_executable(message_echo_node test/message_echo_node.cpp)
  target_include_directories(message_echo_node SYSTEM PRIVATE ${test_include_dirs})
  target_compile_options(message_echo_node PRIVATE ${ORIL_WARNINGS})
  target_link_libraries(message_echo_node ${roscpp_LIBRARIES})
  add_dependencies(message_echo_node oril_msgs_generate_messages_cpp)
  add_dependencies(tests message_echo_node)

  add_rostest_gtest(message_roundtrip_test test/message_roundtrip.test
    test/message_roundtrip_test.cpp)
  target_include_directories(message_roundtrip_test SYSTEM PRIVATE ${test_include_dirs})
  target_compile_options(message_roundtrip_test PRIVATE ${ORIL_WARNINGS})
  target_link_libraries(message_roundtrip_test ${roscpp_LIBRARIES})
  add_dependencies(message_roundtrip_test oril_msgs_generate_messages_cpp)

  # record.launch + sim.launch: N episodes -> N complete bags, exact counts
  # (checked by oril_recorder's record_episodes_test).
  add_rostest(test/record_sim.test)
  add_rostest(test/record_sim_realtime.test)
  # record_multi_robot.launch: 2 robots, one recorder, one dataset; the
  # learner loads both robots' episodes.
  add_rostest(test/record_multi_robot.test)
  # The demo pipeline end to end at a tiny size.
  add_rostest(test/demo_pipeline.test)
  # A jpeg camera (CompressedImage) recorded, trained on and deployed.
  add_rostest(test/compressed_camera.test)
  # The flywheel: two rounds at a tiny size, interrupted and resumed.
  add_rostest(test/flywheel.test)
  # The flywheel's pure parts: rounds, splits, intervals, resumption.
  add_rostest(test/flywheel_module.test)
  # The Python package of run_demo and run_study: the D_E split rule, the
  # symlink splits, logged commands (pure Python; rostest only hosts it).
  add_rostest(test/pipeline_module.test)
  # Configs for the real arm read no simulator-only topic or frame.
  add_rostest(test/dataset_inputs.test)
  # deploy_jaco.launch resolves to the real arm's limits, disabled at start.
  add_rostest(test/deploy_jaco_config.test)
  # record_jaco.launch: an operator's episode of the driver's topics.
  add_rostest(test/record_jaco.test)
endif()
