# Plain CMake build of the ROS-free core and its unit tests: no catkin, no ROS include path.
#   cmake -S cmake/standalone -B build/core && cmake --build build/core && ctest --test-dir build/core
cmake_minimum_required(VERSION 3.16)
project(pmfbc_motion CXX)  # the same options as the catkin build

get_filename_component(PMFBC_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

enable_testing()
option(PMFBC_BUILD_TESTS "Build the unit tests" ON)
# libFuzzer targets (clang only): everything is built with ASan, UBSan and fuzzer coverage.
option(${PROJECT_NAME}_FUZZ "Build the libFuzzer targets of fuzz/" OFF)
if(${PROJECT_NAME}_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "${PROJECT_NAME}_FUZZ needs clang (CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
find_package(GTest REQUIRED)
include(GoogleTest)
function(pmfbc_add_unit_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

include(${PMFBC_ROOT}/cmake/pmfbc_core.cmake)

# The boundary: every #include of the core (include/pmfbc_motion/design, src/design) is a standard
# header, Eigen or the core itself; checked as a test so a ROS include anywhere in the core fails.
add_test(NAME core_includes_std_and_eigen_only
  COMMAND ${CMAKE_COMMAND} -DROOT=${PMFBC_ROOT} -P ${PMFBC_ROOT}/cmake/check_core_includes.cmake)

if(${PROJECT_NAME}_FUZZ)
  foreach(f fuzz_records fuzz_config)
    add_executable(${f} ${PMFBC_ROOT}/fuzz/${f}.cpp)
    target_link_libraries(${f} PRIVATE pmfbc_config pmfbc_program)
    target_link_options(${f} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

# Benchmark (not a test): design times of the paper's six cases and of a 3-axis 8th-order cell.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  foreach(b bench_design bench_cycle)
    add_executable(${b} ${PMFBC_ROOT}/benchmark/${b}.cpp)
    target_link_libraries(${b} PRIVATE pmfbc_config benchmark::benchmark)
    target_compile_options(${b} PRIVATE ${PMFBC_WARNINGS})
    target_compile_definitions(${b} PRIVATE PMFBC_SOURCE_DIR="${PMFBC_ROOT}")
  endforeach()
endif()
# The machine's floor under the ROS pipeline: one thread waking another (not a test).
find_package(Threads REQUIRED)
add_executable(handoff_latency ${PMFBC_ROOT}/benchmark/handoff_latency.cpp)
target_include_directories(handoff_latency PRIVATE ${PMFBC_ROOT}/include)
target_link_libraries(handoff_latency PRIVATE Threads::Threads)
target_compile_options(handoff_latency PRIVATE ${PMFBC_WARNINGS})
# The realtime cell's floor: a bare SCHED_FIFO thread waking at the period (scripts/stress).
add_executable(wake_floor ${PMFBC_ROOT}/benchmark/wake_floor.cpp)
target_include_directories(wake_floor PRIVATE ${PMFBC_ROOT}/include)
target_compile_options(wake_floor PRIVATE ${PMFBC_WARNINGS})
# The planner's figures: look-ahead, naive CAM, corner blends (scripts/trajectory_bench).
add_executable(trajectory_bench ${PMFBC_ROOT}/benchmark/trajectory_bench.cpp)
target_link_libraries(trajectory_bench PRIVATE pmfbc_config pmfbc_program)
target_compile_options(trajectory_bench PRIVATE ${PMFBC_WARNINGS})
target_compile_definitions(trajectory_bench PRIVATE PMFBC_RS274="$<TARGET_FILE:pmfbc_rs274>")
add_dependencies(trajectory_bench pmfbc_rs274)

# A part program from the request to a trajectory, by size (scripts/program_timing).
add_executable(program_timing ${PMFBC_ROOT}/benchmark/program_timing.cpp)
target_link_libraries(program_timing PRIVATE pmfbc_program)
target_compile_options(program_timing PRIVATE ${PMFBC_WARNINGS})
target_compile_definitions(program_timing PRIVATE PMFBC_RS274="$<TARGET_FILE:pmfbc_rs274>")
# (c) of the pipeline latency: the core called directly in one thread, paced at 1 kHz (not a test).
add_executable(pipeline_core ${PMFBC_ROOT}/benchmark/pipeline_core.cpp)
target_link_libraries(pipeline_core PRIVATE pmfbc_config Threads::Threads)
target_compile_options(pipeline_core PRIVATE ${PMFBC_WARNINGS})
