// cell_run: runs contours on the cell and prints their reports, the way an operator would from the
// command line: for every case of ~cases it selects the case (designer/select_case), waits until
// every block has switched to it, and runs every contour of ~contours through trajectory/run,
// waiting for each one's report (names in the node's namespace: the cell's). A line is followed by
// the same line back (not reported), so a series of runs stays where it began. Exits 0 when every
// report is complete, 1 otherwise; with required="true" in a launch file it ends the launch.
// A program's M0/M1 is resumed at once (a headless run has nobody to press the button: the line is
// printed), and a program running longer than 5 s of wall time prints its progress every 5 s.
//
// Parameters: ~cases (list of strings, [vi]); ~contours (list of "circle:<feed mm/min>" or
// "line:<feed mm/min>", [circle:5000]): the paper's 30 mm circle (counter-clockwise from the 0 deg
// point) and 100 mm line at 45 deg; ~csv (string, "": append one row per report: case, contour,
// feed_mm_min, contour_rms_mm, contour_max_mm, tracking_rms_mm, roundness_mm,
// circular_deviation_mm, tracking_max_mm, samples, contour_id, beyond_tolerance_max_mm; a header
// first when the file is new); ~timeout (double, 600 s wall per contour); ~ignore_axes (string, "":
// a program's axis letters to leave out of its path, e.g. Z on the two-axis cell).
#include <pmfbc_motion/BridgeStatus.h>
#include <pmfbc_motion/CellDesignCoefficients.h>
#include <pmfbc_motion/ContourReport.h>
#include <pmfbc_motion/PartProgramEvent.h>
#include <pmfbc_motion/ProgramProgress.h>
#include <pmfbc_motion/RunContour.h>
#include <pmfbc_motion/SelectCase.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "../ros/typed_param.hpp"

namespace pmfbc_motion {
namespace {

struct Contour {
  std::string name;
  double feed;       // [m/s]; the program's own for gcode
  std::string file;  // gcode: the program, a file of the generator's program_dirs
};

Contour parseContour(const std::string& text) {
  const std::size_t colon = text.find(':');
  Contour c{text.substr(0, colon), 0.0, ""};
  if (c.name == "gcode" && colon != std::string::npos && colon + 1 < text.size()) {
    c.file = text.substr(colon + 1);
    return c;
  }
  if (colon == std::string::npos || (c.name != "circle" && c.name != "line"))
    throw std::invalid_argument(
        "~contours: expected circle:<mm/min>, line:<mm/min> or gcode:<file>, got '" + text + "'");
  try {
    c.feed = std::stod(text.substr(colon + 1)) / 6e4;
  } catch (const std::exception&) {
    c.feed = 0.0;
  }
  if (!(c.feed > 0.0) || !std::isfinite(c.feed))
    throw std::invalid_argument("~contours: the feed of '" + text + "' must be > 0 mm/min");
  return c;
}

// A list parameter, also given as one string "a, b" or "[a, b]" (as rosrun _name:=... passes it).
std::vector<std::string> listParam(const ros::NodeHandle& pnh, const std::string& name,
                                   const std::vector<std::string>& fallback) {
  std::vector<std::string> list;
  if (pnh.getParam(name, list)) return list;
  std::string text;
  if (!pnh.getParam(name, text)) return fallback;
  std::string item;
  for (char ch : text + ",") {
    if (ch == ',') {
      if (!item.empty()) list.push_back(item);
      item.clear();
    } else if (ch != '[' && ch != ']' && ch != ' ' && ch != '\'' && ch != '"') {
      item += ch;
    }
  }
  if (list.empty())
    throw std::invalid_argument(pnh.resolveName(name) + ": expected a list, got '" + text + "'");
  return list;
}

class CellRun {
 public:
  CellRun() : pnh_("~") {
    cases_ = listParam(pnh_, "cases", {"vi"});
    for (const std::string& c : listParam(pnh_, "contours", {"circle:5000"}))
      contours_.push_back(parseContour(c));
    typedParam(pnh_, "csv", csv_, "");
    typedParam(pnh_, "timeout", timeout_, 600.0);
    typedParam(pnh_, "ignore_axes", ignore_axes_, "");
    subs_.push_back(nh_.subscribe<ContourReport>(
        "report", 10, [this](const ContourReport::ConstPtr& m) { reports_[m->contour_id] = *m; }));
    // The cycle from the bridge's status (every 100 cycles, ~status_rate): a per-cycle topic would
    // cost the bridge a TCP send every cycle.
    subs_.push_back(
        nh_.subscribe<BridgeStatus>("bridge_status", 10, [this](const BridgeStatus::ConstPtr& m) {
          status_ = *m;
          cycle_ = m->cycle;
        }));
    subs_.push_back(nh_.subscribe<CellDesignCoefficients>(
        "design", 10, [this](const CellDesignCoefficients::ConstPtr& m) {
          designs_[m->design_id] = *m;
          in_force_ = m->design_id;
        }));
    subs_.push_back(nh_.subscribe<ProgramProgress>(
        "trajectory/progress", 10, [this](const ProgramProgress::ConstPtr& m) { progress_ = *m; }));
    subs_.push_back(nh_.subscribe<PartProgramEvent>(
        "trajectory/program_events", 100, [this](const PartProgramEvent::ConstPtr& m) {
          if (m->kind != PartProgramEvent::PAUSE) return;
          std_srvs::Trigger t;
          const bool ok = ros::service::call("trajectory/resume", t) && t.response.success;
          std::printf("cell_run: line %u: %s: %s\n", m->line, m->text.c_str(),
                      ok ? "resumed (a headless run does not wait)" : t.response.message.c_str());
          std::fflush(stdout);
        }));
  }

