cmake_minimum_required(VERSION 3.10)
project(oril_episodes)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS oril_msgs roscpp)
find_package(nlohmann_json REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_report ${PROJECT_NAME}_listeners
  CATKIN_DEPENDS oril_msgs roscpp
)

# Warnings are errors in our own targets only.
set(ORIL_WARNINGS -Wall -Wextra -Werror)

# ROS-free: the evaluation report (episodes.csv, summary.json) and the
# atomic file write it and the recorder's summaries and labels use.
add_library(${PROJECT_NAME}_report src/atomic_file.cpp
  src/evaluation_report.cpp)
target_include_directories(${PROJECT_NAME}_report PUBLIC include)
target_compile_options(${PROJECT_NAME}_report PRIVATE ${ORIL_WARNINGS})
target_link_libraries(${PROJECT_NAME}_report PRIVATE
  nlohmann_json::nlohmann_json)

# roscpp: who listens before a START (master + bus info) and the recorder's
# acknowledgements after an END.
add_library(${PROJECT_NAME}_listeners src/listener_wait.cpp
  src/recorder_acks.cpp)
target_include_directories(${PROJECT_NAME}_listeners PUBLIC include)
target_include_directories(${PROJECT_NAME}_listeners SYSTEM PRIVATE
  ${catkin_INCLUDE_DIRS})
target_compile_options(${PROJECT_NAME}_listeners PRIVATE ${ORIL_WARNINGS})
target_link_libraries(${PROJECT_NAME}_listeners ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_listeners ${catkin_EXPORTED_TARGETS})

install(TARGETS ${PROJECT_NAME}_report ${PROJECT_NAME}_listeners
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
)
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_report_test test/evaluation_report_test.cpp)
  target_compile_options(${PROJECT_NAME}_report_test PRIVATE ${ORIL_WARNINGS})
  target_link_libraries(${PROJECT_NAME}_report_test ${PROJECT_NAME}_report
    nlohmann_json::nlohmann_json GTest::gtest_main)
endif()
