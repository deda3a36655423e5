// The planner's figures (not a test), as a markdown table on stdout: paths the way CAM posts them,
// planned under G61.1 (exact stop) and G64 P Q with config/dyna1007.yaml's limits at 1 kHz. For
// each: the machining time of both and against the ideal (the path at its feed, no stop), the
// reference's largest deviation from the programmed path and from the true curve it stands for,
// the corner blends and merged runs, the peak axis acceleration and jerk vector of the samples;
// then the planning rate of long programs and the monitor's cost per cycle on them, and long
// program files read and planned as they run (program_stream.hpp): the time to the first plan,
// the planning rate and the process's peak memory, each size in a process of its own.
//
//   trajectory_bench CONFIG
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iomanip>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "pmfbc_motion/config/trajectory_config.hpp"
#include "pmfbc_motion/metrics/contour_metrics.hpp"
#include "pmfbc_motion/path/trajectory.hpp"
#include "pmfbc_motion/program/program_stream.hpp"

using namespace pmfbc_motion;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::size_t kWindow = 4000;  // segments per plan of a long program

Eigen::Vector3d posted(const Eigen::Vector3d& p) {  // 4 decimals in mm
  return (p * 1e7).array().round() / 1e7;
}

std::vector<Segment> polyline(const std::vector<Eigen::Vector3d>& points) {
  std::vector<Segment> out;
  for (std::size_t i = 0; i + 1 < points.size(); ++i)
    out.push_back(Segment::line(posted(points[i]), posted(points[i + 1])));
  return out;
}

std::vector<Eigen::Vector3d> polygon(double radius, int sides, int turns = 1) {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i <= sides * turns; ++i) {
    const double a = 2.0 * kPi * i / sides;
    p.emplace_back(radius * std::cos(a), radius * std::sin(a), 0.0);
  }
  return p;
}

struct Case {
  std::string name;
  std::vector<Segment> path;
  double feed;       // [m/s]
  double tolerance;  // [m] G64 P (= Q)
  // The true curve's distance from a point, where the path stands for one (else none).
  std::function<double(const Eigen::Vector3d&)> truth;
};

// The process's peak resident memory [MiB] (VmHWM).
double peakMemory() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmHWM:") {
      double kib = 0.0;
      status >> kib;
      return kib / 1024.0;
    }
    status.ignore(1 << 20, '\n');
  }
  return -1.0;
}

// The spiral of 0.1 mm chords as a program file of n lines under G64 P0.001.
std::string spiralProgram(std::size_t n) {
  const std::string path = "/tmp/pmfbc_trajectory_bench_" + std::to_string(n) + ".ngc";
  std::ofstream out(path);
  out << std::fixed << std::setprecision(4) << "G21 G90 G17 G64 P0.001\nG1 F5000 X30 Y0\n";
  for (std::size_t i = 1; i <= n; ++i) {
    const double a = 1e-4 * static_cast<double>(i) / 0.03;
    const double r = 30.0 + 1e-4 * static_cast<double>(i);
    out << 'X' << r * std::cos(a) << " Y" << r * std::sin(a) << '\n';
  }
  out << "M2\n";
  return path;
}

// The spiral's point i (its chords are 0.1 mm), as posted.
Eigen::Vector3d spiralPoint(std::size_t i) {
  const double a = 1e-4 * static_cast<double>(i) / 0.03;
  const double r = 0.03 + 1e-7 * static_cast<double>(i);
  return posted(Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0.0));
}

// Plans of the spiral's n chords under G64 P0.001, its segments made as the plans need them.
std::function<std::shared_ptr<const Trajectory>(const TrajectoryRunner::NextPlan&)> spiralPlans(
    PathStream& path, std::size_t n, double feed) {
  auto made = std::make_shared<std::size_t>(0);
  return [&path, n, feed, made](const TrajectoryRunner::NextPlan& start) {
    const SegmentMode g64{PathMode::kContinuous, 1e-6, 1e-6};
    for (;;) {
      if (auto t = path.plan(start)) return t;
      for (; *made < n && path.pushed() < path.needs(start.segment); ++*made)
        path.push(Segment::line(spiralPoint(*made), spiralPoint(*made + 1)), feed, 0.0, g64);
      if (*made == n && !path.finished()) path.finish(0.0);
    }
  };
}

// Runs `row` in a child process, so that the peak memory it reports is its own.
void inChild(const std::function<void()>& row) {
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid != 0) {
    int status = 0;
    waitpid(pid, &status, 0);
    return;
  }
  row();
  std::fflush(stdout);
  _exit(0);
}