  bool run() {
    if (!spinUntil([&] { return status_.state == "running" && cycle_ > 0 && in_force_ != 0; },
                   60.0)) {
      ROS_ERROR("cell_run: the cell is not running (bridge: '%s' %s)", status_.state.c_str(),
                status_.reason.c_str());
      return false;
    }
    for (const std::string& c : cases_) {
      if (!select(c)) return false;
      for (const Contour& contour : contours_) {
        if (!runOne(c, contour, true)) return false;
        if (contour.name == "line" && !runOne(c, Contour{"line back", 5.0 / 60.0, ""}, false))
          return false;
      }
    }
    return true;
  }

 private:
  template <typename Done>
  bool spinUntil(Done done, double timeout) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
    while (!done()) {
      if (ros::WallTime::now() > end || !ros::ok()) return false;
      ros::spinOnce();
      ros::WallDuration(0.002).sleep();
    }
    return true;
  }

  bool select(const std::string& name) {
    if (designs_.count(in_force_) && designs_[in_force_].case_name == name) return true;
    SelectCase s;
    s.request.case_name = name;
    if (!ros::service::call("designer/select_case", s) || !s.response.success) {
      ROS_ERROR("cell_run: case %s: %s", name.c_str(), s.response.message.c_str());
      return false;
    }
    const std::uint32_t id = s.response.design_id;
    // Every block has switched once the cycle is past the switch and the blend.
    const bool ok = spinUntil(
        [&] {
          return designs_.count(id) &&
                 cycle_ > designs_[id].switch_cycle + designs_[id].blend_cycles + 50;
        },
        60.0);
    if (!ok) ROS_ERROR("cell_run: case %s (design %u) never came into force", name.c_str(), id);
    return ok;
  }

