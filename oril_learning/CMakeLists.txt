cmake_minimum_required(VERSION 3.10)
project(oril_learning)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS
  actionlib actionlib_msgs diagnostic_updater geometry_msgs oril_episodes
  oril_msgs oril_recorder
  rosbag_storage roscpp
  sensor_msgs std_msgs
  std_srvs tf2 tf2_msgs topic_tools)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Torch REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)

# Headers sit beside their sources in one folder per library
# (oril_learning/{core,ros,safety,deploy}/); the package root is the include
# root: #include "oril_learning/core/agents/policy.h".
catkin_package(
  INCLUDE_DIRS .
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_ros ${PROJECT_NAME}_safety
    ${PROJECT_NAME}_deploy ${PROJECT_NAME}_ros_params
  CATKIN_DEPENDS actionlib_msgs diagnostic_updater geometry_msgs oril_episodes
    oril_msgs
    oril_recorder rosbag_storage roscpp
    sensor_msgs std_msgs std_srvs tf2 tf2_msgs topic_tools
)

# Warnings are errors in our own targets only.
set(ORIL_WARNINGS -Wall -Wextra -Werror)

# ROS-free learning core, a folder per concept: agents/ (the agents and the
# exported policy), networks/ (encoders, heads, reward model, losses, the
# optimiser), data/ (dataset, its cache and config, observation layout,
# step alignment, shards), config/ (agent and training configs, resume
# checks), training/ (the run, data-parallel, reward diagnostics), runtime/
# (LibTorch threads and allocator, files, artifact manifests).
add_library(${PROJECT_NAME}_core
  oril_learning/core/agents/agent_base.cpp
  oril_learning/core/agents/bc_agent.cpp
  oril_learning/core/agents/crr_agent.cpp
  oril_learning/core/agents/target_reward_cache.cpp
  oril_learning/core/agents/offline_evaluation.cpp
  oril_learning/core/agents/policy.cpp
  oril_learning/core/config/config.cpp
  oril_learning/core/config/resume_settings.cpp
  oril_learning/core/config/training_config.cpp
  oril_learning/core/data/dataset.cpp
  oril_learning/core/data/dataset_cache.cpp
  oril_learning/core/data/dataset_config.cpp
  oril_learning/core/data/observation_layout.cpp
  oril_learning/core/data/sharding.cpp
  oril_learning/core/data/step_alignment.cpp
  oril_learning/core/networks/augmentation.cpp
  oril_learning/core/networks/clipped_adam.cpp
  oril_learning/core/networks/losses.cpp
  oril_learning/core/networks/network_input.cpp
  oril_learning/core/networks/networks.cpp
  oril_learning/core/networks/reward_model.cpp
  oril_learning/core/runtime/artifact_manifest.cpp
  oril_learning/core/runtime/block_cache.cpp
  oril_learning/core/runtime/text_file.cpp
  oril_learning/core/runtime/torch_runtime.cpp
  oril_learning/core/training/distributed.cpp
  oril_learning/core/training/reward_diagnostics.cpp
  oril_learning/core/training/training_run.cpp
)
target_include_directories(${PROJECT_NAME}_core PUBLIC .)
# oril_msgs/robot_frames.h and oril_recorder/episode_labels.h's names only
# (header-only), and oril_episodes' atomic write (its ROS-free library): no
# ROS libraries.
target_include_directories(${PROJECT_NAME}_core SYSTEM PRIVATE
  ${oril_msgs_INCLUDE_DIRS} ${oril_recorder_INCLUDE_DIRS}
  ${oril_episodes_INCLUDE_DIRS})
set(oril_episodes_report_library ${oril_episodes_LIBRARIES})
list(FILTER oril_episodes_report_library INCLUDE REGEX "oril_episodes_report")
target_compile_options(${PROJECT_NAME}_core PRIVATE ${ORIL_WARNINGS})
# c10d's Gloo process group (in libtorch_cpu) compiles only with this set;
# one file uses it.
set_source_files_properties(oril_learning/core/training/distributed.cpp PROPERTIES
  COMPILE_DEFINITIONS USE_C10D_GLOO)
# The fused Adam loop vectorises only where sqrt need not set errno, and at
# -O3 (a build type's -O2 comes first on the command line).
set_source_files_properties(oril_learning/core/networks/clipped_adam.cpp PROPERTIES
  COMPILE_OPTIONS "-O3;-fno-math-errno")
