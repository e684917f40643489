cmake_minimum_required(VERSION 3.10)
project(oril_study)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS
  geometry_msgs oril_episodes oril_learning oril_sim_bridge sensor_msgs
  tf2_msgs)
find_package(Torch REQUIRED)
set(OpenGL_GL_PREFERENCE GLVND)
find_package(mujoco REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS EGL)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)

# The Python package oril_study (src/oril_study, setup.py): the study behind
# run_study and its report modules. Must come before catkin_package().
catkin_python_setup()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_sim_evaluation
  CATKIN_DEPENDS geometry_msgs oril_episodes oril_learning oril_sim_bridge
    sensor_msgs tf2_msgs
)

# Warnings are errors in our own targets only.
set(ORIL_WARNINGS -Wall -Wextra -Werror)

# Policy artifact in the simulator, in-process (no roscpp, no master).
add_library(${PROJECT_NAME}_sim_evaluation src/sim_evaluation.cpp)
target_include_directories(${PROJECT_NAME}_sim_evaluation PUBLIC include)
target_include_directories(${PROJECT_NAME}_sim_evaluation SYSTEM PUBLIC
  ${catkin_INCLUDE_DIRS} ${TORCH_INCLUDE_DIRS})
target_compile_options(${PROJECT_NAME}_sim_evaluation PRIVATE ${ORIL_WARNINGS})
target_link_libraries(${PROJECT_NAME}_sim_evaluation PUBLIC ${catkin_LIBRARIES}
  ${TORCH_LIBRARIES} mujoco::mujoco OpenGL::EGL yaml-cpp)
add_dependencies(${PROJECT_NAME}_sim_evaluation ${catkin_EXPORTED_TARGETS})

add_executable(evaluate_in_sim src/evaluate_in_sim.cpp)
target_compile_options(evaluate_in_sim PRIVATE ${ORIL_WARNINGS})
target_link_libraries(evaluate_in_sim ${PROJECT_NAME}_sim_evaluation CLI11::CLI11)

# flywheel_report: oril_bringup's flywheel runs across seeds.
catkin_install_python(PROGRAMS scripts/run_study scripts/flywheel_report
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# The claims check of a results folder re-evaluated from its runs.csv
# (`python3 study_report.py <results> --config <study.yaml>`).
install(FILES scripts/study_report.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS ${PROJECT_NAME}_sim_evaluation
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS evaluate_in_sim
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # The scripted reference, with and without the deployed safety filter.
  catkin_add_gtest(${PROJECT_NAME}_scripted_evaluation_test
    test/scripted_evaluation_test.cpp)
  target_compile_options(${PROJECT_NAME}_scripted_evaluation_test PRIVATE
    ${ORIL_WARNINGS})
  target_link_libraries(${PROJECT_NAME}_scripted_evaluation_test
    ${PROJECT_NAME}_sim_evaluation GTest::gtest_main)
  target_compile_definitions(${PROJECT_NAME}_scripted_evaluation_test PRIVATE
    ORIL_DEPLOY_YAML="${CMAKE_CURRENT_SOURCE_DIR}/../oril_bringup/config/deploy.yaml")
  # Actions inferred from joint positions against the simulator's commands.
  catkin_add_gtest(${PROJECT_NAME}_inferred_actions_test
    test/inferred_actions_test.cpp)
  target_compile_options(${PROJECT_NAME}_inferred_actions_test PRIVATE
    ${ORIL_WARNINGS})
  target_link_libraries(${PROJECT_NAME}_inferred_actions_test
    ${PROJECT_NAME}_sim_evaluation GTest::gtest_main)
  # evaluate_in_sim gives evaluate.launch's returns, episode by episode.
  add_rostest(test/evaluation_matches_ros.test)
  # Tables and the claims check from synthetic run records.
  add_rostest(test/study_report.test)
  # Policies trained from ROS-recorded bags do the task in closed loop.
  add_rostest(test/closed_loop_learning.test)
  # About 6 minutes idle, more beside other work: a limit of its own above
  # the suite's default (scripts/run_tests.py kills a test at its limit).
  set_tests_properties(_ctest_oril_study_rostest_test_closed_loop_learning.test
    PROPERTIES TIMEOUT 1800)
  # BC_pos from camera + joints against the image blanked: about 5 minutes
  # idle (the camera agent's 1500 updates).
  add_rostest(test/camera_learning.test)
  set_tests_properties(_ctest_oril_study_rostest_test_camera_learning.test
    PROPERTIES TIMEOUT 1500)
endif()
