// The trajectory generator: runs a named contour (circle, line) or a part program (RS274NGC through
// LinuxCNC's interpreter, read and planned as it runs in plans of 4,000 segments on a planner
// thread of its own: program/program_stream.hpp) from where the axes are, and feeds every axis's
// reference ahead of the cycle by the preview ZPETC needs. When every axis's feedback of cycle k is
// in (a join by cycle index), it publishes the references up to cycle k + max_preview + lead: ZPETC
// needs r(k + max_preview) for cycle k, and with lead >= 1 it has it a cycle early, so neither the
// generator nor ZPETC is on the cycle's critical path (feedback -> PMFBC -> DDOB -> bridge). With
// no contour running a reference is the hold position; while the bridge is halted or faulted, the
// axes' actual position (recovering steps nothing).
//
//   subscribes  <axis>/feedback (AxisFeedback), bridge_status (BridgeStatus), feed_override
//               (std_msgs/Float64: a scale, 1 = 100 %, in [0, trajectory.max_override]; 0 = feed
//               hold; stays in force for the next contours)
//   publishes   <axis>/reference (AxisReference, cycle k + max_preview), path (ProgrammedPath,
//               latched: the exact geometry; a program longer than one plan in parts, one per
//               plan), path_display (nav_msgs/Path, latched, for rviz: the present plan's),
//               trajectory/events (TrajectoryEvent, latched), trajectory/program_events
//               (PartProgramEvent: a program's spindle, coolant, tool, pause, ... as the reference
//               reaches them), trajectory/progress (ProgramProgress: line, share done, time left,
//               every 100 reference cycles), /diagnostics
//   services    trajectory/run (RunContour): refused, with the reason, while a contour runs, while
//               the bridge is not running, before feedback has arrived, or for bad arguments; a
//               contour that is running when the bridge halts or faults is aborted. A program
//               `file` is read only from ~program_dirs (a bare name is looked for in them), a
//               regular file of at most 1 GiB (config/file_access.hpp); `program` text at most
//               8 MiB. Each plan is checked (axes, travel) before the runner gets it; an error
//               later in the program (the interpreter's, with its line) stops the axes at the end
//               of the plans before it and aborts the contour. In lockstep the references wait for
//               the next plan; in realtime a plan that comes late stops the axes at the end of
//               the one in force until it comes (counted in /diagnostics).
//               trajectory/resume (std_srvs/Trigger): goes on after a program's M0 (or M1)
//   parameters  ~config (string, required: the machine config, its `trajectory` section),
//               ~max_preview (int, 8: as the designer's), ~lead (int, 1, 0-7: cycles further
//               ahead), ~frame_id (string, machine), ~program_dirs (string list, []: where
//               program files may be read; trajectory.launch: the package's programs/),
//               ~last_contour_id (int, 0: written by the
//               node at every contour, so that a generator loaded again goes on with new ids),
//               ~interpreter (string, the built pmfbc_rs274), ~tool_table (string, "": a LinuxCNC
//               tool table), ~parameter_file (string, "": a LinuxCNC .var file to start from),
//               ~interpreter_timeout (double, 30 s: the longest wait for the interpreter's next
//               record), ~optional_stop (bool, true: M1 pauses)
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <pmfbc_motion/AxisFeedback.h>
#include <pmfbc_motion/BridgeStatus.h>
#include <pmfbc_motion/RunContour.h>
#include <ros/ros.h>
#include <std_msgs/Float64.h>
#include <std_srvs/Trigger.h>

#include <algorithm>
#include <array>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "own_callback_queue.hpp"
#include "pmfbc_motion/config/trajectory_config.hpp"
#include "pmfbc_motion/control/cycle_join.hpp"
#include "pmfbc_motion/path/trajectory.hpp"
#include "pmfbc_motion/program/part_program.hpp"
#include "pmfbc_motion/program/program_stream.hpp"
#include "pmfbc_motion/program/scratch_file.hpp"

