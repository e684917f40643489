cmake_minimum_required(VERSION 3.10)
project(oril_recorder)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS oril_msgs rosbag_storage)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS oril_msgs rosbag_storage
)

# Warnings are errors in our own targets only.
set(ORIL_WARNINGS -Wall -Wextra -Werror)

# ROS-free recorder core.
add_library(${PROJECT_NAME}_core
  src/episode_files.cpp
)
target_include_directories(${PROJECT_NAME}_core PUBLIC include)
target_compile_options(${PROJECT_NAME}_core PRIVATE ${ORIL_WARNINGS})

install(TARGETS ${PROJECT_NAME}_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
)
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_core_test test/episode_files_test.cpp)
  target_include_directories(${PROJECT_NAME}_core_test SYSTEM PRIVATE
    ${catkin_INCLUDE_DIRS})
  target_compile_options(${PROJECT_NAME}_core_test PRIVATE ${ORIL_WARNINGS})
  target_link_libraries(${PROJECT_NAME}_core_test ${PROJECT_NAME}_core GTest::gtest_main
    ${catkin_LIBRARIES})
  add_dependencies(${PROJECT_NAME}_core_test oril_msgs_generate_messages_cpp)
endif()
