#include <cctype>
#include <cmath>
#include <cstring>
#include <sstream>

#include "pmfbc_motion/design/design_error.hpp"
#include "pmfbc_motion/program/part_program.hpp"

namespace pmfbc_motion {

ProgramError::ProgramError(const std::string& file, int line, const std::string& why)
    : std::runtime_error(file + (line > 0 ? " line " + std::to_string(line) : "") + ": " + why),
      line_(line) {}

namespace {

constexpr const char* kLetters = "XYZABCUVW";
constexpr double kSame = 1e-9;   // [m, deg] an axis this close to where it was has not moved
constexpr int kMaxTurns = 1000;  // G2/G3 P: more turns than any part needs
constexpr std::size_t kMaxFiles = 10000;  // subroutine files of one program

struct Pose9 {
  double v[9] = {};
};

class Reader {
 public:
  explicit Reader(const ProgramOptions& o) : options_(o) {
    if (!(o.path_mode.tolerance >= 0.0) || !std::isfinite(o.path_mode.tolerance) ||
        !(o.path_mode.naivecam_tolerance >= 0.0) || !std::isfinite(o.path_mode.naivecam_tolerance))
      throw ProgramError(o.label, 0, "the default path tolerance must be finite and >= 0 m");
    mode_ = o.path_mode.path;
    tolerance_ = o.path_mode.tolerance;
    naivecam_ = o.path_mode.naivecam_tolerance;
    for (int i = 0; i < 3; ++i) here_.v[i] = o.start[i];
    at_ = o.start;
    for (char c : o.ignore_axes) {
      const char u = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      const char* at = std::strchr(kLetters, u);
      if (!at || u == '\0')
        throw ProgramError(
            o.label, 0,
            std::string("ignore_axes: '") + c + "' is not an axis letter (X Y Z A B C U V W)");
      ignored_[at - kLetters] = true;
    }
    if (o.axes < 1 || o.axes > 3) throw ProgramError(o.label, 0, "the cell must have 1 to 3 axes");
    if (!(o.rapid_feed > 0.0) || !std::isfinite(o.rapid_feed))
      throw ProgramError(o.label, 0, "the rapid feed must be finite and > 0 [m/s]");
  }

  void record(const std::string& text) {
    std::istringstream in(text);
    std::string kind;
    in >> kind >> line_;
    if (!in) fail("a record that does not parse: '" + text.substr(0, 80) + "'");
    if (kind == "error") {
      throw ProgramError(options_.label, line_, rest(in));  // its text names a subroutine's file
    } else if (kind == "file") {
      const std::string name = rest(in);
      std::size_t i = 0;
      while (i < program_.files.size() && program_.files[i] != name) ++i;
      if (i == program_.files.size()) {
        if (i >= kMaxFiles) fail("more than " + std::to_string(kMaxFiles) + " subroutine files");
        program_.files.push_back(name);
      }
      file_ = static_cast<std::uint32_t>(i);
    } else if (kind == "line") {
      const Feed f = feed(in);
      const Pose9 to = pose(in);
      straight(f, to);
    } else if (kind == "arc") {
      const Feed f = feed(in);
      std::string plane;
      int turns = 0;
      in >> plane >> turns;
      const Pose9 to = pose(in);
      Eigen::Vector3d centre;
      in >> centre.x() >> centre.y() >> centre.z();
      if (!in || !centre.allFinite() || turns == 0) fail("an arc record that does not parse");
      if (std::abs(turns) > kMaxTurns)
        fail("an arc of " + std::to_string(std::abs(turns)) + " turns (at most " +
             std::to_string(kMaxTurns) + ")");
      arc(f, plane, turns, to, centre);
    } else if (kind == "mode") {
      std::string m;
      in >> m >> tolerance_ >> naivecam_;
      if (!in) fail("a mode record that does not parse");
      mode_ = m == "exact_path"   ? PathMode::kExactPath
              : m == "continuous" ? PathMode::kContinuous
                                  : PathMode::kExactStop;
      if (mode_ == PathMode::kContinuous && tolerance_ == 0.0) {  // G64 without P: the machine's
        tolerance_ = options_.path_mode.tolerance;
        naivecam_ = options_.path_mode.naivecam_tolerance;
      }
    } else if (kind == "dwell") {
      double s = 0.0;
      in >> s;
      if (!in || !(s >= 0.0) || !std::isfinite(s)) fail("G4: the dwell must be finite and >= 0 s");
      program_.events.push_back(
          {moved(), line_, ProgramEvent::kDwell, "G4 P" + number(s), s, file_});
    } else if (kind == "event") {
      std::string k;
      in >> k;
      program_.events.push_back({moved(), line_, k, rest(in), 0.0, file_});
    } else {
      fail("an unknown record '" + kind + "'");
    }
  }

