cmake_minimum_required(VERSION 3.16)
project(pmfbc_motion CXX)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS
  diagnostic_msgs
  diagnostic_updater
  dynamic_reconfigure
  geometry_msgs
  message_generation
  nav_msgs
  nodelet
  pluginlib
  roscpp
  rosgraph_msgs
  sensor_msgs
  std_msgs
  std_srvs
  tf2_ros
  visualization_msgs
)

add_message_files(FILES
  AxisCoefficients.msg
  AxisCommand.msg
  AxisControl.msg
  AxisFeedback.msg
  AxisReference.msg
  BridgeStatus.msg
  CellDesignCoefficients.msg
  ContourError.msg
  ContourReport.msg
  DdobState.msg
  DesignAck.msg
  PartProgramEvent.msg
  PathSegment.msg
  PmfbcState.msg
  ProgramProgress.msg
  ProgrammedPath.msg
  TrajectoryEvent.msg
  ZpetcState.msg
)
add_service_files(FILES ApplyModels.srv Excite.srv Identify.srv ReserveSwitch.srv RunContour.srv
  SelectCase.srv)
generate_messages(DEPENDENCIES geometry_msgs std_msgs)
generate_dynamic_reconfigure_options(cfg/CellDesigner.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES pmfbc_config pmfbc_core pmfbc_hal pmfbc_program
  CATKIN_DEPENDS diagnostic_msgs diagnostic_updater dynamic_reconfigure geometry_msgs message_runtime
                 nav_msgs nodelet pluginlib roscpp rosgraph_msgs sensor_msgs std_msgs std_srvs tf2_ros
                 visualization_msgs
)

# The ROS-free core (std + Eigen) and the config library, shared with the plain CMake build.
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

