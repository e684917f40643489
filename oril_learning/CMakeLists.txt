cmake_minimum_required(VERSION 3.10)
project(oril_learning)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS
  geometry_msgs oril_msgs rosbag_storage roscpp sensor_msgs std_msgs tf2 tf2_msgs)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(Torch REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_ros
  CATKIN_DEPENDS geometry_msgs oril_msgs rosbag_storage roscpp sensor_msgs std_msgs tf2
    tf2_msgs
)

# Warnings are errors in our own targets only.
set(ORIL_WARNINGS -Wall -Wextra -Werror)

# ROS-free learning core.
add_library(${PROJECT_NAME}_core
  src/agent_base.cpp
  src/augmentation.cpp
  src/bc_agent.cpp
  src/config.cpp
  src/crr_agent.cpp
  src/dataset.cpp
  src/dataset_cache.cpp
  src/dataset_config.cpp
  src/losses.cpp
  src/networks.cpp
  src/policy.cpp
  src/reward_model.cpp
  src/step_alignment.cpp
  src/torch_runtime.cpp
  src/training_config.cpp
  src/training_run.cpp
)
target_include_directories(${PROJECT_NAME}_core PUBLIC include)
target_compile_options(${PROJECT_NAME}_core PRIVATE ${ORIL_WARNINGS})
target_link_libraries(${PROJECT_NAME}_core
  PUBLIC ${TORCH_LIBRARIES} ${CMAKE_DL_LIBS}
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json
)

# ROS layer without roscpp: messages and bags -> dataset, annotated bags,
# the learner shared by the CLI and the node. No master needed.
add_library(${PROJECT_NAME}_ros
  src/annotated_bag.cpp
  src/bag_converter.cpp
  src/bag_dataset.cpp
  src/learner.cpp
  src/msg_conversion.cpp
)
target_include_directories(${PROJECT_NAME}_ros SYSTEM PUBLIC
  ${catkin_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_compile_options(${PROJECT_NAME}_ros PRIVATE ${ORIL_WARNINGS})
target_link_libraries(${PROJECT_NAME}_ros PUBLIC ${PROJECT_NAME}_core
  ${catkin_LIBRARIES} ${OpenCV_LIBS})
add_dependencies(${PROJECT_NAME}_ros ${catkin_EXPORTED_TARGETS})

# `rosrun oril_learning train --config ...`: training without a master.
add_executable(train nodes/train_main.cpp)
target_compile_options(train PRIVATE ${ORIL_WARNINGS})
target_link_libraries(train ${PROJECT_NAME}_ros CLI11::CLI11)

# The learner node: the same run, with progress and metrics on topics.
add_executable(learner_node nodes/learner_node.cpp)
target_compile_options(learner_node PRIVATE ${ORIL_WARNINGS})
target_link_libraries(learner_node ${PROJECT_NAME}_ros)

# Prints bag -> dataset conversion MB/s against rosbag::View iteration.
add_executable(bag_conversion_benchmark benchmark/bag_conversion_benchmark.cpp)
target_compile_options(bag_conversion_benchmark PRIVATE ${ORIL_WARNINGS})
target_link_libraries(bag_conversion_benchmark ${PROJECT_NAME}_ros CLI11::CLI11)

# Prints update steps/s, GFLOP/s and peak RSS of every agent (not a test).
add_executable(${PROJECT_NAME}_benchmark src/learning_benchmark.cpp)
target_compile_options(${PROJECT_NAME}_benchmark PRIVATE ${ORIL_WARNINGS})
target_link_libraries(${PROJECT_NAME}_benchmark
  ${PROJECT_NAME}_core CLI11::CLI11
)

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_ros ${PROJECT_NAME}_benchmark
    train learner_node bag_conversion_benchmark
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}
)
install(DIRECTORY config
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_core_test
    test/agent_test.cpp
    test/config_test.cpp
    test/dataset_config_test.cpp
    test/dataset_test.cpp
    test/learning_test.cpp
    test/losses_test.cpp
    test/networks_test.cpp
    test/step_alignment_test.cpp
    test/torch_runtime_test.cpp
  )
  target_compile_options(${PROJECT_NAME}_core_test PRIVATE ${ORIL_WARNINGS})
  target_compile_definitions(${PROJECT_NAME}_core_test PRIVATE
    ORIL_LEARNING_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${PROJECT_NAME}_core_test ${PROJECT_NAME}_core GTest::gtest_main)

  # Bags written by the tests with the rosbag API; no master.
  catkin_add_gtest(${PROJECT_NAME}_ros_test
    test/bag_dataset_test.cpp
    test/msg_conversion_test.cpp
    test/training_run_test.cpp
  )
  target_compile_options(${PROJECT_NAME}_ros_test PRIVATE ${ORIL_WARNINGS})
  target_link_libraries(${PROJECT_NAME}_ros_test ${PROJECT_NAME}_ros GTest::gtest_main)
endif()