  PartProgram take() { return std::move(program_); }
  // The moves and events since the last takeSoFar() (the file names so far with them).
  PartProgram takeSoFar() {
    PartProgram out;
    out.moves.swap(program_.moves);
    out.events.swap(program_.events);
    out.files = program_.files;
    taken_ += out.moves.size();
    return out;
  }
  std::size_t moved() const { return taken_ + program_.moves.size(); }

 private:
  struct Feed {
    bool rapid = false;
    bool inverse = false;
    double value = 0.0;
  };

  // The program's label, with a subroutine's file when the line is one of its.
  [[noreturn]] void fail(const std::string& why) const {
    const std::string& f = program_.files[file_];
    throw ProgramError(f.empty() ? options_.label : options_.label + " (" + f + ")", line_, why);
  }

  static std::string rest(std::istream& in) {
    std::string s;
    std::getline(in, s);
    const std::size_t b = s.find_first_not_of(' ');
    return b == std::string::npos ? "" : s.substr(b);
  }

  static std::string number(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }

  Feed feed(std::istream& in) const {
    std::string k;
    Feed f;
    in >> k >> f.value;
    f.rapid = k == "rapid";
    f.inverse = k == "inverse";
    if (!in || (k != "rapid" && k != "feed" && k != "inverse"))
      fail("a move record without its feed");
    if (!f.rapid && (!(f.value > 0.0) || !std::isfinite(f.value)))
      fail("the feed must be finite and > 0, got " + number(f.value));
    return f;
  }

  Pose9 pose(std::istream& in) const {
    Pose9 p;
    for (double& v : p.v) in >> v;
    if (!in) fail("a move record without its nine coordinates");
    for (double v : p.v)
      if (!std::isfinite(v)) fail("a coordinate that is not finite");
    return p;
  }

  // The position the path goes to: the axes the cell does not have must not move, unless ignored.
  Eigen::Vector3d target(const Pose9& to) const {
    for (int i = 0; i < 9; ++i) {
      const bool cell_axis = i < static_cast<int>(options_.axes);
      if (cell_axis || ignored_[i]) continue;
      if (std::abs(to.v[i] - here_.v[i]) > kSame) {
        std::string have;
        for (std::size_t a = 0; a < options_.axes; ++a) have += std::string(" ") + kLetters[a];
        fail(std::string("the program moves ") + kLetters[i] + ", which this cell (axes" + have +
             ") does not have; ignore_axes: " + kLetters[i] + " leaves it out");
      }
    }
    Eigen::Vector3d p = options_.start;
    for (std::size_t i = 0; i < options_.axes; ++i)
      if (!ignored_[i]) p[static_cast<Eigen::Index>(i)] = to.v[i];
    return p;
  }

  double speed(const Feed& f, double length) const {
    if (f.rapid) return options_.rapid_feed;
    if (!f.inverse) return f.value;
    return length * f.value / 60.0;  // G93: the move takes 1/F minutes
  }

  void add(Segment s, const Feed& f) {
    const double v = speed(f, s.length());
    if (!(v > 0.0) || !std::isfinite(v)) fail("the feed must be finite and > 0");
    program_.moves.push_back(
        ProgramMove{std::move(s), v, f.rapid, line_, file_, mode_, tolerance_, naivecam_});
  }

  void straight(const Feed& f, const Pose9& to) {
    const Eigen::Vector3d from = at_;
    const Eigen::Vector3d p = target(to);
    here_ = to;
    at_ = p;
    if (!((p - from).norm() > 1e-12)) return;  // (a move too long for a double: below)
    try {
      add(Segment::line(from, p), f);
    } catch (const DesignError& e) {
      fail(e.what());
    }
  }

