#include "pmfbc_motion/path/gcode.hpp"

#include <cctype>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {
namespace {

struct Word {
  char letter;
  double value;
  int column;
};

// Splits one line into words, dropping comments and the line number.
std::vector<Word> words(const std::string& text, int line) {
  std::vector<Word> out;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    if (c == ';') break;
    if (c == '(') {
      const std::size_t close = text.find(')', i);
      if (close == std::string::npos)
        throw GcodeError(line, static_cast<int>(i) + 1, "comment '(' is not closed by ')'");
      i = close + 1;
      continue;
    }
    if (!std::isalpha(static_cast<unsigned char>(c)))
      throw GcodeError(line, static_cast<int>(i) + 1,
                       std::string("expected a word letter, got '") + c + "'");
    const int column = static_cast<int>(i) + 1;
    const char letter = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    ++i;
    while (i < text.size() && text[i] == ' ') ++i;
    std::size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(text.substr(i), &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || !std::isfinite(value))
      throw GcodeError(line, column, std::string("expected a number after '") + letter + "'");
    // Found by fuzz_gcode: "G3 I3e213" made an arc whose end was not finite. No machine has 1e9 of
    // any unit (mm, inch, mm/min) on a word.
    if (std::abs(value) > 1e9)
      throw GcodeError(
          line, column,
          std::string("the number after '") + letter + "' is out of range (|x| <= 1e9)");
    i += used;
    out.push_back(Word{letter, value, column});
  }
  return out;
}

Plane planeOf(int g) {
  return g == 17 ? Plane::kXY : g == 18 ? Plane::kZX : Plane::kYZ;
}

// The two in-plane axes (first, second) and the normal axis of a plane: G17 X Y (Z), G18 Z X (Y),
// G19 Y Z (X), so that counter-clockwise is seen from the positive normal.
void planeAxes(Plane p, int* a, int* b) {
  switch (p) {
    case Plane::kXY:
      *a = 0, *b = 1;
      return;
    case Plane::kZX:
      *a = 2, *b = 0;
      return;
    case Plane::kYZ:
      *a = 1, *b = 2;
      return;
  }
}

}  // namespace

GcodeError::GcodeError(int line, int column, const std::string& what)
    : std::runtime_error("line " + std::to_string(line) + ", column " + std::to_string(column) +
                         ": " + what),
      line_(line),
      column_(column) {}

