# Fails if a file of the ROS-free core includes anything but a standard header, Eigen or the core.
# Usage: cmake -DROOT=<package dir> -P check_core_includes.cmake
file(GLOB_RECURSE core_files
  ${ROOT}/include/pmfbc_motion/design/*.hpp ${ROOT}/src/design/*.cpp
  ${ROOT}/include/pmfbc_motion/control/*.hpp ${ROOT}/src/control/*.cpp
  ${ROOT}/include/pmfbc_motion/plant/*.hpp ${ROOT}/src/plant/*.cpp
  ${ROOT}/include/pmfbc_motion/drive/*.hpp ${ROOT}/src/drive/*.cpp
  ${ROOT}/include/pmfbc_motion/path/*.hpp ${ROOT}/src/path/*.cpp
  ${ROOT}/include/pmfbc_motion/metrics/*.hpp ${ROOT}/src/metrics/*.cpp
  ${ROOT}/include/pmfbc_motion/identify/*.hpp ${ROOT}/src/identify/*.cpp)
set(bad "")
foreach(f ${core_files})
  file(STRINGS ${f} includes REGEX "^[ \t]*#[ \t]*include")
  foreach(line ${includes})
    if(line MATCHES "#[ \t]*include[ \t]*[<\"]([^>\"]+)[>\"]")
      set(h ${CMAKE_MATCH_1})
      if(NOT h MATCHES "^(Eigen/[A-Za-z]+|pmfbc_motion/(design|control|plant|drive|path|metrics|identify)/[a-z_]+\\.hpp|[a-z_]+)$")
        list(APPEND bad "${f}: ${h}")
      endif()
    endif()
  endforeach()
endforeach()
list(LENGTH core_files n)
if(n EQUAL 0)
  message(FATAL_ERROR "no core files found under ${ROOT}")
endif()
if(bad)
  string(REPLACE ";" "\n  " bad "${bad}")
  message(FATAL_ERROR "the core includes non-std, non-Eigen headers:\n  ${bad}")
endif()
message(STATUS "${n} core files include only std, Eigen and the core")