  void arc(const Feed& f, const std::string& plane_name, int turns, const Pose9& to,
           Eigen::Vector3d centre) {
    Plane plane;
    int a, b, n;  // the in-plane axes and the normal
    if (plane_name == "XY")
      plane = Plane::kXY, a = 0, b = 1, n = 2;
    else if (plane_name == "ZX")
      plane = Plane::kZX, a = 2, b = 0, n = 1;
    else if (plane_name == "YZ")
      plane = Plane::kYZ, a = 1, b = 2, n = 0;
    else
      fail("an arc in an unknown plane '" + plane_name + "'");
    if (ignored_[a] || ignored_[b])
      fail(std::string("an arc in the ") + kLetters[a] + kLetters[b] + " plane moves " +
           (ignored_[a] ? kLetters[a] : kLetters[b]) + ", which is ignored: no path is left");
    const Eigen::Vector3d from = at_;
    const Eigen::Vector3d end = target(to);
    centre[n] = from[n];
    // A helix rises uniformly along the normal over every turn and the rest.
    const double rise = std::abs(end[n] - from[n]) > 1e-12 ? end[n] - from[n] : 0.0;
    here_ = to;
    at_ = end;
    // The centre onto the chord's perpendicular bisector, nearest to where it was programmed.
    Eigen::Vector3d chord = end - from;
    chord[n] = 0.0;
    if (chord.norm() > 1e-12) {
      Eigen::Vector3d mid = 0.5 * (from + end);
      mid[n] = from[n];
      const Eigen::Vector3d u = chord / chord.norm();
      centre -= (centre - mid).dot(u) * u;
    }
    const bool ccw = turns > 0;
    const int full_turns = std::abs(turns) - 1;
    // The sweep to the end, counter-clockwise about the normal when ccw, in (0, 2 pi].
    const double start_angle = std::atan2(from[b] - centre[b], from[a] - centre[a]);
    const double end_angle = std::atan2(end[b] - centre[b], end[a] - centre[a]);
    double sweep = ccw ? end_angle - start_angle : start_angle - end_angle;
    while (sweep <= 0.0) sweep += 2.0 * M_PI;
    while (sweep > 2.0 * M_PI) sweep -= 2.0 * M_PI;
    if (chord.norm() <= 1e-12) sweep = 2.0 * M_PI;
    const double per_radian = rise / (2.0 * M_PI * full_turns + sweep);
    try {
      Eigen::Vector3d at = from;
      Eigen::Vector3d c = centre;
      for (int t = 0; t < full_turns; ++t) {
        add(Segment::arc(at, c, 2.0 * M_PI, ccw, plane, std::nullopt, 2.0 * M_PI * per_radian), f);
        at = program_.moves.back().segment.end();
        c[n] = at[n];
      }
      add(Segment::arc(at, c, sweep, ccw, plane, end, end[n] - at[n]), f);
    } catch (const DesignError& e) {
      fail(e.what());
    }
  }

  const ProgramOptions options_;
  bool ignored_[9] = {};
  Pose9 here_;          // the last position the program commanded (every axis)
  Eigen::Vector3d at_;  // where the path is: here_ on the cell's axes
  int line_ = 0;
  std::uint32_t file_ = 0;  // of program_.files
  PathMode mode_ = PathMode::kExactStop;
  double tolerance_ = 0.0;
  double naivecam_ = 0.0;
  PartProgram program_;
  std::size_t taken_ = 0;  // moves taken by takeSoFar()
};

}  // namespace

struct CanonicalReader::Impl {
  explicit Impl(const ProgramOptions& o) : reader(o) {}
  Reader reader;
};

CanonicalReader::CanonicalReader(const ProgramOptions& options)
    : impl_(std::make_unique<Impl>(options)) {}
CanonicalReader::~CanonicalReader() = default;
void CanonicalReader::record(const std::string& text) {
  if (!text.empty()) impl_->reader.record(text);
}
PartProgram CanonicalReader::take() {
  return impl_->reader.takeSoFar();
}
std::size_t CanonicalReader::moves() const {
  return impl_->reader.moved();
}

ProgramPath programPath(const PartProgram& program) {
  ProgramPath p;
  p.dwells.assign(program.moves.size() + 1, 0.0);
  for (const ProgramMove& m : program.moves) {
    p.segments.push_back(m.segment);
    p.feeds.push_back(m.feed);
    p.modes.push_back(SegmentMode{m.mode, m.tolerance, m.naivecam_tolerance});
  }
  for (const ProgramEvent& e : program.events) {
    if (e.kind == ProgramEvent::kDwell) p.dwells[e.before_move] += e.seconds;
    if (e.before_move > 0 && e.before_move <= p.modes.size())
      p.modes[e.before_move - 1].path = PathMode::kExactStop;
  }
  return p;
}

PartProgram readCanonical(std::istream& records, const ProgramOptions& options) {
  CanonicalReader reader(options);
  std::string text;
  while (std::getline(records, text)) reader.record(text);
  return reader.take();
}

}  // namespace pmfbc_motion