namespace pmfbc_motion {

class TrajectoryGeneratorRos {
 public:
  TrajectoryGeneratorRos(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~TrajectoryGeneratorRos();
  TrajectoryGeneratorRos(const TrajectoryGeneratorRos&) = delete;
  TrajectoryGeneratorRos& operator=(const TrajectoryGeneratorRos&) = delete;

 private:
  // A program read and planned as it runs (program/program_stream.hpp): used by one thread at a
  // time, the run service's for the first plan, the planner thread's after.
  struct ProgramFeed {
    ProgramFeed(const PathLimits& limits, double sample_time) : path(limits, sample_time) {}
    std::unique_ptr<ScratchFile> text;  // a program given as text, in a file for the interpreter
    PathStream path;
    std::unique_ptr<ProgramStream> program;
  };

  struct Contour {
    std::string name;
    std::shared_ptr<const Trajectory> trajectory;  // a circle or a line; a program's first plan
    std::unique_ptr<TrajectoryRunner> runner;
    std::uint32_t id = 0;
    std::uint64_t start_cycle = 0;
    std::shared_ptr<ProgramFeed> feed;  // a program's
    // Where a program's segment comes from: its line, in which of file_names, its G64 P [m] (0:
    // none, or not G64). One per segment from segment `first`: of the plans made and not yet run.
    struct Source {
      int line;
      std::uint32_t file;
      double tolerance;
    };
    std::deque<Source> sources;
    std::size_t first = 0;
    std::vector<std::string> file_names = {""};  // "": the program's; a subroutine's
    std::size_t moves_read = 0;                  // a program's segments read so far
    bool read_all = false;                       // ... and that is all of them
    std::size_t program_lines = 0;               // of the program's own file (progress)
    double last_done = 0.0;                      // the share done last published
    std::size_t published = 0;                   // a program's segments sent on `path` so far
    std::optional<TrajectoryRunner::NextPlan> requested;  // the plan asked of the planner
    std::string failed;       // the planner's error: the contour stops at the end of its plans
    std::size_t starved = 0;  // the runner's count of plans that came late, seen
    // The source of a program's segment in execution (the last known once all have run).
    const Source& source() const {
      return sources[std::clamp(runner->segment(), first, first + sources.size() - 1) - first];
    }
    // "line 3", or "line 3 of square.ngc" for a subroutine's file.
    std::string where(const Source& s) const { return where(s.line, s.file); }
    std::string where(int line, std::uint32_t file) const {
      const std::string& f = file < file_names.size() ? file_names[file] : file_names.at(0);
      return "line " + std::to_string(line) + (f.empty() ? "" : " of " + f);
    }
    std::deque<ProgramEvent> events;  // a program's, in order, not yet published
    int paused_line = 0;              // the line of the pause the runner holds at (0: none)
  };
  // The planner thread's work and result.
  struct PlanWork {
    std::shared_ptr<ProgramFeed> feed;
    std::uint32_t contour_id;
    TrajectoryRunner::NextPlan start;
  };
  struct PlanDone {
    std::uint32_t contour_id;
    TrajectoryRunner::NextPlan start;
    std::shared_ptr<const Trajectory> plan;
    PartProgram read;    // the moves and events read for it
    std::string error;   // the interpreter's or the planner's ("" = none)
    bool ended = false;  // the program has been read to its end
  };

  void onFeedback(std::size_t axis, const AxisFeedback::ConstPtr& msg);
  void onStatus(const BridgeStatus::ConstPtr& msg);
  void onOverride(const std_msgs::Float64::ConstPtr& msg);
  bool onRun(RunContour::Request& req, RunContour::Response& res);
  bool onResume(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  // Why no contour can start now ("" when one can); mutex_ held.
  std::string whyNotRunnable() const;
  // Builds the contour of a request from `here` (a program: its first plan); throws
  // std::runtime_error (or a DesignError, one) naming what is wrong.
  void build(const RunContour::Request& req, const Eigen::Vector3d& here, Contour& c) const;
  // Where a path from `start` moves an axis the machine does not have or leaves its travel.
  struct PathProblem {
    std::size_t segment;
    std::string why;
    bool travel;
  };
  std::optional<PathProblem> pathProblem(const std::vector<Segment>& segments,
                                         const Eigen::Vector3d& start) const;
  // Starts reading a program from `here`; throws ProgramError.
  std::shared_ptr<ProgramFeed> startProgram(const RunContour::Request& req,
                                            const Eigen::Vector3d& here, Contour& c) const;
  // Takes a plan's moves and events into c; throws std::runtime_error where the plan's path leaves
  // the machine's axes or travel.
  void takePlan(Contour& c, const Trajectory& plan, std::size_t first_segment,
                PartProgram& read) const;
  // The runner holds at the program's pauses read so far (M0, M1 while ~optional_stop); throws
  // DesignError for one where the path does not stop.
  void holdAtPauses(Contour& c) const;
  // Offers the planner's next plan to the runner and asks for the one after; in lockstep waits for
  // it (mutex_ held in `lock`, released while it waits).
  void feedPlans(std::unique_lock<std::mutex>& lock);
  void plannerLoop();
  // A program's segments not yet sent on `path`, of `plan` from `first_segment` on.
  void publishPath(Contour& c, const Trajectory& plan, std::size_t first_segment);
  double doneShare(Contour& c) const;  // of a program, by line until all of it is read
  // Publishes the program events the runner has reached at reference `cycle`; mutex_ held.
  void programEvents(std::uint64_t cycle);
  // M0, and M1 while ~optional_stop: the runner holds before the event's segment.
  bool pauses(const ProgramEvent& e) const;
  void publishProgramEvent(const ProgramEvent& e, const std::string& kind, std::uint64_t cycle);
  void publishProgress(std::uint64_t cycle);  // of contour_; mutex_ held
  void publishReferences(std::uint64_t cycle, std::unique_lock<std::mutex>& lock);
  void publish(std::uint64_t cycle, const Eigen::Vector3d& reference);
  void publishEvent(const std::string& event, std::uint64_t cycle, const std::string& message);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;
  OwnCallbackQueue queue_{nh_};  // before every subscription, timer and service
  // The run service on a thread of its own: reading and planning a program never holds up the
  // references (the feedback's callbacks on queue_).
  ros::NodeHandle service_nh_{nh_};
  OwnCallbackQueue service_queue_{service_nh_};
  std::vector<std::string> program_dirs_;  // ~program_dirs
  InterpreterOptions interpreter_;
  bool optional_stop_ = true;
  // A program file is read by the interpreter as it runs, not held: 1 GiB is about 50 million
  // lines.
  static constexpr std::size_t kMaxProgramBytes = std::size_t{1} << 30;
  static constexpr std::size_t kMaxProgramText = 8 << 20;  // RunContour's `program`, held
  TrajectoryConfig config_;
  std::size_t max_preview_ = 8;
  std::string frame_id_;

  std::mutex mutex_;
  std::vector<std::uint64_t> feedback_cycle_;
  std::vector<double> feedback_position_;
  std::vector<bool> feedback_seen_;
  std::optional<std::uint64_t> last_cycle_;  // the last feedback cycle answered
  std::uint64_t lead_ = 1;
  std::optional<std::uint64_t> next_reference_cycle_;  // the first not yet published
  std::array<std::pair<std::uint64_t, Eigen::Vector3d>, 8> recent_{};  // the last published
  Eigen::Vector3d hold_ = Eigen::Vector3d::Zero();
  bool hold_valid_ = false;
  std::string bridge_state_;  // "" until the first status
  std::string bridge_mode_;   // lockstep, realtime or hal
  std::string bridge_reason_;
  double override_ = 1.0;
  std::optional<Contour> contour_;
  std::uint32_t next_id_ = 1;
  std::uint64_t contours_done_ = 0;
  std::uint64_t contours_aborted_ = 0;
  std::uint64_t requests_refused_ = 0;
  std::uint64_t overrides_rejected_ = 0;
  std::uint64_t restarts_ = 0;          // feedback cycle 0 after later cycles
  std::uint64_t skipped_cycles_ = 0;    // feedback cycles that never completed (a gap)
  std::uint64_t feedback_refused_ = 0;  // cycles far from the last one answered
  std::vector<FarCycles> far_;          // per axis
  bool resync_pending_ = false;         // a new numbering: from the present position
  std::string last_event_;
  std::uint64_t plans_made_ = 0;
  std::uint64_t plans_late_ = 0;  // a program stopped at a plan's end: the next one came late

  // The planner thread: a program's next plan while the present one runs (mutex_).
  std::optional<PlanWork> work_;
  std::optional<PlanDone> done_;
  bool stopping_ = false;
  std::condition_variable work_cv_;
  std::condition_variable done_cv_;
  std::thread planner_;

  std::vector<ros::Subscriber> subs_;
  std::vector<ros::Publisher> reference_pub_;
  ros::Publisher path_pub_;
  ros::Publisher display_pub_;
  ros::Publisher event_pub_;
  ros::Publisher program_event_pub_;
  ros::Publisher progress_pub_;
  ros::ServiceServer run_srv_;
  ros::ServiceServer resume_srv_;
  diagnostic_updater::Updater updater_;
  ros::WallTimer diag_timer_;
};

}  // namespace pmfbc_motion
