cmake_minimum_required(VERSION 3.16)
project(pmfbc_motion CXX)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES pmfbc_core pmfbc_config
)

set(PMFBC_ROOT ${PROJECT_SOURCE_DIR})
set(PMFBC_BUILD_TESTS ${CATKIN_ENABLE_TESTING})
function(pmfbc_add_unit_test name)
  catkin_add_gtest(${name} ${ARGN})
  if(NOT TARGET ${name})
    message(FATAL_ERROR "gtest not found: cannot build the unit test ${name}")
  endif()
  target_link_libraries(${name} GTest::gtest_main)
endfunction()
include(cmake/pmfbc_core.cmake)

install(TARGETS pmfbc_config pmfbc_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS pmfbc_design RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
