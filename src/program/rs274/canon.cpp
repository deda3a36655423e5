// The canonical machining commands LinuxCNC's RS274NGC interpreter (librs274) calls, for a cell
// that only moves: positions and arcs become records of the path (in machine coordinates, m and
// m/s), a spline (G5, G5.1, G5.2: the interpreter hands all three on as a NURBS) lines within
// 0.1 um of it, what has no machine here (spindle, coolant, tool change, outputs) becomes an event
// record, and what the cell cannot do at all (probing, spindle-synchronised motion) an error record
// that ends the program. The queries answer from the world model (canon_world.hpp) in the units and
// coordinates the interpreter expects: program units, work coordinates.
#include <interp_base.hh>

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <string>

#include "canon_world.hpp"

// The tool table, from LinuxCNC's libtooldata (its header is not installed).
int tooldata_get(CANON_TOOL_TABLE* tdata, int idx);
int tooldata_put(CANON_TOOL_TABLE tdata, int idx);
int tooldata_find_index_for_tool(int toolno);

extern InterpBase* pinterp;

namespace pmfbc_motion::rs274 {

CanonWorld& world() {
  static CanonWorld w;
  return w;
}

double unitFactor() {
  switch (world().units) {
    case CANON_UNITS_INCHES:
      return 25.4;
    case CANON_UNITS_CM:
      return 10.0;
    default:
      return 1.0;
  }
}

namespace {

int lineNow() {
  return pinterp ? pinterp->sequence_number() : 0;
}

// Work coordinates in program units -> machine coordinates [mm]: rotate about the work origin,
// then add the work offset, G92 and the tool length offset (LinuxCNC's order).
Pose toMachine(double x, double y, double z, double a, double b, double c, double u, double v,
               double w) {
  const double f = unitFactor();
  const double t = world().rotation_deg * M_PI / 180.0;
  const double xr = x * std::cos(t) - y * std::sin(t);
  const double yr = x * std::sin(t) + y * std::cos(t);
  const Pose& o = world().g5x;
  const Pose& g = world().g92;
  const Pose& l = world().tool;
  Pose p;
  p.x = xr * f + o.x + g.x + l.x;
  p.y = yr * f + o.y + g.y + l.y;
  p.z = z * f + o.z + g.z + l.z;
  p.a = a + o.a + g.a + l.a;
  p.b = b + o.b + g.b + l.b;
  p.c = c + o.c + g.c + l.c;
  p.u = u * f + o.u + g.u + l.u;
  p.v = v * f + o.v + g.v + l.v;
  p.w = w * f + o.w + g.w + l.w;
  return p;
}

// Machine coordinates [mm] -> work coordinates in program units.
Pose toProgram(const Pose& m) {
  const double f = unitFactor();
  const Pose& o = world().g5x;
  const Pose& g = world().g92;
  const Pose& l = world().tool;
  const double x = m.x - o.x - g.x - l.x;
  const double y = m.y - o.y - g.y - l.y;
  const double t = -world().rotation_deg * M_PI / 180.0;
  Pose p;
  p.x = (x * std::cos(t) - y * std::sin(t)) / f;
  p.y = (x * std::sin(t) + y * std::cos(t)) / f;
  p.z = (m.z - o.z - g.z - l.z) / f;
  p.a = m.a - o.a - g.a - l.a;
  p.b = m.b - o.b - g.b - l.b;
  p.c = m.c - o.c - g.c - l.c;
  p.u = (m.u - o.u - g.u - l.u) / f;
  p.v = (m.v - o.v - g.v - l.v) / f;
  p.w = (m.w - o.w - g.w - l.w) / f;
  return p;
}

// The file the interpreter reads from, as a record before the first record from it: a
// subroutine's file (o<name> call), or "" for the program itself.
void printFile() {
  if (!pinterp) return;
  char buf[LINELEN] = {};
  pinterp->file_name(buf, sizeof buf);
  const std::string name = world().program == buf ? "" : buf;
  if (name == world().file) return;
  world().file = name;
  std::fprintf(world().out, "file 0 %s\n", name.c_str());
}

// The path mode in force, before the first move it applies to (the interpreter sets the mode
// and the naive-CAM tolerance of G64 P Q in two calls).
void printMode() {
  printFile();
  if (!world().mode_changed) return;
  world().mode_changed = false;
  const CANON_MOTION_MODE m = world().motion_mode;
  const char* name = m == CANON_EXACT_STOP   ? "exact_stop"
                     : m == CANON_EXACT_PATH ? "exact_path"
                                             : "continuous";
  std::fprintf(world().out, "mode %d %s %.17g %.17g\n", lineNow(), name,
               world().motion_tolerance * 1e-3, world().naivecam_tolerance * 1e-3);
}

void printPose(const Pose& p) {
  std::fprintf(world().out, " %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g", p.x * 1e-3,
               p.y * 1e-3, p.z * 1e-3, p.a, p.b, p.c, p.u * 1e-3, p.v * 1e-3, p.w * 1e-3);
}

// The feed of a move: "feed" in m/s, or "inverse" in 1/min (G93: the move takes 1/F minutes).
void printFeed() {
  if (world().inverse_time)
    std::fprintf(world().out, " inverse %.17g", world().feed);
  else
    std::fprintf(world().out, " feed %.17g", world().feed * unitFactor() * 1e-3 / 60.0);
}

void event(const char* kind, const std::string& text) {
  std::string t = text;
  for (char& ch : t)
    if (ch == '\n' || ch == '\r') ch = ' ';
  printFile();
  std::fprintf(world().out, "event %d %s %s\n", lineNow(), kind, t.c_str());
}

void refuse(const std::string& why) {
  if (world().error.empty()) world().error = why;
}

Pose offsetFrom(double x, double y, double z, double a, double b, double c, double u, double v,
                double w) {
  const double f = unitFactor();
  Pose p;
  p.x = x * f, p.y = y * f, p.z = z * f, p.a = a, p.b = b, p.c = c;
  p.u = u * f, p.v = v * f, p.w = w * f;
  return p;
}

std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace
}  // namespace pmfbc_motion::rs274

using pmfbc_motion::rs274::Pose;
using pmfbc_motion::rs274::world;
namespace rs = pmfbc_motion::rs274;

USER_DEFINED_FUNCTION_TYPE USER_DEFINED_FUNCTION[USER_DEFINED_FUNCTION_NUM];

void INIT_CANON() {}
void ON_RESET() {}
void FINISH() {}
void UPDATE_TAG(StateTag) {}
void PLUGIN_CALL(int, const char*) {}
void IO_PLUGIN_CALL(int, const char*) {}
void COMMENT(const char*) {}
void LOG(char*) {}
void LOGOPEN(char*) {}
void LOGAPPEND(char*) {}
void LOGCLOSE() {}
void SET_FEED_REFERENCE(CANON_FEED_REFERENCE) {}
void SET_CUTTER_RADIUS_COMPENSATION(double) {}  // the interpreter offsets the path itself
void START_CUTTER_RADIUS_COMPENSATION(int) {}
void STOP_CUTTER_RADIUS_COMPENSATION() {}
void TURN_PROBE_ON() {}
void TURN_PROBE_OFF() {}
void SET_TOOL_TABLE_ENTRY(int, int, EmcPose, double, double, double, int) {}
void RELOAD_TOOLDATA() {}
void START_CHANGE() {}

void CANON_ERROR(const char* fmt, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  rs::refuse(buf);
}

void SET_G5X_OFFSET(int, double x, double y, double z, double a, double b, double c, double u,
                    double v, double w) {
  world().g5x = rs::offsetFrom(x, y, z, a, b, c, u, v, w);
}
void SET_G92_OFFSET(double x, double y, double z, double a, double b, double c, double u, double v,
                    double w) {
  world().g92 = rs::offsetFrom(x, y, z, a, b, c, u, v, w);
}
void SET_XY_ROTATION(double t) {
  world().rotation_deg = t;
}
void USE_LENGTH_UNITS(CANON_UNITS u) {
  world().units = u;
}
void SELECT_PLANE(CANON_PLANE pl) {
  world().plane = pl;
}
void SET_TRAVERSE_RATE(double rate) {
  world().traverse_rate = rate;
}
void SET_FEED_RATE(double rate) {
  world().feed = rate;
}
void SET_FEED_MODE(int, int mode) {
  world().inverse_time = mode == 1;
  if (mode == 2) rs::refuse("G95 feed per revolution needs a spindle encoder; this cell has none");
}
void START_SPEED_FEED_SYNCH(int, double, bool) {
  rs::refuse(
      "spindle-synchronised motion (G33, G76, G95) needs a spindle encoder; this cell has "
      "none");
}
void STOP_SPEED_FEED_SYNCH() {}

void SET_MOTION_CONTROL_MODE(CANON_MOTION_MODE mode, double tolerance) {
  world().motion_mode = mode;
  world().motion_tolerance = tolerance * rs::unitFactor();
  world().mode_changed = true;
}
void SET_NAIVECAM_TOLERANCE(double tolerance) {
  world().naivecam_tolerance = tolerance * rs::unitFactor();
  world().mode_changed = true;
}

void STRAIGHT_TRAVERSE(int lineno, double x, double y, double z, double a, double b, double c,
                       double u, double v, double w) {
  rs::printMode();
  const Pose p = rs::toMachine(x, y, z, a, b, c, u, v, w);
  std::fprintf(world().out, "line %d rapid 0", lineno);
  rs::printPose(p);
  std::fputc('\n', world().out);
  world().position = p;
}

void STRAIGHT_FEED(int lineno, double x, double y, double z, double a, double b, double c, double u,
                   double v, double w) {
  rs::printMode();
  const Pose p = rs::toMachine(x, y, z, a, b, c, u, v, w);
  std::fprintf(world().out, "line %d", lineno);
  rs::printFeed();
  rs::printPose(p);
  std::fputc('\n', world().out);
  world().position = p;
}

void ARC_FEED(int lineno, double first_end, double second_end, double first_axis,
              double second_axis, int rotation, double axis_end_point, double a, double b, double c,
              double u, double v, double w) {
  rs::printMode();
  // The plane's first, second and normal axes: XY (X, Y, Z), YZ (Y, Z, X), XZ (Z, X, Y).
  const Pose here = rs::toProgram(world().position);
  double end[3], centre[3];
  const char* plane = "XY";
  switch (world().plane) {
    case CANON_PLANE_YZ:
      plane = "YZ";
      end[1] = first_end, end[2] = second_end, end[0] = axis_end_point;
      centre[1] = first_axis, centre[2] = second_axis, centre[0] = here.x;
      break;
    case CANON_PLANE_XZ:
      plane = "ZX";
      end[2] = first_end, end[0] = second_end, end[1] = axis_end_point;
      centre[2] = first_axis, centre[0] = second_axis, centre[1] = here.y;
      break;
    case CANON_PLANE_XY:
      end[0] = first_end, end[1] = second_end, end[2] = axis_end_point;
      centre[0] = first_axis, centre[1] = second_axis, centre[2] = here.z;
      break;
    default:
      rs::refuse("arcs in the UV, VW or UW plane: this cell has no U, V, W");
      return;
  }
  if (world().plane != CANON_PLANE_XY && world().rotation_deg != 0.0) {
    rs::refuse(
        "an arc in G18 or G19 with the work coordinates rotated (G10 L2 R) is not in a "
        "machine plane");
    return;
  }
  const Pose e = rs::toMachine(end[0], end[1], end[2], a, b, c, u, v, w);
  const Pose k = rs::toMachine(centre[0], centre[1], centre[2], 0, 0, 0, 0, 0, 0);
  std::fprintf(world().out, "arc %d", lineno);
  rs::printFeed();
  std::fprintf(world().out, " %s %d", plane, rotation);
  rs::printPose(e);
  std::fprintf(world().out, " %.17g %.17g %.17g\n", k.x * 1e-3, k.y * 1e-3, k.z * 1e-3);
  world().position = e;
}

// A spline in the XY plane: lines through points of the curve, split until the curve at a
// quarter, the half and three quarters of each line's parameter interval lies within 0.1 um of the
// line (as LinuxCNC's own NURBS_FEED does, with lines). The joints inside the spline are not
// programmed corners: under G61.1 they run as G61, the spline's end under the mode in force.
void NURBS_FEED(int lineno, std::vector<CONTROL_POINT> points, unsigned int order) {
  if (points.size() < 2 || order < 2 || order > points.size()) {
    rs::refuse("a spline (G5, G5.1, G5.2) with " + std::to_string(points.size()) +
               " control points of order " + std::to_string(order));
    return;
  }
  // LinuxCNC's knots for n + 1 points run from 0 to n - k + 2 (its emccanon's NURBS_FEED); u
  // here from 0 to 1.
  const unsigned int n = static_cast<unsigned int>(points.size() - 1);
  const std::vector<unsigned int> knots = knot_vector_creator(n, order);
  const double span = static_cast<double>(n) - order + 2.0;
  const auto at = [&](double u) {
    if (u >= 1.0) return PLANE_POINT{points.back().X, points.back().Y};
    return nurbs_point(u * span, order, points, knots);
  };
  const double tolerance = 1e-4 / rs::unitFactor();  // [program units] 0.1 um
  constexpr std::size_t kMaxLines = 100000;
  std::vector<double> us{0.0};
  // Depth first, so the parameters come in order.
  const auto split = [&](const auto& self, double u0, double u1, int depth) -> void {
    const PLANE_POINT a = at(u0), b = at(u1);
    const double dx = b.X - a.X, dy = b.Y - a.Y, len = std::hypot(dx, dy);
    double worst = 0.0;
    for (double f : {0.25, 0.5, 0.75}) {
      const PLANE_POINT p = at(u0 + f * (u1 - u0));
      const double d = len > 0.0 ? std::abs((p.X - a.X) * dy - (p.Y - a.Y) * dx) / len
                                 : std::hypot(p.X - a.X, p.Y - a.Y);
      worst = std::max(worst, d);
    }
    if ((worst > tolerance || depth < 3) && depth < 24 && us.size() < kMaxLines) {
      self(self, u0, 0.5 * (u0 + u1), depth + 1);
      self(self, 0.5 * (u0 + u1), u1, depth + 1);
    } else {
      us.push_back(u1);
    }
  };
  split(split, 0.0, 1.0, 0);
  std::vector<PLANE_POINT> line_ends;
  PLANE_POINT before = at(0.0);
  for (std::size_t i = 1; i < us.size(); ++i) {
    const PLANE_POINT p = at(us[i]);
    if (p.X == before.X && p.Y == before.Y) continue;
    line_ends.push_back(p);
    before = p;
  }
  const rs::Pose here = rs::toProgram(world().position);
  const CANON_MOTION_MODE mode = world().motion_mode;
  for (std::size_t i = 0; i < line_ends.size(); ++i) {
    const bool inside = i + 1 < line_ends.size();
    const CANON_MOTION_MODE joint = inside && mode == CANON_EXACT_STOP ? CANON_EXACT_PATH : mode;
    if (joint != world().motion_mode) {
      world().motion_mode = joint;
      world().mode_changed = true;
    }
    const PLANE_POINT& p = line_ends[i];
    STRAIGHT_FEED(lineno, p.X, p.Y, here.z, here.a, here.b, here.c, here.u, here.v, here.w);
  }
  if (world().motion_mode != mode) {
    world().motion_mode = mode;
    world().mode_changed = true;
  }
}
void RIGID_TAP(int, double, double, double, double) {
  rs::refuse("G33.1 rigid tapping needs a spindle encoder; this cell has none");
}
void STRAIGHT_PROBE(int, double, double, double, double, double, double, double, double, double,
                    unsigned char) {
  rs::refuse("G38 probing needs a probe input; this cell has none");
}

void DWELL(double seconds) {
  rs::printFile();
  std::fprintf(world().out, "dwell %d %.17g\n", rs::lineNow(), seconds);
}

void SET_SPINDLE_MODE(int, double) {}
void START_SPINDLE_CLOCKWISE(int, int) {
  world().spindle = CANON_CLOCKWISE;
  rs::event("spindle", "M3 clockwise at S" + rs::number(world().spindle_speed));
}
void START_SPINDLE_COUNTERCLOCKWISE(int, int) {
  world().spindle = CANON_COUNTERCLOCKWISE;
  rs::event("spindle", "M4 counter-clockwise at S" + rs::number(world().spindle_speed));
}
void SET_SPINDLE_SPEED(int, double r) {
  world().spindle_speed = r;
  rs::event("spindle", "S" + rs::number(r));
}
void STOP_SPINDLE_TURNING(int) {
  world().spindle = CANON_STOPPED;
  rs::event("spindle", "M5 stop");
}
void ORIENT_SPINDLE(int, double orientation, int mode) {
  rs::event("spindle", "M19 orient to " + rs::number(orientation) + " deg (mode " +
                           std::to_string(mode) + ")");
}
void WAIT_SPINDLE_ORIENT_COMPLETE(int, double) {}
void SPINDLE_RETRACT() {}
void SPINDLE_RETRACT_TRAVERSE() {}
void USE_NO_SPINDLE_FORCE() {}

void MIST_ON() {
  world().mist = true;
  rs::event("coolant", "M7 mist on");
}
void MIST_OFF() {
  world().mist = false;
  rs::event("coolant", "mist off");
}
void FLOOD_ON() {
  world().flood = true;
  rs::event("coolant", "M8 flood on");
}
void FLOOD_OFF() {
  world().flood = false;
  rs::event("coolant", "M9 flood off");
}

void SELECT_TOOL(int tool) {
  world().selected_index = tooldata_find_index_for_tool(tool);
  if (world().selected_index < 0) world().selected_index = 0;
  rs::event("tool", "T" + std::to_string(tool) + " prepared");
}
void CHANGE_TOOL(int slot) {
  // The tool at table index `slot` goes into the spindle: index 0 of a non-random changer.
  CANON_TOOL_TABLE t;
  if (tooldata_get(&t, slot) == 0) tooldata_put(t, 0);
  world().tool_index = 0;
  rs::event("tool", "M6 tool " + std::to_string(t.toolno) + " in the spindle");
}
void CHANGE_TOOL_NUMBER(int number) {
  rs::event("tool", "M61 tool number " + std::to_string(number));
}
void USE_TOOL_LENGTH_OFFSET(EmcPose o) {
  const double f = rs::unitFactor();
  Pose& t = world().tool;
  t.x = o.tran.x * f, t.y = o.tran.y * f, t.z = o.tran.z * f;
  t.a = o.a, t.b = o.b, t.c = o.c;
  t.u = o.u * f, t.v = o.v * f, t.w = o.w * f;
}

void CLAMP_AXIS(CANON_AXIS) {}
int LOCK_ROTARY(int, int) {
  return 0;
}
int UNLOCK_ROTARY(int, int) {
  return 0;
}
void PALLET_SHUTTLE() {
  rs::event("other", "M60 pallet shuttle");
}
void DISABLE_ADAPTIVE_FEED() {}
void ENABLE_ADAPTIVE_FEED() {
  rs::event("other", "M52 adaptive feed (no input: ignored)");
}
void DISABLE_FEED_OVERRIDE() {
  rs::event("override", "feed override disabled (M48/M50)");
}
void ENABLE_FEED_OVERRIDE() {}
void DISABLE_SPEED_OVERRIDE(int) {}
void ENABLE_SPEED_OVERRIDE(int) {}
void DISABLE_FEED_HOLD() {
  rs::event("override", "feed hold disabled (M53 P0)");
}
void ENABLE_FEED_HOLD() {}

void MESSAGE(char* s) {
  rs::event("message", s ? s : "");
}

void SET_BLOCK_DELETE(bool enabled) {
  world().block_delete = enabled;
}
bool GET_BLOCK_DELETE() {
  return world().block_delete;
}
void SET_OPTIONAL_PROGRAM_STOP(bool state) {
  world().optional_stop = state;
}
bool GET_OPTIONAL_PROGRAM_STOP() {
  return world().optional_stop;
}
void OPTIONAL_PROGRAM_STOP() {
  rs::event("optional_pause", "M1");
}
void PROGRAM_STOP() {
  rs::event("pause", "M0");
}
void PROGRAM_END() {
  rs::event("end", "M2/M30");
}

void SET_MOTION_OUTPUT_BIT(int index) {
  rs::event("output", "M62 digital output " + std::to_string(index) + " on");
}
void CLEAR_MOTION_OUTPUT_BIT(int index) {
  rs::event("output", "M63 digital output " + std::to_string(index) + " off");
}
void SET_AUX_OUTPUT_BIT(int index) {
  rs::event("output", "M64 digital output " + std::to_string(index) + " on");
}
void CLEAR_AUX_OUTPUT_BIT(int index) {
  rs::event("output", "M65 digital output " + std::to_string(index) + " off");
}
void SET_MOTION_OUTPUT_VALUE(int index, double value) {
  rs::event("output", "M67 analog output " + std::to_string(index) + " = " + rs::number(value));
}
void SET_AUX_OUTPUT_VALUE(int index, double value) {
  rs::event("output", "M68 analog output " + std::to_string(index) + " = " + rs::number(value));
}
int WAIT(int index, int input_type, int, double) {
  rs::event("input", std::string("M66 wait for ") + (input_type == 1 ? "digital" : "analog") +
                         " input " + std::to_string(index) + " (no inputs here: not waited for)");
  return 0;
}

void SET_PARAMETER_FILE_NAME(const char*) {}
void GET_EXTERNAL_PARAMETER_FILE_NAME(char* filename, int max_size) {
  if (max_size > 0)
    std::snprintf(filename, static_cast<std::size_t>(max_size), "%s",
                  world().parameter_file.c_str());
}

double GET_EXTERNAL_FEED_RATE() {
  return world().feed;
}
int GET_EXTERNAL_FLOOD() {
  return world().flood;
}
int GET_EXTERNAL_MIST() {
  return world().mist;
}
CANON_UNITS GET_EXTERNAL_LENGTH_UNIT_TYPE() {
  return world().units;
}
double GET_EXTERNAL_LENGTH_UNITS() {
  return 1.0;
}  // the machine's units: mm
double GET_EXTERNAL_ANGLE_UNITS() {
  return 1.0;
}
CANON_MOTION_MODE GET_EXTERNAL_MOTION_CONTROL_MODE() {
  return world().motion_mode;
}
double GET_EXTERNAL_MOTION_CONTROL_TOLERANCE() {
  return world().motion_tolerance / rs::unitFactor();
}
double GET_EXTERNAL_MOTION_CONTROL_NAIVECAM_TOLERANCE() {
  return world().naivecam_tolerance / rs::unitFactor();
}
CANON_PLANE GET_EXTERNAL_PLANE() {
  return world().plane;
}
double GET_EXTERNAL_POSITION_X() {
  return rs::toProgram(world().position).x;
}
double GET_EXTERNAL_POSITION_Y() {
  return rs::toProgram(world().position).y;
}
double GET_EXTERNAL_POSITION_Z() {
  return rs::toProgram(world().position).z;
}
double GET_EXTERNAL_POSITION_A() {
  return rs::toProgram(world().position).a;
}
double GET_EXTERNAL_POSITION_B() {
  return rs::toProgram(world().position).b;
}
double GET_EXTERNAL_POSITION_C() {
  return rs::toProgram(world().position).c;
}
double GET_EXTERNAL_POSITION_U() {
  return rs::toProgram(world().position).u;
}
double GET_EXTERNAL_POSITION_V() {
  return rs::toProgram(world().position).v;
}
double GET_EXTERNAL_POSITION_W() {
  return rs::toProgram(world().position).w;
}
// No probe: a probe position is where the axes are.
double GET_EXTERNAL_PROBE_POSITION_X() {
  return GET_EXTERNAL_POSITION_X();
}
double GET_EXTERNAL_PROBE_POSITION_Y() {
  return GET_EXTERNAL_POSITION_Y();
}
double GET_EXTERNAL_PROBE_POSITION_Z() {
  return GET_EXTERNAL_POSITION_Z();
}
double GET_EXTERNAL_PROBE_POSITION_A() {
  return GET_EXTERNAL_POSITION_A();
}
double GET_EXTERNAL_PROBE_POSITION_B() {
  return GET_EXTERNAL_POSITION_B();
}
double GET_EXTERNAL_PROBE_POSITION_C() {
  return GET_EXTERNAL_POSITION_C();
}
double GET_EXTERNAL_PROBE_POSITION_U() {
  return GET_EXTERNAL_POSITION_U();
}
double GET_EXTERNAL_PROBE_POSITION_V() {
  return GET_EXTERNAL_POSITION_V();
}
double GET_EXTERNAL_PROBE_POSITION_W() {
  return GET_EXTERNAL_POSITION_W();
}
double GET_EXTERNAL_PROBE_VALUE() {
  return 0.0;
}
int GET_EXTERNAL_PROBE_TRIPPED_VALUE() {
  return 0;
}
int GET_EXTERNAL_QUEUE_EMPTY() {
  return 1;
}  // nothing runs while the program is read
double GET_EXTERNAL_SPEED(int) {
  return world().spindle_speed;
}
CANON_DIRECTION GET_EXTERNAL_SPINDLE(int) {
  return world().spindle;
}
double GET_EXTERNAL_TOOL_LENGTH_XOFFSET() {
  return world().tool.x / rs::unitFactor();
}
double GET_EXTERNAL_TOOL_LENGTH_YOFFSET() {
  return world().tool.y / rs::unitFactor();
}
double GET_EXTERNAL_TOOL_LENGTH_ZOFFSET() {
  return world().tool.z / rs::unitFactor();
}
double GET_EXTERNAL_TOOL_LENGTH_AOFFSET() {
  return world().tool.a;
}
double GET_EXTERNAL_TOOL_LENGTH_BOFFSET() {
  return world().tool.b;
}
double GET_EXTERNAL_TOOL_LENGTH_COFFSET() {
  return world().tool.c;
}
double GET_EXTERNAL_TOOL_LENGTH_UOFFSET() {
  return world().tool.u / rs::unitFactor();
}
double GET_EXTERNAL_TOOL_LENGTH_VOFFSET() {
  return world().tool.v / rs::unitFactor();
}
double GET_EXTERNAL_TOOL_LENGTH_WOFFSET() {
  return world().tool.w / rs::unitFactor();
}
int GET_EXTERNAL_TOOL_SLOT() {
  return world().tool_index;
}
int GET_EXTERNAL_SELECTED_TOOL_SLOT() {
  return world().selected_index;
}
CANON_TOOL_TABLE GET_EXTERNAL_TOOL_TABLE(int pocket) {
  CANON_TOOL_TABLE t;
  std::memset(&t, 0, sizeof t);
  t.toolno = -1;
  tooldata_get(&t, pocket);
  return t;
}
int GET_EXTERNAL_TC_FAULT() {
  return 0;
}
int GET_EXTERNAL_TC_REASON() {
  return 0;
}
double GET_EXTERNAL_TRAVERSE_RATE() {
  return world().traverse_rate;
}
int GET_EXTERNAL_FEED_OVERRIDE_ENABLE() {
  return 1;
}
int GET_EXTERNAL_SPINDLE_OVERRIDE_ENABLE(int) {
  return 1;
}
int GET_EXTERNAL_ADAPTIVE_FEED_ENABLE() {
  return 0;
}
int GET_EXTERNAL_FEED_HOLD_ENABLE() {
  return 1;
}
int GET_EXTERNAL_DIGITAL_INPUT(int, int def) {
  return def;
}
double GET_EXTERNAL_ANALOG_INPUT(int, double def) {
  return def;
}
int GET_EXTERNAL_AXIS_MASK() {
  return 0x1ff;
}  // every letter: the cell's axes are checked after
int GET_EXTERNAL_OFFSET_APPLIED() {
  return 0;
}
EmcPose GET_EXTERNAL_OFFSETS() {
  EmcPose p;
  std::memset(&p, 0, sizeof p);
  return p;
}