# The HAL backend's endpoint (Linux shared memory, no ROS): the drive bridge's hal backend.
add_library(pmfbc_hal src/hal/hal_drive.cpp)
target_link_libraries(pmfbc_hal PUBLIC pmfbc_core)
target_compile_options(pmfbc_hal PRIVATE ${PMFBC_WARNINGS})
set_target_properties(pmfbc_hal PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The thin ROS layer: one ROS-facing class per block, shared by nodelets and nodes.
add_library(${PROJECT_NAME}_ros
  src/ros/axis_block_ros.cpp
  src/ros/axis_chain_ros.cpp
  src/ros/block_states.cpp
  src/ros/cell_designer_ros.cpp
  src/ros/contour_monitor_ros.cpp
  src/ros/ddob_ros.cpp
  src/ros/design_conversion.cpp
  src/ros/drive_bridge_ros.cpp
  src/ros/identifier_ros.cpp
  src/ros/intra_topic.cpp
  src/ros/path_conversion.cpp
  src/ros/pmfbc_ros.cpp
  src/ros/stop_signals.cpp
  src/ros/trajectory_generator_ros.cpp
  src/ros/zpetc_ros.cpp
)
target_include_directories(${PROJECT_NAME}_ros SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_ros PUBLIC pmfbc_config pmfbc_hal pmfbc_program
  ${catkin_LIBRARIES})
# The trajectory generator runs part programs through this helper (~interpreter).
target_compile_definitions(${PROJECT_NAME}_ros PRIVATE PMFBC_RS274="$<TARGET_FILE:pmfbc_rs274>")
add_dependencies(${PROJECT_NAME}_ros pmfbc_rs274)
target_compile_options(${PROJECT_NAME}_ros PRIVATE ${PMFBC_WARNINGS})
pmfbc_bind_locally(${PROJECT_NAME}_ros)
add_dependencies(${PROJECT_NAME}_ros ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)

add_library(${PROJECT_NAME}_nodelets src/nodelets/axis_block_nodelets.cpp
  src/nodelets/contour_monitor_nodelet.cpp src/nodelets/drive_bridge_nodelet.cpp src/nodelets/identifier_nodelet.cpp
  src/nodelets/trajectory_generator_nodelet.cpp)
target_include_directories(${PROJECT_NAME}_nodelets SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_nodelets PRIVATE ${PROJECT_NAME}_ros)
target_compile_options(${PROJECT_NAME}_nodelets PRIVATE ${PMFBC_WARNINGS})

add_executable(cell_designer src/nodes/cell_designer_node.cpp)
target_include_directories(cell_designer SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(cell_designer PRIVATE ${PROJECT_NAME}_ros)
target_compile_options(cell_designer PRIVATE ${PMFBC_WARNINGS})

add_executable(cell_run src/nodes/cell_run_node.cpp)
target_include_directories(cell_run SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(cell_run PRIVATE ${catkin_LIBRARIES})
target_compile_options(cell_run PRIVATE ${PMFBC_WARNINGS})
add_dependencies(cell_run ${PROJECT_NAME}_generate_messages_cpp)

add_executable(drive_bridge src/nodes/drive_bridge_node.cpp)
target_include_directories(drive_bridge SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(drive_bridge PRIVATE ${PROJECT_NAME}_ros)
target_compile_options(drive_bridge PRIVATE ${PMFBC_WARNINGS})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # A rostest whose test node is a gtest: target, launch file, source, then the libraries.
  function(pmfbc_add_rostest_gtest target launch source)
    add_rostest_gtest(${target} ${launch} ${source})
    target_include_directories(${target} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
    target_link_libraries(${target} ${ARGN} GTest::gtest)
    target_compile_options(${target} PRIVATE ${PMFBC_WARNINGS})
    target_compile_definitions(${target} PRIVATE PMFBC_SOURCE_DIR="${PMFBC_ROOT}")
    add_dependencies(${target} ${PROJECT_NAME}_generate_messages_cpp)
  endfunction()
  pmfbc_add_rostest_gtest(test_intra_topic test/rostest/intra_topic.test
    test/rostest/test_intra_topic.cpp ${PROJECT_NAME}_ros)
  pmfbc_add_rostest_gtest(test_node_params test/rostest/node_params.test
    test/rostest/test_node_params.cpp ${catkin_LIBRARIES})
  pmfbc_add_rostest_gtest(test_closed_loop_lockstep test/rostest/closed_loop_lockstep.test
    test/rostest/test_closed_loop_lockstep.cpp ${PROJECT_NAME}_ros)
  foreach(args "fused:=true" "dispatch:=manager" "fused:=true dispatch:=manager")
    separate_arguments(args)
    add_rostest(test/rostest/closed_loop_lockstep.test ARGS ${args}
      DEPENDENCIES test_closed_loop_lockstep)
  endforeach()
  pmfbc_add_rostest_gtest(test_trajectory_generator test/rostest/trajectory_generator.test
    test/rostest/test_trajectory_generator.cpp ${PROJECT_NAME}_ros)
  # The test plans a program whole through the same interpreter, to compare.
  target_compile_definitions(test_trajectory_generator PRIVATE
    PMFBC_RS274="$<TARGET_FILE:pmfbc_rs274>")
  pmfbc_add_rostest_gtest(test_monitor test/rostest/monitor.test test/rostest/test_monitor.cpp
    ${PROJECT_NAME}_ros)
  pmfbc_add_rostest_gtest(test_identify_cell test/rostest/identify.test
    test/rostest/test_identify_cell.cpp ${PROJECT_NAME}_ros)
  pmfbc_add_rostest_gtest(test_hal_cell test/rostest/hal.test test/rostest/test_hal_cell.cpp
    ${PROJECT_NAME}_ros)
  pmfbc_add_rostest_gtest(test_cell test/rostest/cell.test test/rostest/test_cell.cpp
    ${catkin_LIBRARIES})
  add_rostest(test/rostest/cell.test ARGS fused:=true DEPENDENCIES test_cell)
  pmfbc_add_rostest_gtest(test_cell_faults test/rostest/cell_faults.test
    test/rostest/test_cell_faults.cpp ${catkin_LIBRARIES})
  add_rostest(test/rostest/cell_faults.test ARGS fused:=true DEPENDENCIES test_cell_faults)
  pmfbc_add_rostest_gtest(test_cell_stops test/rostest/cell_stops.test
    test/rostest/test_cell_stops.cpp ${catkin_LIBRARIES})
  pmfbc_add_rostest_gtest(test_two_cells test/rostest/two_cells.test
    test/rostest/test_two_cells.cpp ${catkin_LIBRARIES})
  pmfbc_add_rostest_gtest(test_three_axis test/rostest/three_axis.test
    test/rostest/test_three_axis.cpp ${catkin_LIBRARIES})

  # The ROS layer's threading pieces, on roscpp's callback interfaces, and its message pool.
  foreach(name test_serial_inline_queue test_deferred_wakes test_message_pool
      test_network_exposure)
    catkin_add_gtest(${name} test/unit/${name}.cpp)
    target_include_directories(${name} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
    target_link_libraries(${name} ${catkin_LIBRARIES} GTest::gtest_main)
    target_compile_options(${name} PRIVATE ${PMFBC_WARNINGS})
  endforeach()

  add_executable(test_bridge_faults EXCLUDE_FROM_ALL test/rostest/test_bridge_faults.cpp)
  target_include_directories(test_bridge_faults SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_bridge_faults ${catkin_LIBRARIES} GTest::gtest)
  target_compile_options(test_bridge_faults PRIVATE ${PMFBC_WARNINGS})
  add_dependencies(test_bridge_faults ${PROJECT_NAME}_generate_messages_cpp)
  add_dependencies(tests test_bridge_faults)
  foreach(scenario none estop halt nan oscillating missing frozen_encoder drive_fault thread_fails
                   realtime bad_inputs)
    add_rostest(test/rostest/bridge_faults.test ARGS scenario:=${scenario}
      DEPENDENCIES test_bridge_faults)
  endforeach()

  # Messages from another process on the cycle's topics, in both modes and with the fused chains.
  add_executable(test_outside_inputs EXCLUDE_FROM_ALL test/rostest/test_outside_inputs.cpp)
  target_include_directories(test_outside_inputs SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_outside_inputs ${catkin_LIBRARIES} GTest::gtest)
  target_compile_options(test_outside_inputs PRIVATE ${PMFBC_WARNINGS})
  add_dependencies(test_outside_inputs ${PROJECT_NAME}_generate_messages_cpp)
  add_dependencies(tests test_outside_inputs)
  foreach(args "mode:=lockstep" "mode:=realtime" "mode:=lockstep fused:=true")
    separate_arguments(args)
    add_rostest(test/rostest/outside_inputs.test ARGS ${args} DEPENDENCIES test_outside_inputs)
  endforeach()
endif()

install(TARGETS cell_designer cell_run drive_bridge pmfbc_design pmfbc_gcode pmfbc_rs274 RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS pmfbc_config pmfbc_core pmfbc_hal ${PROJECT_NAME}_nodelets ${PROJECT_NAME}_ros
  pmfbc_program
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config hal launch rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