// Takes the plans as a runner would (from each plan's cut, or from its end at rest where it has
// none) and prints the row: the time to the first plan and to the last, the rate, the plans, the
// most segments held and the peak memory added.
void chainRow(
    const char* what, std::size_t n, const PathStream& path,
    const std::function<std::shared_ptr<const Trajectory>(const TrajectoryRunner::NextPlan&)>&
        plan_from) {
  const double before = peakMemory();
  const auto t0 = std::chrono::steady_clock::now();
  std::shared_ptr<const Trajectory> plan = plan_from(TrajectoryRunner::NextPlan{0, 0.0, 0.0});
  const double first = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::size_t base = 0, plans = 1, held = path.held();
  std::size_t uncut = 0;  // plans that stop at their end (no joint final in the window)
  while (plan->more()) {
    const auto& cut = plan->cut();
    uncut += cut ? 0 : 1;
    const TrajectoryRunner::NextPlan next =
        cut ? TrajectoryRunner::NextPlan{base + cut->segment, cut->speed, cut->trim}
            : TrajectoryRunner::NextPlan{base + plan->segments().size(), 0.0, 0.0};
    base = next.segment;
    plan = plan_from(next);
    ++plans;
    held = std::max(held, path.held());
  }
  const double all = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("| %s | %zu | %.3f | %.2f | %.0f | %zu (%zu stop) | %zu | %.1f |\n", what, n, first,
              all, static_cast<double>(n) / all, plans, uncut, held, peakMemory() - before);
}

// As CAM posts a contour: lines meeting arcs at corners of 6 deg, arcs meeting arcs at corners
// of 5 deg and in S-bends (tangent, the curvature reverses), six times round.
std::vector<Segment> arcsAndCorners() {
  std::vector<Segment> path;
  Eigen::Vector3d at = Eigen::Vector3d::Zero();
  double h = 0.0;
  const auto arc = [&](double turn, double r, double sweep, bool ccw) {
    const double d = h + turn;
    const Eigen::Vector3d left(-std::sin(d), std::cos(d), 0.0);
    path.push_back(Segment::arc(at, at + (ccw ? r : -r) * left, sweep, ccw, Plane::kXY));
  };
  for (int i = 0; i < 6; ++i) {
    path.push_back(
        Segment::line(at, at + 0.004 * Eigen::Vector3d(std::cos(h + 0.1), std::sin(h + 0.1), 0)));
    for (const auto& [turn, r, sweep, ccw] :
         {std::tuple{0.1, 0.008, 0.5, true}, {0.0, 0.004, 0.4, false}, {-0.08, 0.006, 0.6, true}}) {
      at = path.back().end();
      const Eigen::Vector3d t = path.back().tangent(path.back().length());
      h = std::atan2(t.y(), t.x());
      arc(turn, r, sweep, ccw);
    }
    at = path.back().end();
    const Eigen::Vector3d t = path.back().tangent(path.back().length());
    h = std::atan2(t.y(), t.x());
  }
  return path;
}

struct Figures {
  double time, deviation, truth, acceleration, jerk;
};

