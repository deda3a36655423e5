# The ROS-free part of pmfbc_motion, shared by the catkin build (../CMakeLists.txt) and the plain
# CMake build (standalone/CMakeLists.txt) that proves the core needs no ROS:
#   pmfbc_core    std + Eigen only: include/pmfbc_motion/{design,control,plant,drive,path,metrics,identify}, src/...
#   pmfbc_config  + yaml-cpp: config files into the core's structs, text reports
#   pmfbc_design  the design tool
# Callers set PMFBC_ROOT (the package source dir) and provide pmfbc_add_unit_test(name sources...).

option(${PROJECT_NAME}_WERROR "Treat warnings as errors" OFF)
option(${PROJECT_NAME}_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

# An explicit -std=c++17 (GCC 12 defaults to it, so CMake would omit the flag and clang-tidy,
# which defaults to C++14, would misread the compile database).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

# A shared library's calls to its own functions, bound inside it (issue: performance). By default
# each one goes through the library's PLT, so that another library could interpose the function:
# a jump through a GOT entry, two cold lines more per call after each period's sleep, a dozen calls
# per hop of the realtime window (AxisBlockRos::acceptPosition, DeferObservers::state, ...). No
# library of the stack is meant to be interposed.
function(pmfbc_bind_locally target)
  target_compile_options(${target} PRIVATE -fno-semantic-interposition)
  target_link_options(${target} PRIVATE -Wl,-Bsymbolic-functions)
endfunction()

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)

set(PMFBC_WARNINGS -Wall -Wextra -Wpedantic)
if(${PROJECT_NAME}_WERROR)
  list(APPEND PMFBC_WARNINGS -Werror)