target_link_libraries(${PROJECT_NAME}_core
  PUBLIC ${TORCH_LIBRARIES} ${CMAKE_DL_LIBS}
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json ${oril_episodes_report_library}
)

# ROS layer without roscpp: messages and bags -> dataset, annotated bags,
# the learner shared by the CLI and the node. No master needed.
add_library(${PROJECT_NAME}_ros
  oril_learning/ros/annotated_bag.cpp
  oril_learning/ros/bag_converter.cpp
  oril_learning/ros/bag_dataset.cpp
  oril_learning/ros/learner.cpp
  oril_learning/ros/msg_conversion.cpp
  oril_learning/ros/observation_streams.cpp
)
target_include_directories(${PROJECT_NAME}_ros SYSTEM PUBLIC
  ${catkin_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_compile_options(${PROJECT_NAME}_ros PRIVATE ${ORIL_WARNINGS})
target_link_libraries(${PROJECT_NAME}_ros PUBLIC ${PROJECT_NAME}_core
  ${catkin_LIBRARIES} ${OpenCV_LIBS} PRIVATE yaml-cpp)
add_dependencies(${PROJECT_NAME}_ros ${catkin_EXPORTED_TARGETS})

# `rosrun oril_learning train --config ...`: training without a master.
add_executable(train nodes/train_main.cpp)
target_compile_options(train PRIVATE ${ORIL_WARNINGS})
target_link_libraries(train ${PROJECT_NAME}_ros CLI11::CLI11)

# The learner node: the same run, with progress and metrics on topics.
add_executable(evaluate_offline nodes/evaluate_offline_main.cpp)
target_compile_options(evaluate_offline PRIVATE ${ORIL_WARNINGS})
target_link_libraries(evaluate_offline ${PROJECT_NAME}_ros CLI11::CLI11)

add_executable(learner_node nodes/learner_node.cpp)
target_compile_options(learner_node PRIVATE ${ORIL_WARNINGS})
target_link_libraries(learner_node ${PROJECT_NAME}_ros)

# Prints bag -> dataset conversion MB/s against rosbag::View iteration.
add_executable(bag_conversion_benchmark benchmark/bag_conversion_benchmark.cpp)
target_compile_options(bag_conversion_benchmark PRIVATE ${ORIL_WARNINGS})
target_link_libraries(bag_conversion_benchmark ${PROJECT_NAME}_ros CLI11::CLI11)

# Prints update steps/s, GFLOP/s and peak RSS of every agent, or (--config)
# the update-only rate beside the real training loop's (not a test).
add_executable(${PROJECT_NAME}_benchmark benchmark/learning_benchmark.cpp
  benchmark/synthetic_dataset.cpp benchmark/training_loop_mode.cpp)
target_compile_options(${PROJECT_NAME}_benchmark PRIVATE ${ORIL_WARNINGS})
target_link_libraries(${PROJECT_NAME}_benchmark
  ${PROJECT_NAME}_ros CLI11::CLI11
)

# Prints data-parallel cost: gradient bytes and all-reduce time per update,
# 1 rank vs 2 ranks over loopback (not a test).
add_executable(distributed_benchmark benchmark/distributed_benchmark.cpp
  benchmark/synthetic_dataset.cpp)
target_compile_options(distributed_benchmark PRIVATE ${ORIL_WARNINGS})
target_link_libraries(distributed_benchmark ${PROJECT_NAME}_core CLI11::CLI11)

# Policy node safety core (clip, per-step change, stale/disabled/NaN -> zero)
# and latency percentiles: ROS-free, no LibTorch.
add_library(${PROJECT_NAME}_safety
  oril_learning/safety/arm_guard.cpp
  oril_learning/safety/command_safety.cpp
  oril_learning/safety/jaco_driver_command.cpp
  oril_learning/safety/latency_stats.cpp
)
target_include_directories(${PROJECT_NAME}_safety PUBLIC .)
target_compile_options(${PROJECT_NAME}_safety PRIVATE ${ORIL_WARNINGS})

# The deployed loop without roscpp: live messages -> observation (as the bag
# converter builds it), the trigger, watchdog and safety (PolicyRunner).
add_library(${PROJECT_NAME}_deploy oril_learning/deploy/observation_assembler.cpp
  oril_learning/deploy/policy_runner.cpp)
target_compile_options(${PROJECT_NAME}_deploy PRIVATE ${ORIL_WARNINGS})
target_link_libraries(${PROJECT_NAME}_deploy PUBLIC ${PROJECT_NAME}_ros
  ${PROJECT_NAME}_safety)

# Node parameters both nodes read (lists of numbers); roscpp, no LibTorch.
add_library(${PROJECT_NAME}_ros_params oril_learning/ros/number_list_param.cpp)
target_include_directories(${PROJECT_NAME}_ros_params PUBLIC .)
target_include_directories(${PROJECT_NAME}_ros_params SYSTEM PUBLIC
  ${catkin_INCLUDE_DIRS})
target_compile_options(${PROJECT_NAME}_ros_params PRIVATE ${ORIL_WARNINGS})
target_link_libraries(${PROJECT_NAME}_ros_params PUBLIC ${catkin_LIBRARIES}
  yaml-cpp)

# `rosrun oril_learning policy_node _policy:=<artifact dir>`.
add_executable(policy_node nodes/policy_node.cpp)
target_compile_options(policy_node PRIVATE ${ORIL_WARNINGS})
target_link_libraries(policy_node ${PROJECT_NAME}_deploy ${PROJECT_NAME}_safety
  ${PROJECT_NAME}_ros_params yaml-cpp)

# `rosrun oril_learning jaco_driver_bridge`: policy commands -> kinova-ros.
# The finger action's client is the bridge's alone: built into it.
add_executable(jaco_driver_bridge nodes/jaco_driver_bridge.cpp
  oril_learning/ros/finger_action_client.cpp)
target_include_directories(jaco_driver_bridge SYSTEM PRIVATE
  ${catkin_INCLUDE_DIRS})
target_compile_options(jaco_driver_bridge PRIVATE ${ORIL_WARNINGS})
target_link_libraries(jaco_driver_bridge ${PROJECT_NAME}_safety
  ${PROJECT_NAME}_ros_params ${catkin_LIBRARIES})
add_dependencies(jaco_driver_bridge ${catkin_EXPORTED_TARGETS})
# With kinova_msgs installed (kinova-ros built in a workspace on
# CMAKE_PREFIX_PATH), the bridge checks its md5sums against the driver's and
# takes its definitions; without it (Debian has none), our constants.
find_path(KINOVA_MSGS_INCLUDE_DIR kinova_msgs/JointVelocity.h)
if(KINOVA_MSGS_INCLUDE_DIR)
  message(STATUS "jaco_driver_bridge: built against kinova_msgs in ${KINOVA_MSGS_INCLUDE_DIR}")
  target_compile_definitions(jaco_driver_bridge PRIVATE ORIL_HAVE_KINOVA_MSGS)
  target_include_directories(jaco_driver_bridge SYSTEM PRIVATE ${KINOVA_MSGS_INCLUDE_DIR})
  if(TARGET kinova_msgs_generate_messages_cpp)
    add_dependencies(jaco_driver_bridge kinova_msgs_generate_messages_cpp)
  endif()
endif()

# Prints inference latency p50/p99 (state, 64x64 pixels) and 20 Hz loop
# jitter (not a test).
add_executable(policy_latency_benchmark benchmark/policy_latency_benchmark.cpp)
target_compile_options(policy_latency_benchmark PRIVATE ${ORIL_WARNINGS})
target_link_libraries(policy_latency_benchmark ${PROJECT_NAME}_deploy
  ${PROJECT_NAME}_safety CLI11::CLI11)

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_ros ${PROJECT_NAME}_benchmark
    distributed_benchmark train evaluate_offline learner_node bag_conversion_benchmark ${PROJECT_NAME}_safety
    ${PROJECT_NAME}_deploy policy_node policy_latency_benchmark jaco_driver_bridge
    ${PROJECT_NAME}_ros_params
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
# `rosrun oril_learning plot_training <run dir>`: learning curves and
# learned rewards to PNG (matplotlib).
# `rosrun oril_learning eager_update_benchmark`: our ORIL_P update against
# the same update in eager PyTorch (python3-torch), one run.
# `rosrun oril_learning reward_by_source <run dir>`: the learned reward by
# episode source and outcome (a diagnostic of annotations/).
catkin_install_python(PROGRAMS scripts/plot_training
  scripts/eager_update_benchmark scripts/reward_by_source
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(DIRECTORY ${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}
  FILES_MATCHING PATTERN "*.h"
)
install(DIRECTORY config
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_core_test
    test/agent_test.cpp
    test/augmentation_test.cpp
    test/background_task_test.cpp
    test/block_cache_test.cpp
    test/clipped_adam_test.cpp
    test/config_test.cpp
    test/dataset_config_test.cpp
    test/dataset_test.cpp
    test/learning_test.cpp
    test/losses_test.cpp
    test/networks_test.cpp
    test/reward_diagnostics_test.cpp
    test/step_alignment_test.cpp
    test/target_reward_cache_test.cpp
    test/torch_runtime_test.cpp
  )
  target_compile_options(${PROJECT_NAME}_core_test PRIVATE ${ORIL_WARNINGS})
  target_compile_definitions(${PROJECT_NAME}_core_test PRIVATE
    ORIL_LEARNING_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${PROJECT_NAME}_core_test ${PROJECT_NAME}_core GTest::gtest_main
    yaml-cpp)

  # Data-parallel training: two ranks as threads over loopback (c10d Gloo).
  catkin_add_gtest(${PROJECT_NAME}_distributed_test test/distributed_test.cpp
    TIMEOUT 120)
  target_compile_options(${PROJECT_NAME}_distributed_test PRIVATE
    ${ORIL_WARNINGS})
  target_link_libraries(${PROJECT_NAME}_distributed_test ${PROJECT_NAME}_core
    GTest::gtest_main)

  # Bags written by the tests with the rosbag API; no master.
  catkin_add_gtest(${PROJECT_NAME}_ros_test
    test/bag_dataset_test.cpp
    test/msg_conversion_test.cpp
    test/real_jaco_bag_test.cpp
    test/training_run_test.cpp
  )
  # The shipped real-Jaco template lives in oril_bringup.
  target_compile_definitions(${PROJECT_NAME}_ros_test PRIVATE
    ORIL_BRINGUP_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../oril_bringup")
  target_compile_options(${PROJECT_NAME}_ros_test PRIVATE ${ORIL_WARNINGS})
  target_link_libraries(${PROJECT_NAME}_ros_test ${PROJECT_NAME}_ros
    ${PROJECT_NAME}_safety yaml-cpp
    GTest::gtest_main)

  # Policy node: safety math, live observation assembly and the deployed
  # loop's rules (no master).
  catkin_add_gtest(${PROJECT_NAME}_deploy_test
    test/arm_guard_test.cpp
    test/command_safety_test.cpp
    test/jaco_driver_command_test.cpp
    test/observation_assembler_test.cpp
    test/policy_runner_test.cpp
  )
  target_compile_options(${PROJECT_NAME}_deploy_test PRIVATE ${ORIL_WARNINGS})
  target_link_libraries(${PROJECT_NAME}_deploy_test ${PROJECT_NAME}_deploy
    ${PROJECT_NAME}_safety GTest::gtest_main)

  # Policy node on the live simulator (oril_sim_bridge, a test_depend): the
  # fixture trains a tiny policy with `train`, then runs the node binary.
  find_package(rostest REQUIRED)
  add_rostest_gtest(${PROJECT_NAME}_policy_node_rostest
    test/policy_node_lockstep.test test/policy_node_rostest.cpp)
  target_include_directories(${PROJECT_NAME}_policy_node_rostest SYSTEM PRIVATE
    ${catkin_INCLUDE_DIRS})
  target_compile_options(${PROJECT_NAME}_policy_node_rostest PRIVATE ${ORIL_WARNINGS})
  target_compile_definitions(${PROJECT_NAME}_policy_node_rostest PRIVATE
    ORIL_TRAIN_PATH="$<TARGET_FILE:train>"
    ORIL_POLICY_NODE_PATH="$<TARGET_FILE:policy_node>")
  target_link_libraries(${PROJECT_NAME}_policy_node_rostest ${catkin_LIBRARIES})
  add_dependencies(${PROJECT_NAME}_policy_node_rostest train policy_node
    ${catkin_EXPORTED_TARGETS})
  add_rostest(test/policy_node_realtime.test
    DEPENDENCIES ${PROJECT_NAME}_policy_node_rostest)

  # A stand-in for the kinova-ros driver (topics, services, finger action),
  # in the tests' processes and as a node for rostests with stock tools.
  add_library(${PROJECT_NAME}_kinova_stand_in STATIC test/kinova_stand_in.cpp)
  target_include_directories(${PROJECT_NAME}_kinova_stand_in PUBLIC test .)
  target_include_directories(${PROJECT_NAME}_kinova_stand_in SYSTEM PUBLIC
    ${catkin_INCLUDE_DIRS})
  target_compile_options(${PROJECT_NAME}_kinova_stand_in PRIVATE ${ORIL_WARNINGS})
  target_link_libraries(${PROJECT_NAME}_kinova_stand_in PUBLIC ${catkin_LIBRARIES})
  add_dependencies(${PROJECT_NAME}_kinova_stand_in ${catkin_EXPORTED_TARGETS})
  add_executable(${PROJECT_NAME}_kinova_stand_in_node test/kinova_stand_in_node.cpp)
  set_target_properties(${PROJECT_NAME}_kinova_stand_in_node PROPERTIES
    OUTPUT_NAME ${PROJECT_NAME}_kinova_stand_in)
  target_compile_options(${PROJECT_NAME}_kinova_stand_in_node PRIVATE ${ORIL_WARNINGS})
  target_link_libraries(${PROJECT_NAME}_kinova_stand_in_node
    ${PROJECT_NAME}_kinova_stand_in)

  # The Jaco driver bridge against the stand-in driver.
  add_rostest_gtest(${PROJECT_NAME}_jaco_driver_rostest
    test/jaco_driver_bridge.test test/jaco_driver_bridge_rostest.cpp)
  target_include_directories(${PROJECT_NAME}_jaco_driver_rostest SYSTEM
    PRIVATE ${catkin_INCLUDE_DIRS})
  target_compile_options(${PROJECT_NAME}_jaco_driver_rostest PRIVATE
    ${ORIL_WARNINGS})
  target_compile_definitions(${PROJECT_NAME}_jaco_driver_rostest PRIVATE
    ORIL_JACO_BRIDGE_PATH="$<TARGET_FILE:jaco_driver_bridge>")
  target_link_libraries(${PROJECT_NAME}_jaco_driver_rostest
    ${PROJECT_NAME}_kinova_stand_in ${catkin_LIBRARIES})
  add_dependencies(${PROJECT_NAME}_jaco_driver_rostest jaco_driver_bridge
    ${catkin_EXPORTED_TARGETS})

  # The rollout runner on the arm (oril_recorder's episode_operator) with
  # the bridge against the stand-in driver.
  add_rostest_gtest(${PROJECT_NAME}_rollout_runner_rostest
    test/rollout_runner.test test/rollout_runner_rostest.cpp)
  target_include_directories(${PROJECT_NAME}_rollout_runner_rostest SYSTEM
    PRIVATE ${catkin_INCLUDE_DIRS})
  target_compile_options(${PROJECT_NAME}_rollout_runner_rostest PRIVATE
    ${ORIL_WARNINGS})
  target_link_libraries(${PROJECT_NAME}_rollout_runner_rostest
    ${PROJECT_NAME}_kinova_stand_in ${catkin_LIBRARIES})
  add_dependencies(${PROJECT_NAME}_rollout_runner_rostest jaco_driver_bridge
    episode_operator ${catkin_EXPORTED_TARGETS})

  # The stop switch and diagnostics from a terminal (rosservice, rostopic,
  # rosbag) against the bridge.
  add_rostest(test/stock_tools.test DEPENDENCIES jaco_driver_bridge
    ${PROJECT_NAME}_kinova_stand_in_node)
  add_rostest(test/reward_by_source.test)

  # Resume through `train` (SIGINT, then the same command) and learner_node.
  add_rostest_gtest(${PROJECT_NAME}_train_resume_rostest
    test/train_resume.test test/train_resume_rostest.cpp)
  target_include_directories(${PROJECT_NAME}_train_resume_rostest SYSTEM
    PRIVATE ${catkin_INCLUDE_DIRS})
  target_compile_options(${PROJECT_NAME}_train_resume_rostest PRIVATE
    ${ORIL_WARNINGS})
  target_compile_definitions(${PROJECT_NAME}_train_resume_rostest PRIVATE
    ORIL_TRAIN_PATH="$<TARGET_FILE:train>"
    ORIL_LEARNER_NODE_PATH="$<TARGET_FILE:learner_node>"
    # oril_bringup owns the launch file (and depends on this package).
    ORIL_TRAIN_LAUNCH="${CMAKE_CURRENT_SOURCE_DIR}/../oril_bringup/launch/train.launch")
  target_link_libraries(${PROJECT_NAME}_train_resume_rostest ${PROJECT_NAME}_ros
    ${catkin_LIBRARIES})
  add_dependencies(${PROJECT_NAME}_train_resume_rostest train learner_node
    ${catkin_EXPORTED_TARGETS})
endif()
