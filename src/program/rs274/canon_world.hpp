// What the interpreter's canonical commands change, as LinuxCNC's motion controller keeps it
// (emccanon): the position in machine coordinates [mm], the work offsets (G54-G59.3, G92), the XY
// rotation and the tool length offset [mm], the program's length units, the plane, the feed and
// its mode, the path mode. The canonical commands in canon.cpp read and change it and write the
// program's moves and events as records (program/canonical_records.hpp) to `out`.
#pragma once

#include <canon.hh>

#include <cstdio>
#include <string>

namespace pmfbc_motion::rs274 {

struct Pose {
  double x = 0, y = 0, z = 0, a = 0, b = 0, c = 0, u = 0, v = 0, w = 0;
};

struct CanonWorld {
  Pose position;  // machine coordinates [mm, deg]
  Pose g5x;       // [mm]
  Pose g92;
  Pose tool;
  double rotation_deg = 0.0;  // G10 L2 R: the XY rotation of the work coordinates
  CANON_UNITS units = CANON_UNITS_MM;
  CANON_PLANE plane = CANON_PLANE_XY;
  double feed = 0.0;  // program units per minute (or inverse time)
  bool inverse_time = false;
  CANON_MOTION_MODE motion_mode = CANON_EXACT_STOP;
  double motion_tolerance = 0.0;    // [mm]
  double naivecam_tolerance = 0.0;  // [mm]
  bool mode_changed = false;        // not yet written as a record
  double traverse_rate = 0.0;
  double spindle_speed = 0.0;
  CANON_DIRECTION spindle = CANON_STOPPED;
  bool mist = false;
  bool flood = false;
  int tool_index = 0;      // the tool table index in the spindle (0 = none)
  int selected_index = 0;  // prepared by T
  bool optional_stop = true;
  bool block_delete = false;
  std::FILE* out = stdout;
  std::string parameter_file;  // the interpreter's parameter (var) file: a private copy
  std::string program;         // the program's file, as given
  std::string file;            // the file of the last record ("": the program's)
  std::string error;  // a canonical command the cell cannot do: the first one, with its line
  int line = 0;       // the source line of the block in execution (the interpreter's)
};

CanonWorld& world();

// [mm] per program unit.
double unitFactor();

}  // namespace pmfbc_motion::rs274