endif()
if(${PROJECT_NAME}_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

add_library(pmfbc_core
  ${PMFBC_ROOT}/src/control/axis_controller.cpp
  ${PMFBC_ROOT}/src/control/ddob_block.cpp
  ${PMFBC_ROOT}/src/control/design_check.cpp
  ${PMFBC_ROOT}/src/control/iir_filter.cpp
  ${PMFBC_ROOT}/src/control/zpetc_block.cpp
  ${PMFBC_ROOT}/src/design/balanced_truncation.cpp
  ${PMFBC_ROOT}/src/design/baseline_designer.cpp
  ${PMFBC_ROOT}/src/design/butterworth.cpp
  ${PMFBC_ROOT}/src/design/cell_designer.cpp
  ${PMFBC_ROOT}/src/design/ddob_designer.cpp
  ${PMFBC_ROOT}/src/design/frequency_response.cpp
  ${PMFBC_ROOT}/src/design/friction_ff.cpp
  ${PMFBC_ROOT}/src/design/minimal_realization.cpp
  ${PMFBC_ROOT}/src/design/pid_ff.cpp
  ${PMFBC_ROOT}/src/design/pid_ff_tuner.cpp
  ${PMFBC_ROOT}/src/design/pmfbc_designer.cpp
  ${PMFBC_ROOT}/src/design/polynomial.cpp
  ${PMFBC_ROOT}/src/design/stability_margins.cpp
  ${PMFBC_ROOT}/src/design/state_space.cpp
  ${PMFBC_ROOT}/src/design/transfer_function.cpp
  ${PMFBC_ROOT}/src/design/zero_split.cpp
  ${PMFBC_ROOT}/src/design/zpetc_designer.cpp
  ${PMFBC_ROOT}/src/drive/safety_supervisor.cpp
  ${PMFBC_ROOT}/src/drive/simulated_drive.cpp
  ${PMFBC_ROOT}/src/identify/commissioning.cpp
  ${PMFBC_ROOT}/src/identify/excitation.cpp
  ${PMFBC_ROOT}/src/identify/fit.cpp
  ${PMFBC_ROOT}/src/metrics/contour_metrics.cpp
  ${PMFBC_ROOT}/src/path/contours.cpp
  ${PMFBC_ROOT}/src/path/corner_blend.cpp
  ${PMFBC_ROOT}/src/path/naive_cam.cpp
  ${PMFBC_ROOT}/src/path/path_index.cpp
  ${PMFBC_ROOT}/src/path/path_stream.cpp
  ${PMFBC_ROOT}/src/path/s_curve.cpp
  ${PMFBC_ROOT}/src/path/segment.cpp
  ${PMFBC_ROOT}/src/path/trajectory.cpp
  ${PMFBC_ROOT}/src/path/travel.cpp
  ${PMFBC_ROOT}/src/plant/axis_trial.cpp
  ${PMFBC_ROOT}/src/plant/linear_axis.cpp
  ${PMFBC_ROOT}/src/plant/simulated_axis.cpp
)
target_include_directories(pmfbc_core PUBLIC ${PMFBC_ROOT}/include)
target_link_libraries(pmfbc_core PUBLIC Eigen3::Eigen)
target_compile_features(pmfbc_core PUBLIC cxx_std_17)
target_compile_options(pmfbc_core PRIVATE ${PMFBC_WARNINGS})
pmfbc_bind_locally(pmfbc_core)
set_target_properties(pmfbc_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(pmfbc_config
  ${PMFBC_ROOT}/src/config/design_report.cpp
  ${PMFBC_ROOT}/src/config/file_access.cpp
  ${PMFBC_ROOT}/src/config/machine_config.cpp
  ${PMFBC_ROOT}/src/config/simulation_config.cpp
  ${PMFBC_ROOT}/src/config/trajectory_config.cpp
)
target_link_libraries(pmfbc_config PUBLIC pmfbc_core yaml-cpp)
target_compile_options(pmfbc_config PRIVATE ${PMFBC_WARNINGS})
set_target_properties(pmfbc_config PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Part programs: LinuxCNC's RS274NGC interpreter in a helper process (pmfbc_rs274, linked with
# librs274 from linuxcnc-uspace), its records into path segments and events (pmfbc_program).
add_library(pmfbc_program
  ${PMFBC_ROOT}/src/program/canonical_records.cpp
  ${PMFBC_ROOT}/src/program/child_process.cpp
  ${PMFBC_ROOT}/src/program/part_program.cpp
  ${PMFBC_ROOT}/src/program/program_stream.cpp
  ${PMFBC_ROOT}/src/program/scratch_file.cpp
)
target_link_libraries(pmfbc_program PUBLIC pmfbc_core)
target_compile_options(pmfbc_program PRIVATE ${PMFBC_WARNINGS})
set_target_properties(pmfbc_program PROPERTIES POSITION_INDEPENDENT_CODE ON)

find_library(PMFBC_RS274_LIB rs274 PATHS /usr/lib /usr/lib/x86_64-linux-gnu)
find_path(PMFBC_LINUXCNC_INCLUDE interp_base.hh PATHS /usr/include/linuxcnc)
if(NOT PMFBC_RS274_LIB OR NOT PMFBC_LINUXCNC_INCLUDE)
  message(FATAL_ERROR "LinuxCNC's interpreter (librs274, interp_base.hh) not found: install "
    "linuxcnc-uspace and linuxcnc-uspace-dev (bash scripts/install_deps)")
endif()
add_executable(pmfbc_rs274 ${PMFBC_ROOT}/src/program/rs274/canon.cpp
  ${PMFBC_ROOT}/src/program/rs274/pmfbc_rs274.cpp)
target_include_directories(pmfbc_rs274 SYSTEM PRIVATE ${PMFBC_LINUXCNC_INCLUDE})
# LinuxCNC's headers need linuxcnc.h first (LINELEN and friends).
target_compile_options(pmfbc_rs274 PRIVATE ${PMFBC_WARNINGS} -include linuxcnc.h)
target_link_libraries(pmfbc_rs274 PRIVATE ${PMFBC_RS274_LIB} tooldata pyplugin linuxcncini
  linuxcnchal)

# A part program read as the cell would, without running it.
add_executable(pmfbc_gcode ${PMFBC_ROOT}/src/tools/pmfbc_gcode.cpp)
target_link_libraries(pmfbc_gcode PRIVATE pmfbc_config pmfbc_program)
target_compile_options(pmfbc_gcode PRIVATE ${PMFBC_WARNINGS})
target_compile_definitions(pmfbc_gcode PRIVATE PMFBC_RS274="$<TARGET_FILE:pmfbc_rs274>")
add_dependencies(pmfbc_gcode pmfbc_rs274)

add_executable(pmfbc_design ${PMFBC_ROOT}/src/tools/pmfbc_design.cpp)
target_link_libraries(pmfbc_design PRIVATE pmfbc_config)
target_compile_options(pmfbc_design PRIVATE ${PMFBC_WARNINGS})

# Unit tests of the core and the config loader (gtest, reference values from the paper).
set(PMFBC_UNIT_TESTS
  test_polynomial
  test_transfer_function
  test_balanced_truncation
  test_butterworth
  test_contour_metrics
  test_core_cell
  test_feed_override
  test_look_ahead
  test_path_stream
  test_cycle_join
  test_cycle_statistics
  test_runtime_blocks
  test_simulated_axis
  test_cpu_latency_request
  test_paper_designs
  test_pid_ff
  test_part_program
  test_program_stream
  test_identify
  test_stability_margins
  test_design_check
  test_file_access
  test_commissioning
  test_minimal_realization
  test_path
  test_path_index
  test_random_designs
  test_machine_config
  test_design_tool
)
if(NOT PMFBC_BUILD_TESTS)
  set(PMFBC_UNIT_TESTS "")
endif()
foreach(t ${PMFBC_UNIT_TESTS})
  pmfbc_add_unit_test(${t} ${PMFBC_ROOT}/test/unit/${t}.cpp)
  target_link_libraries(${t} pmfbc_config pmfbc_program)
  target_compile_options(${t} PRIVATE ${PMFBC_WARNINGS})
  target_compile_definitions(${t} PRIVATE
    PMFBC_SOURCE_DIR="${PMFBC_ROOT}"
    PMFBC_DESIGN_TOOL="$<TARGET_FILE:pmfbc_design>"
    PMFBC_GCODE_TOOL="$<TARGET_FILE:pmfbc_gcode>"
    PMFBC_RS274="$<TARGET_FILE:pmfbc_rs274>")
  add_dependencies(${t} pmfbc_design pmfbc_gcode pmfbc_rs274)
endforeach()