  bool runOne(const std::string& case_name, const Contour& c, bool report) {
    RunContour r;
    r.request.contour = c.name == "circle" ? "circle" : c.name == "gcode" ? "gcode" : "line";
    r.request.file = c.file;
    r.request.ignore_axes = ignore_axes_;
    r.request.feed = c.feed;
    r.request.radius = 0.03;
    r.request.length = 0.1;
    r.request.angle = c.name == "line back" ? 5.0 * M_PI / 4.0 : M_PI / 4.0;
    if (!ros::service::call("trajectory/run", r) || !r.response.success) {
      ROS_ERROR("cell_run: %s refused: %s", c.name.c_str(), r.response.message.c_str());
      return false;
    }
    const std::uint32_t id = r.response.contour_id;
    ros::WallTime shown = ros::WallTime::now();
    const auto reported = [&] {
      if (reports_.count(id) > 0) return true;
      if (ros::WallTime::now() - shown > ros::WallDuration(5.0) && progress_.contour_id == id) {
        shown = ros::WallTime::now();
        std::printf("cell_run: %s: line %u, %.1f %% done, %.1f s of machine time left%s\n",
                    progress_.name.c_str(), progress_.line, 100.0 * progress_.done,
                    progress_.time_left, progress_.paused ? " (paused)" : "");
        std::fflush(stdout);
      }
      return false;
    };
    if (!spinUntil(reported, timeout_)) {
      ROS_ERROR("cell_run: no report for contour %u within %.0f s", id, timeout_);
      return false;
    }
    const ContourReport& rep = reports_[id];
    if (rep.status != "complete") {
      ROS_ERROR("cell_run: contour %u %s: %s (bridge: %s)", id, c.name.c_str(), rep.status.c_str(),
                status_.reason.c_str());
      return false;
    }
    if (!report) return true;
    const double feed = c.name == "gcode" ? rep.feed : c.feed;  // a program's: the report's
    if (c.name == "gcode" && r.response.streamed)
      std::printf("case %-3s gcode  %s: read and planned as it runs, reported cycles %lu-%lu\n",
                  case_name.c_str(), c.file.c_str(), static_cast<unsigned long>(rep.start_cycle),
                  static_cast<unsigned long>(rep.end_cycle));
    else if (c.name == "gcode")
      std::printf("case %-3s gcode  %s: %.2f s at 100 %%, %lu cycles\n", case_name.c_str(),
                  c.file.c_str(), r.response.duration,
                  static_cast<unsigned long>(r.response.end_cycle - r.response.start_cycle + 1));
    char round[120] = "";  // a full circle's figures only
    if (rep.circle)
      std::snprintf(round, sizeof(round), "; roundness %.4f mm; circular deviation %.4f mm",
                    rep.roundness * 1e3, rep.circular_deviation * 1e3);
    std::printf(
        "case %-3s %-6s %5.0f mm/min: contour RMS %.4f mm, max %.4f mm; tracking RMS %.4f mm%s "
        "(%lu samples)\n",
        case_name.c_str(), c.name.c_str(), feed * 6e4, rep.contour_rms * 1e3, rep.contour_max * 1e3,
        rep.tracking_rms * 1e3, round, static_cast<unsigned long>(rep.samples));
    std::fflush(stdout);
    if (!csv_.empty()) {
      const bool fresh = !std::ifstream(csv_).good();
      std::ofstream out(csv_, std::ios::app);
      if (fresh)
        out << "case,contour,feed_mm_min,contour_rms_mm,contour_max_mm,tracking_rms_mm,"
               "roundness_mm,circular_deviation_mm,tracking_max_mm,samples,contour_id,"
               "beyond_tolerance_max_mm\n";
      char row[400];
      std::snprintf(row, sizeof(row), "%s,%s,%.0f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%lu,%u,%.6f\n",
                    case_name.c_str(), c.name.c_str(), feed * 6e4, rep.contour_rms * 1e3,
                    rep.contour_max * 1e3, rep.tracking_rms * 1e3,
                    rep.circle ? rep.roundness * 1e3 : 0.0,
                    rep.circle ? rep.circular_deviation * 1e3 : 0.0, rep.tracking_max * 1e3,
                    static_cast<unsigned long>(rep.samples), id, rep.beyond_tolerance_max * 1e3);
      out << row;
      if (!out) ROS_ERROR("cell_run: ~csv: cannot write %s", csv_.c_str());
    }
    return true;
  }

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;
  std::vector<std::string> cases_;
  std::vector<Contour> contours_;
  std::string csv_;
  double timeout_ = 600.0;
  std::vector<ros::Subscriber> subs_;
  std::map<std::uint32_t, ContourReport> reports_;
  ProgramProgress progress_;
  std::string ignore_axes_;
  std::map<std::uint32_t, CellDesignCoefficients> designs_;
  std::uint32_t in_force_ = 0;
  std::uint64_t cycle_ = 0;
  BridgeStatus status_;
};

}  // namespace
}  // namespace pmfbc_motion

int main(int argc, char** argv) {
  ros::init(argc, argv, "cell_run");
  // Held across the try: when the last NodeHandle goes, roscpp shuts down and its logging with
  // it, and the fatal line naming the bad parameter would not be printed.
  ros::NodeHandle keep_node;
  try {
    pmfbc_motion::CellRun run;
    const bool ok = run.run();
    ros::shutdown();
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    ROS_FATAL("cell_run: %s", e.what());
    return 1;
  }
}