Figures measure(const Trajectory& tr, const Case& c) {
  Figures f{tr.duration(), 0.0, 0.0, 0.0, 0.0};
  std::vector<Eigen::Vector3d> p;
  const auto n = static_cast<std::int64_t>(tr.cycles());
  for (std::int64_t k = -3; k < n + 3; ++k) p.push_back(tr.at(k));
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (k % 5 == 0) f.deviation = std::max(f.deviation, distanceToPath(c.path, p[k]));
    if (c.truth) f.truth = std::max(f.truth, c.truth(p[k]));
    if (k < 3) continue;
    const double ts = tr.sampleTime();
    f.acceleration = std::max(f.acceleration,
                              (p[k] - 2.0 * p[k - 1] + p[k - 2]).cwiseAbs().maxCoeff() / (ts * ts));
    f.jerk = std::max(f.jerk,
                      (p[k] - 3.0 * p[k - 1] + 3.0 * p[k - 2] - p[k - 3]).norm() / (ts * ts * ts));
  }
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: trajectory_bench CONFIG\n");
    return 2;
  }
  const TrajectoryConfig cfg = loadTrajectoryConfig(argv[1]);
  const double f5000 = 5.0 / 60.0;
  std::vector<Case> cases;
  const auto circle = [](double r) {
    return [r](const Eigen::Vector3d& p) { return std::abs(std::hypot(p.x(), p.y()) - r); };
  };
  cases.push_back({"30 mm circle as 1,885 chords of 0.1 mm, F5000", polyline(polygon(0.03, 1885)),
                   f5000, 1e-6, circle(0.03)});
  cases.push_back({"the same circle, one G3 arc, F5000",
                   {Segment::arc(Eigen::Vector3d(0.03, 0, 0), Eigen::Vector3d::Zero(), 2.0 * kPi,
                                 true, Plane::kXY)},
                   f5000,
                   1e-6,
                   circle(0.03)});
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i <= 1000; ++i) line.emplace_back(2.5e-5 * i, 1.5e-5 * i, 0.0);
  cases.push_back({"1,000 collinear lines of 0.029 mm, F3000", polyline(line), 0.05, 1e-6, {}});
  cases.push_back({"10 mm square, F3000",
                   polyline({{0, 0, 0}, {0.01, 0, 0}, {0.01, 0.01, 0}, {0, 0.01, 0}, {0, 0, 0}}),
                   0.05,
                   1e-5,
                   {}});
  std::vector<Eigen::Vector3d> zigzag;
  for (int i = 0; i <= 20; ++i) zigzag.emplace_back(1e-3 * i, (i % 2) * 1e-3, 0.0);
  cases.push_back({"zig-zag, 20 teeth of 1 mm at 90 deg, F3000", polyline(zigzag), 0.05, 1e-5, {}});
  std::vector<Eigen::Vector3d> star;
  for (int i = 0; i <= 5; ++i) {
    const double a = 4.0 * kPi * i / 5.0;
    star.emplace_back(0.01 * std::cos(a), 0.01 * std::sin(a), 0.0);
  }
  cases.push_back({"five-point star, 10 mm, F3000", polyline(star), 0.05, 1e-5, {}});
  cases.push_back({"20 mm circle as a 36-gon (10 deg turns), F3000",
                   polyline(polygon(0.02, 36)),
                   0.05,
                   1e-5,
                   {}});
  cases.push_back({"20 mm circle as a 360-gon (1 deg turns), F3000",
                   polyline(polygon(0.02, 360)),
                   0.05,
                   1e-5,
                   {}});
  cases.push_back(
      {"lines and arcs at 5-6 deg corners and S-bends, F5000", arcsAndCorners(), f5000, 1e-5, {}});

  std::printf(
      "| path | segments | G64 P [mm] | ideal [s] | G61.1 [s] | G64 [s] | G64 / ideal | pieces "
      "(blends) | from rest | deviation from the program [um] | from the true curve [um] | peak "
      "axis acceleration [m/s^2] | peak jerk [m/s^3] |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Case& c : cases) {
    const std::size_t n = c.path.size();
    const std::vector<double> feeds(n, c.feed);
    double ideal = 0.0;
    for (const Segment& s : c.path) ideal += s.length() / c.feed;
    const Trajectory exact(c.path, feeds, cfg.limits, cfg.sample_time);
    const std::vector<SegmentMode> modes(
        n, SegmentMode{PathMode::kContinuous, c.tolerance, c.tolerance});
    const Trajectory g64(c.path, feeds, cfg.limits, cfg.sample_time, {}, modes);
    std::size_t blends = 0;
    for (const PathPiece& p : g64.pieces()) blends += p.segment.isBlend() ? 1 : 0;
    const Figures f = measure(g64, c);
    char truth[32] = "";
    if (c.truth) std::snprintf(truth, sizeof truth, "%.3f", f.truth * 1e6);
    std::printf(
        "| %s | %zu | %g | %.3f | %.3f | %.3f | %.3f | %zu (%zu) | %zu | %.3f | %s | %.3f | %.1f "
        "|\n",
        c.name.c_str(), n, c.tolerance * 1e3, ideal, exact.duration(), f.time, f.time / ideal,
        g64.pieces().size(), blends, g64.stops(), f.deviation * 1e6, truth, f.acceleration, f.jerk);
  }

  std::printf(
      "\n| long program | segments | planned in [s] | segments/s | monitor's index built in [s] | "
      "monitor per cycle [us] |\n|---|---|---|---|---|---|\n");
  for (const std::size_t n : {std::size_t{100000}, std::size_t{1000000}}) {
    // A spiral of 0.1 mm chords (turns of about 0.2 deg) under G64 P0.001: every run merged and
    // every joint planned.
    std::vector<Eigen::Vector3d> points;
    for (std::size_t i = 0; i <= n; ++i) {
      const double a = 1e-4 * static_cast<double>(i) / 0.03;
      const double r = 0.03 + 1e-7 * static_cast<double>(i);
      points.emplace_back(r * std::cos(a), r * std::sin(a), 0.0);
    }
    const std::vector<Segment> path = polyline(points);
    const std::vector<double> feeds(path.size(), f5000);
    const std::vector<SegmentMode> modes(path.size(),
                                         SegmentMode{PathMode::kContinuous, 1e-6, 1e-6});
    const auto t0 = std::chrono::steady_clock::now();
    const Trajectory tr(path, feeds, cfg.limits, cfg.sample_time, {}, modes);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // The monitor: its index over the programmed segments, then the contour error of 20,000
    // cycles spread over the run (the axes 1.4 um off the reference).
    const auto t1 = std::chrono::steady_clock::now();
    ContourMetrics metrics(path);
    const auto t2 = std::chrono::steady_clock::now();
    constexpr int kCycles = 20000;
    const auto last = static_cast<std::int64_t>(tr.cycles()) - 1;
    for (int k = 0; k < kCycles; ++k) {
      const Eigen::Vector3d r = tr.at(last * k / kCycles);
      metrics.add(r, r + Eigen::Vector3d(1e-6, -1e-6, 0.0));
    }
    const auto t3 = std::chrono::steady_clock::now();
    std::printf(
        "| spiral of 0.1 mm chords, G64 P0.001 (%zu pieces) | %zu | %.3f | %.0f | %.3f | %.2f |\n",
        tr.pieces().size(), path.size(), s, static_cast<double>(path.size()) / s,
        std::chrono::duration<double>(t2 - t1).count(),
        std::chrono::duration<double>(t3 - t2).count() / kCycles * 1e6);
  }

  std::printf(
      "\n| long program, planned in windows of %zu segments as it runs | segments | first plan in "
      "[s] | all planned in [s] | segments/s | plans | segments held (most) | peak memory added "
      "[MiB] |\n"
      "|---|---|---|---|---|---|---|---|\n",
      kWindow);
  for (const std::size_t n : {std::size_t{100000}, std::size_t{1000000}}) {
    // The planner alone.
    inChild([&] {
      PathStream path(cfg.limits, cfg.sample_time, kWindow);
      chainRow("spiral of 0.1 mm chords, G64 P0.001: planned (segments in memory)", n, path,
               spiralPlans(path, n, f5000));
    });
    // The same with the monitor's path, in parts as the generator sends it (one per plan, the
    // latest 16,000 segments kept), and a contour error per planned segment.
    inChild([&] {
      PathStream path(cfg.limits, cfg.sample_time, kWindow);
      const auto plans = spiralPlans(path, n, f5000);
      std::size_t sent = 0;
      std::unique_ptr<ContourMetrics> monitor;
      chainRow("the same, and the monitor's path in parts", n, path,
               [&](const TrajectoryRunner::NextPlan& start) {
                 auto t = plans(start);
                 const std::vector<Segment>& s = t->segments();
                 const std::vector<Segment> part(
                     s.begin() + static_cast<std::ptrdiff_t>(sent - start.segment), s.end());
                 if (!monitor)
                   monitor = std::make_unique<ContourMetrics>(part);
                 else
                   monitor->extend(part, {}, 16000);
                 sent = start.segment + s.size();
                 for (const Segment& seg : part) {
                   const Eigen::Vector3d p = seg.point(0.5 * seg.length());
                   monitor->add(p, p + Eigen::Vector3d(1e-6, -1e-6, 0.0));
                 }
                 return t;
               });
    });
    // The program file through the interpreter.
    const std::string file = spiralProgram(n);
    inChild([&] {
      InterpreterOptions interpreter;
      interpreter.interpreter = PMFBC_RS274;
      ProgramOptions options;
      options.start = Eigen::Vector3d(0.03, 0.0, 0.0);
      PathStream path(cfg.limits, cfg.sample_time, kWindow);
      std::unique_ptr<ProgramStream> program;
      chainRow("the same as a program file: read and planned", n, path,
               [&](const TrajectoryRunner::NextPlan& start) {
                 if (!program)
                   program = std::make_unique<ProgramStream>(file, options, interpreter, path);
                 auto t = program->plan(start);
                 program->take();  // the lines and events, as the generator takes them
                 return t;
               });
    });
    std::remove(file.c_str());
  }
  return 0;
}
