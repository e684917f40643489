cmake_minimum_required(VERSION 3.10)
project(oril_sim_bridge)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED)
# mujoco finds OpenGL; use the GLVND libraries (EGL for headless rendering).
set(OpenGL_GL_PREFERENCE GLVND)
find_package(mujoco REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
)

# Warnings are errors in our own targets only.
set(ORIL_WARNINGS -Wall -Wextra -Werror)

# ROS-free simulation core.
add_library(${PROJECT_NAME}_core
  src/mujoco_model.cpp
)
target_include_directories(${PROJECT_NAME}_core PUBLIC include)
target_compile_options(${PROJECT_NAME}_core PRIVATE ${ORIL_WARNINGS})
target_link_libraries(${PROJECT_NAME}_core PUBLIC mujoco::mujoco)

install(TARGETS ${PROJECT_NAME}_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
)
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_core_test test/mujoco_model_test.cpp)
  target_compile_options(${PROJECT_NAME}_core_test PRIVATE ${ORIL_WARNINGS})
  target_link_libraries(${PROJECT_NAME}_core_test ${PROJECT_NAME}_core GTest::gtest_main)
endif()
