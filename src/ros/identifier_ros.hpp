// The identification service: /cell/identify (Identify.srv) excites one
// axis at a time through the drive bridge (/cell/excite: a PRBS around a bias velocity, open loop,
// the bridge's travel and following-error checks on), records the axis's feedback (the command as
// the drive applied it and the measured velocity), fits V(z^-1) (identify/fit.hpp: orders
// 1..max_order, chosen on the second PRBS period), recovers the bridge, and writes the models as a
// plants file in the design tool's format, with the recorded data beside it (<file>.csv: axis,
// sample, u, y per sample; scripts/identify_plot.py draws measured against model responses). The
// running design is not touched. With design_case it also designs that case on the identified
// models (identify/commissioning.hpp: near pole-zero pairs cancelled, optionally reduced) and
// reports the predicted stability margins; /cell/designer/apply_models uses the file.
//
//   services    identify (Identify)
//   calls       excite (Excite), recover (std_srvs/Trigger)
//   subscribes  <axis>/feedback (AxisFeedback, while the axis is recorded), bridge_status
//               (BridgeStatus), trajectory/events (TrajectoryEvent: no identification while a
//               contour runs)
//   parameters  ~config (string, required: axes, sample time, nominal models, bridge limits),
//               ~plot_script (string, "": scripts/identify_plot.py, run with /usr/bin/python3 to
//               draw <file>.png beside the plants file; cell.launch sets it), ~data_dir (string,
//               "": the only directory plants_file may name, a bare name written into it, made
//               if missing; cell.launch: its data_dir)
#pragma once

#include <pmfbc_motion/AxisFeedback.h>
#include <pmfbc_motion/BridgeStatus.h>
#include <pmfbc_motion/Identify.h>
#include <pmfbc_motion/TrajectoryEvent.h>
#include <ros/ros.h>

#include <condition_variable>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "own_callback_queue.hpp"
#include "pmfbc_motion/config/machine_config.hpp"
#include "pmfbc_motion/drive/safety_supervisor.hpp"
#include "pmfbc_motion/identify/fit.hpp"

namespace pmfbc_motion {

class IdentifierRos {
 public:
  IdentifierRos(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~IdentifierRos();
  IdentifierRos(const IdentifierRos&) = delete;
  IdentifierRos& operator=(const IdentifierRos&) = delete;

 private:
  struct Sample {
    double velocity = 0.0;  // [m/s] measured in cycle k
    double applied = 0.0;   // [m/s] the command applied in cycle k - 1
  };
  bool onIdentify(Identify::Request& req, Identify::Response& res);
  // One axis: excite with `e` (built within max_travel), record, fit; throws IdentifyError with
  // the reason. `u` and `y` get the recorded excitation (command applied, velocity measured, per
  // sample).
  IdentifiedAxis identifyOne(std::size_t axis, const Excitation& e, double max_travel,
                             std::size_t max_order, std::vector<double>& u, std::vector<double>& y);
  void recover();
  // Runs the plot script on the written files; "" when it drew the PNG, else why not.
  std::string plot(const std::string& plants_file, const std::string& png) const;
  // Designs req.design_case on the identified models into `res` (design_message says why not).
  void predict(const Identify::Request& req, const std::vector<std::size_t>& axes,
               const std::vector<IdentifiedAxis>& results, Identify::Response& res) const;

  ros::NodeHandle nh_;
  ros::NodeHandle service_nh_;
  OwnCallbackQueue queue_{nh_, 10};                  // feedback and status, while a request waits
  OwnCallbackQueue service_queue_{service_nh_, 10};  // the (long) identify requests
  std::string config_path_;
  std::string plot_script_;
  std::string data_dir_;  // ~data_dir: where plants files are written
  MachineConfig cfg_;
  const MachineModel& machine_ = cfg_.machine;
  std::vector<AxisLimits> limits_;

  std::mutex mutex_;
  std::condition_variable changed_;
  std::string bridge_state_, bridge_reason_;
  bool contour_running_ = false;
  int recording_ = -1;                      // the axis being recorded
  std::map<std::uint64_t, Sample> record_;  // by cycle

  std::vector<ros::Subscriber> subs_;
  ros::ServiceServer identify_srv_;
};

}  // namespace pmfbc_motion
