cmake_minimum_required(VERSION 3.10)
project(oril_sim_bridge)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS
  geometry_msgs
  oril_msgs
  oril_episodes
  rosgraph_msgs
  roscpp
  sensor_msgs
  tf2_ros
)
# mujoco finds OpenGL; use the GLVND libraries (EGL for headless rendering).
set(OpenGL_GL_PREFERENCE GLVND)
find_package(mujoco REQUIRED)
find_package(nlohmann_json REQUIRED)
# jpeg / png for camera/image_raw/compressed.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)
find_package(OpenGL REQUIRED COMPONENTS EGL)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_render ${PROJECT_NAME}_msgs
  CATKIN_DEPENDS geometry_msgs oril_episodes oril_msgs rosgraph_msgs roscpp sensor_msgs
    tf2_ros
)

# Warnings are errors in our own targets only.
set(ORIL_WARNINGS -Wall -Wextra -Werror)

# ROS-free simulation core: model, tasks, rewards, scripted agents.
add_library(${PROJECT_NAME}_core
  src/scripted_agents.cpp
  src/arm_urdf.cpp
  src/command.cpp
  src/episode_plan.cpp
  src/kinematics.cpp
  src/mujoco_model.cpp
  src/scene.cpp
  src/simulator.cpp
)
target_include_directories(${PROJECT_NAME}_core PUBLIC include)
# oril_msgs/robot_frames.h only (header-only, no ROS libraries).
target_include_directories(${PROJECT_NAME}_core SYSTEM PRIVATE
  ${oril_msgs_INCLUDE_DIRS})
target_compile_options(${PROJECT_NAME}_core PRIVATE ${ORIL_WARNINGS})
target_link_libraries(${PROJECT_NAME}_core PUBLIC mujoco::mujoco
  PRIVATE nlohmann_json::nlohmann_json)

# ROS-free EGL offscreen renderer.
add_library(${PROJECT_NAME}_render src/renderer.cpp)
target_include_directories(${PROJECT_NAME}_render PUBLIC include)
target_compile_options(${PROJECT_NAME}_render PRIVATE ${ORIL_WARNINGS})
target_link_libraries(${PROJECT_NAME}_render PUBLIC mujoco::mujoco OpenGL::EGL)

# Simulator state <-> ROS messages (no roscpp node): the bridge's topics,
# also built in-process by oril_study's evaluator.
add_library(${PROJECT_NAME}_msgs src/msg_conversion.cpp)
target_include_directories(${PROJECT_NAME}_msgs PUBLIC include)
target_include_directories(${PROJECT_NAME}_msgs SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_compile_options(${PROJECT_NAME}_msgs PRIVATE ${ORIL_WARNINGS})
target_include_directories(${PROJECT_NAME}_msgs SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_msgs PUBLIC ${PROJECT_NAME}_core ${catkin_LIBRARIES}
  PRIVATE ${OpenCV_LIBS})
add_dependencies(${PROJECT_NAME}_msgs ${catkin_EXPORTED_TARGETS})

# Thin ROS nodes.
set(node_targets sim_bridge_node episode_runner_node scripted_agent_node)
add_executable(sim_bridge_node src/sim_bridge_node.cpp)
target_link_libraries(sim_bridge_node ${PROJECT_NAME}_msgs ${PROJECT_NAME}_render
  ${catkin_LIBRARIES})
add_executable(episode_runner_node src/episode_runner_node.cpp
  src/episode_runner.cpp)
target_link_libraries(episode_runner_node ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_executable(scripted_agent_node src/scripted_agent_node.cpp)
target_link_libraries(scripted_agent_node ${PROJECT_NAME}_msgs ${catkin_LIBRARIES})
# robot_description of the simulated arm (prints the URDF).
add_executable(arm_urdf src/arm_urdf_main.cpp)
target_link_libraries(arm_urdf ${PROJECT_NAME}_core)
target_compile_options(arm_urdf PRIVATE ${ORIL_WARNINGS})
# Benchmark (prints figures; not a test).
add_executable(sim_benchmark src/sim_benchmark.cpp)
target_link_libraries(sim_benchmark ${PROJECT_NAME}_core ${PROJECT_NAME}_render)
foreach(target ${node_targets} sim_benchmark)
  target_include_directories(${target} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_compile_options(${target} PRIVATE ${ORIL_WARNINGS})
  add_dependencies(${target} ${catkin_EXPORTED_TARGETS})
endforeach()

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_render ${PROJECT_NAME}_msgs
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
)
install(TARGETS ${node_targets} sim_benchmark arm_urdf
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}
)
install(DIRECTORY launch config
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  catkin_add_gtest(${PROJECT_NAME}_core_test
    test/mujoco_model_test.cpp
    test/simulator_test.cpp
    test/scripted_agents_test.cpp
    test/msg_conversion_test.cpp
    test/episode_runner_options_test.cpp
    test/scene_camera_test.cpp
    src/msg_conversion.cpp
    src/episode_runner.cpp
  )
  target_include_directories(${PROJECT_NAME}_core_test SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_compile_options(${PROJECT_NAME}_core_test PRIVATE ${ORIL_WARNINGS})
  target_include_directories(${PROJECT_NAME}_core_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_core_test ${PROJECT_NAME}_core
    ${catkin_LIBRARIES} ${OpenCV_LIBS} GTest::gtest_main)
  add_dependencies(${PROJECT_NAME}_core_test ${catkin_EXPORTED_TARGETS})

  # The URDF against the compiled MJCF (urdfdom parses it as rviz does).
  # (Debian's liburdfdom-dev; its CMake config names no rosdep key.)
  find_library(URDFDOM_MODEL_LIBRARY urdfdom_model REQUIRED)
  catkin_add_gtest(${PROJECT_NAME}_urdf_test test/arm_urdf_test.cpp)
  target_compile_options(${PROJECT_NAME}_urdf_test PRIVATE ${ORIL_WARNINGS})
  target_link_libraries(${PROJECT_NAME}_urdf_test ${PROJECT_NAME}_core
    ${URDFDOM_MODEL_LIBRARY} GTest::gtest_main)


  catkin_add_gtest(${PROJECT_NAME}_render_test test/renderer_test.cpp)
  target_compile_options(${PROJECT_NAME}_render_test PRIVATE ${ORIL_WARNINGS})
  target_link_libraries(${PROJECT_NAME}_render_test ${PROJECT_NAME}_core
    ${PROJECT_NAME}_render GTest::gtest_main)

  # rostests: real-time mode, a lockstep episode, the reset service
  # and bad commands.
  add_rostest(test/realtime_mode.test)
  add_rostest_gtest(${PROJECT_NAME}_lockstep_test test/lockstep.test
    test/lockstep_test.cpp)
  target_include_directories(${PROJECT_NAME}_lockstep_test SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_compile_options(${PROJECT_NAME}_lockstep_test PRIVATE ${ORIL_WARNINGS})
  target_link_libraries(${PROJECT_NAME}_lockstep_test ${catkin_LIBRARIES})
  add_dependencies(${PROJECT_NAME}_lockstep_test ${catkin_EXPORTED_TARGETS})
  add_dependencies(tests ${node_targets})
  add_rostest(test/runner.test)
  add_rostest(test/runner_waits.test)
  add_rostest(test/runner_acks.test)
  add_rostest(test/arm_tf.test DEPENDENCIES arm_urdf)
endif()