std::vector<GcodeMove> parseGcode(const std::string& program, const GcodeOptions& options) {
  std::vector<GcodeMove> moves;
  Eigen::Vector3d position = options.start;
  int motion = -1;  // modal G0..G3
  Plane plane = Plane::kXY;
  double unit = 1e-3;  // G21: mm
  bool incremental = false;
  std::optional<double> feed;  // [m/s]
  std::istringstream in(program);
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    std::vector<Word> ws = words(text, line);
    if (!ws.empty() && ws.front().letter == 'N') ws.erase(ws.begin());
    std::optional<double> axis[3];
    std::optional<double> center[3];
    std::optional<double> radius;
    int motion_column = 1;
    for (const Word& w : ws) {
      switch (w.letter) {
        case 'G': {
          const int g = static_cast<int>(std::lround(w.value));
          if (std::abs(w.value - g) > 1e-9)
            throw GcodeError(line, w.column, "unsupported G code G" + std::to_string(w.value));
          if (g >= 0 && g <= 3) {
            motion = g;
            motion_column = w.column;
          } else if (g >= 17 && g <= 19) {
            plane = planeOf(g);
          } else if (g == 20 || g == 21) {
            unit = g == 20 ? 0.0254 : 1e-3;
          } else if (g == 90 || g == 91) {
            incremental = g == 91;
          } else {
            throw GcodeError(line, w.column,
                             "unsupported G code G" + std::to_string(g) +
                                 " (supported: G0 G1 G2 G3 G17 G18 G19 G20 G21 G90 G91)");
          }
          break;
        }
        case 'X':
        case 'Y':
        case 'Z':
          axis[w.letter - 'X'] = w.value;
          break;
        case 'I':
        case 'J':
        case 'K':
          center[w.letter - 'I'] = w.value;
          break;
        case 'R':
          radius = w.value;
          break;
        case 'F':
          if (!(w.value > 0.0)) throw GcodeError(line, w.column, "F must be > 0");
          break;
        case 'N':
          throw GcodeError(line, w.column, "a line number N must come first");
        default:
          throw GcodeError(
              line, w.column,
              std::string("unknown word '") + w.letter + "' (supported: G X Y Z I J K R F N)");
      }
    }
    // F applies with the unit in force after this line's G20/G21.
    for (const Word& w : ws)
      if (w.letter == 'F') feed = w.value * unit / 60.0;
    const bool has_axis = axis[0] || axis[1] || axis[2];
    const bool has_arc_words = center[0] || center[1] || center[2] || radius;
    if (!has_axis && !has_arc_words) continue;  // modal settings only
    if (motion < 0)
      throw GcodeError(line, ws.front().column,
                       "a coordinate without a motion mode (G0, G1, G2 or G3) in force");
    Eigen::Vector3d target = position;
    for (int i = 0; i < 3; ++i)
      if (axis[i]) target[i] = incremental ? position[i] + *axis[i] * unit : *axis[i] * unit;
    if (motion <= 1) {
      if (has_arc_words)
        throw GcodeError(line, motion_column, "I, J, K or R given for a straight move (G0/G1)");
      if (motion == 1 && !feed)
        throw GcodeError(line, motion_column, "G1 without a feed rate: give F");
      if ((target - position).norm() == 0.0) continue;
      moves.push_back(GcodeMove{Segment::line(position, target),
                                motion == 0 ? options.rapid_feed : *feed, motion == 0, line});
      position = target;
      continue;
    }
    if (!feed)
      throw GcodeError(line, motion_column,
                       "G" + std::to_string(motion) + " without a feed rate: give F");
    int a = 0;
    int b = 1;
    planeAxes(plane, &a, &b);
    const int normal = 3 - a - b;
    if (target[normal] != position[normal])
      throw GcodeError(line, motion_column,
                       "helical arcs (a move along the plane's normal) are not supported");
    const bool ccw = motion == 3;
    Eigen::Vector3d c = position;
    if (radius) {
      if (center[0] || center[1] || center[2])
        throw GcodeError(line, motion_column, "give either R or I/J/K, not both");
      const double r = std::abs(*radius) * unit;
      const Eigen::Vector2d p0(position[a], position[b]);
      const Eigen::Vector2d p1(target[a], target[b]);
      const double chord = (p1 - p0).norm();
      if (chord == 0.0)
        throw GcodeError(line, motion_column, "R form cannot describe a full circle: use I/J/K");
      if (chord > 2.0 * r + options.radius_tolerance)
        throw GcodeError(line, motion_column,
                         "arc radius R is smaller than half the distance to the end point");
      const double h = std::sqrt(std::max(0.0, r * r - chord * chord / 4.0));
      const Eigen::Vector2d mid = (p0 + p1) / 2.0;
      const Eigen::Vector2d perp = Eigen::Vector2d(-(p1 - p0).y(), (p1 - p0).x()) / chord;
      // Centre on the left of the chord for a CCW arc up to 180 deg; R < 0 asks for the long arc.
      const double side = (ccw ? 1.0 : -1.0) * (*radius > 0.0 ? 1.0 : -1.0);
      const Eigen::Vector2d cc = mid + side * h * perp;
      c[a] = cc.x();
      c[b] = cc.y();
    } else {
      const char names[3] = {'I', 'J', 'K'};
      if (!center[a] && !center[b])
        throw GcodeError(
            line, motion_column,
            std::string("arc without a centre: give ") + names[a] + "/" + names[b] + " or R");
      if (center[normal])
        throw GcodeError(line, motion_column,
                         std::string(1, names[normal]) + " is not in the arc's plane");
      c[a] = position[a] + center[a].value_or(0.0) * unit;
      c[b] = position[b] + center[b].value_or(0.0) * unit;
    }
    const double r0 = (position - c).norm();
    const double r1 = (target - c).norm();
    if (std::abs(r0 - r1) > options.radius_tolerance) {
      std::ostringstream msg;
      msg << "inconsistent arc: the start is " << r0 * 1e3 << " mm and the end " << r1 * 1e3
          << " mm from the centre";
      throw GcodeError(line, motion_column, msg.str());
    }
    // Sweep from the start to the end angle in the direction of travel; same point: full circle.
    const double t0 = std::atan2(position[b] - c[b], position[a] - c[a]);
    const double t1 = std::atan2(target[b] - c[b], target[a] - c[a]);
    double sweep = ccw ? t1 - t0 : t0 - t1;
    while (sweep <= 1e-12) sweep += 2.0 * M_PI;
    try {
      moves.push_back(
          GcodeMove{Segment::arc(position, c, sweep, ccw, plane, target), *feed, false, line});
    } catch (const DesignError& e) {
      throw GcodeError(line, motion_column, e.what());
    }
    position = target;
  }
  return moves;
}

}  // namespace pmfbc_motion
