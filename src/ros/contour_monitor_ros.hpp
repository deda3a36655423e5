// The contour-error monitor: measures every contour the trajectory generator runs against its
// exact programmed path. Per cycle (when every axis's feedback of cycle k and reference of cycle k
// are in) it computes the contour error and the tracking error (ContourMetrics); at ~marker_rate
// it publishes markers for rviz; settle_cycles after the contour's last reference (or when it is
// aborted) it publishes the report and logs it as one table row.
//
//   subscribes  path (ProgrammedPath), trajectory/events (TrajectoryEvent), design
//               (CellDesignCoefficients: the case in force), <axis>/reference, <axis>/feedback
//   publishes   /diagnostics (the counters below), contour_error (ContourError, every cycle of a
//   contour), report (ContourReport,
//               latched), contour_markers (visualization_msgs/MarkerArray): namespaces
//               "programmed" (the path), "actual" (the feedback, coloured green to red by the
//               contour error, red at ~color_scale), "error_magnified" (the programmed point plus
//               ~magnification times the error: a ballbar plot), "tool" (the present position)
//   parameters  ~config (string, required: the axis names), ~settle_cycles (int, 300),
//               ~marker_rate (double, 20 Hz wall clock; 0 = none), ~magnification (double, 100;
//               read at every marker update, so `rosparam set` changes it live), ~color_scale
//               (double [m], 0 = the largest error of the contour), ~frame_id (machine),
//               ~max_marker_points (int, 4000), ~record_dir (string, "": a CSV per contour with
//               cycle, reference, actual and errors, for the plots)
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <pmfbc_motion/AxisFeedback.h>
#include <pmfbc_motion/AxisReference.h>
#include <pmfbc_motion/CellDesignCoefficients.h>
#include <pmfbc_motion/ContourReport.h>
#include <pmfbc_motion/ProgrammedPath.h>
#include <pmfbc_motion/TrajectoryEvent.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include <array>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "own_callback_queue.hpp"
#include "pmfbc_motion/control/cycle_join.hpp"
#include "pmfbc_motion/metrics/contour_metrics.hpp"

namespace pmfbc_motion {

class ContourMonitorRos {
 public:
  ContourMonitorRos(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~ContourMonitorRos();
  ContourMonitorRos(const ContourMonitorRos&) = delete;
  ContourMonitorRos& operator=(const ContourMonitorRos&) = delete;

 private:
  static constexpr std::size_t kReferenceSlots = 1024;
  // The monitor is not in the loop: in lockstep on a busy machine it may lag the cycle by many
  // cycles; a long subscriber queue makes it catch up later instead of losing samples.
  static constexpr std::uint32_t kQueue = 200000;
  // How many cycles past a contour's planned end the monitor waits for its done event.
  static constexpr std::uint64_t kEventLag = kReferenceSlots - 24;
  struct Run {
    ProgrammedPath path;       // without its segments (the metrics hold them)
    std::size_t segments = 0;  // of the program received, from its first part on
    std::unique_ptr<ContourMetrics> metrics;
    std::vector<geometry_msgs::Point> programmed;  // the path's polyline, for the markers
    std::string case_name;
    std::optional<std::uint64_t> end_cycle;  // the last cycle measured, once the contour is done
    std::uint64_t next_cycle = 0;            // the next cycle to measure
    std::vector<Eigen::Vector3d> actual;     // decimated, for the markers
    std::vector<double> actual_error;
    std::vector<Eigen::Vector3d> magnified_base;  // the nearest programmed point of each
    std::uint64_t last_cycle = 0;
    bool active = true;  // still measuring
    std::ofstream record;
  };

  void onPath(const ProgrammedPath::ConstPtr& msg);
  void onPathPart(const ProgrammedPath& msg);  // mutex_ held
  // A program planned as it runs: the segments measured against (the path's parts around the
  // axes: the generator's plans are 4,000 segments), and the programmed points of the markers.
  static constexpr std::size_t kPathKept = 16000;
  static constexpr std::size_t kMaxProgrammedPoints = 200000;
  void onEvent(const TrajectoryEvent::ConstPtr& msg);
  void onDesign(const CellDesignCoefficients::ConstPtr& msg);
  void onReference(std::size_t axis, const AxisReference::ConstPtr& msg);
  void onFeedback(std::size_t axis, const AxisFeedback::ConstPtr& msg);
  void measure(std::uint64_t k, const Eigen::Vector3d& reference, const Eigen::Vector3d& actual);
  // Measures the ring's samples of the run from next_cycle on, in order; to_newest: all of them,
  // without waiting for the done event.
  void catchUp(bool to_newest = false);
  void finish(const std::string& status);
  void publishMarkers();
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;
  // Off the cycle, looked at every millisecond (no wake-up per feedback); before every subscription
  // and timer.
  OwnCallbackQueue queue_{nh_, 10, std::chrono::milliseconds(1)};
  std::vector<std::string> axes_;
  std::uint64_t settle_cycles_ = 300;
  std::string frame_id_;
  std::size_t max_marker_points_ = 4000;
  std::string record_dir_;
  double color_scale_ = 0.0;

  std::mutex mutex_;
  std::vector<std::array<std::uint64_t, kReferenceSlots>> reference_cycle_;
  std::vector<std::array<double, kReferenceSlots>> reference_value_;
  std::vector<std::uint64_t> feedback_cycle_;
  std::vector<double> feedback_position_;
  std::vector<bool> feedback_seen_;
  std::vector<std::pair<std::uint64_t, std::string>> designs_;  // switch cycle, case
  // The last joined samples (reference and actual of a cycle), so that a path that arrives after
  // its first cycles have run is still measured from its first cycle.
  struct Sample {
    std::uint64_t cycle = UINT64_MAX;
    Eigen::Vector3d reference, actual;
  };
  std::array<Sample, kReferenceSlots> samples_;
  std::optional<std::uint64_t> newest_cycle_;  // of samples_
  std::optional<Run> run_;
  // Counted in diagnostics: cycles not measured for a non-finite reference or feedback, cycles of
  // a contour lost before they were measured (the ring overwritten), done events that came more
  // than kEventLag cycles late, programmed paths refused, reports published.
  std::uint64_t non_finite_samples_ = 0, lost_samples_ = 0, late_events_ = 0;
  std::uint64_t paths_rejected_ = 0, reports_ = 0, restarts_ = 0;
  std::uint64_t feedback_refused_ = 0;  // cycles far ahead of the newest measured
  std::vector<FarCycles> far_;          // per axis
  Eigen::Vector3d tool_ = Eigen::Vector3d::Zero();

  std::vector<ros::Subscriber> subs_;
  ros::Publisher error_pub_;
  ros::Publisher report_pub_;
  ros::Publisher marker_pub_;
  ros::WallTimer marker_timer_;
  diagnostic_updater::Updater updater_;
  ros::WallTimer diag_timer_;
};

}  // namespace pmfbc_motion
