// The cell designer: the one place designs are made (PMFBC needs every axis's plant). Loads the
// machine config, designs the selected case and publishes every axis's coefficients, latched, with
// a design id and the cycle at which all axes switch together.
//
//   publishes   /cell/design (CellDesignCoefficients, latched)
//   calls       the cycle master's ~switch_service for every design after the first: all axes
//               switch at the cycle it answers, switch_lead cycles ahead (in lockstep the bridge
//               holds that cycle until every block has answered the design)
//   subscribes  <axis>/<block>/design_ack (DesignAck), the blocks' answers
//   services    ~select_case (SelectCase), ~apply_models (ApplyModels: design on the velocity-loop
//               models of a plants file, e.g. from /cell/identify, instead of the config's)
//   dynamic_reconfigure  case_name, alpha, unacceptable_zero_radius, ddob, lpf_order, lpf_cutoff,
//                        zpetc, zpetc_terms, zpetc_band (cfg/CellDesigner.cfg)
//   parameters  ~config (string, required: machine config file), ~case (string, "vi"),
//               ~max_preview (int, 8 [samples], the trajectory generator's lead),
//               ~switch_lead (int, 100 [cycles] after the cycle read for the design),
//               ~blend_cycles (int, 100 [cycles] over which the blocks blend into a new design),
//               ~switch_service (string, "<cell>/reserve_switch": the cycle master's,
//               ReserveSwitch), ~cycle_timeout (double, 1.0 [s] of wall time to wait for it; none:
//               switch at once; also how long a designer starting waits for the blocks' answers),
//               ~design_topic (string, "<cell>/design"), ~blocks (string list, [zpetc, pmfbc,
//               ddob]: every axis's blocks, whose answers (<axis>/<block>/design_ack) it reads),
//               ~ack_timeout (double, 2.0 [s]: how long select_case, apply_models and a
//               reconfigure wait for every block's answer), ~plants_dirs (string list, []: where
//               apply_models may read plants files, regular files of at most 1 MiB, a bare name
//               looked for in them; controllers.launch: config/plants and the cell's data_dir)
// A design is in force once every block has accepted it: a refusal (or no answer) reaches the
// caller with the block and its reason, and the parameters stay those of the design in force.
// Started while the blocks run a design (the designer restarted), it goes on from that design's
// id: its first design switches ahead of the running cycle, as any later one.
// A design that fails (unstable loop, Lemma 3.1, preview above max_preview) is rejected with a log
// line naming the reason; the design in force stays, and so do its parameters and models. Every
// design's predicted stability margins (design/stability_margins.hpp, on the models designed on)
// are logged and in the diagnostics.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <pmfbc_motion/ApplyModels.h>
#include <pmfbc_motion/CellDesignerConfig.h>
#include <pmfbc_motion/DesignAck.h>
#include <pmfbc_motion/ReserveSwitch.h>
#include <pmfbc_motion/SelectCase.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <boost/thread/recursive_mutex.hpp>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "pmfbc_motion/config/machine_config.hpp"
#include "pmfbc_motion/design/stability_margins.hpp"

namespace pmfbc_motion {

class CellDesignerRos {
 public:
  CellDesignerRos(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  void onReconfigure(CellDesignerConfig& config, std::uint32_t level);
  // "" when every parameter is within its range (cfg/CellDesigner.cfg's descriptions); otherwise
  // the first one that is not, with its range and value.
  static std::string outOfRange(const CellDesignerConfig& c);
  bool onSelectCase(SelectCase::Request& req, SelectCase::Response& res);
  bool onApplyModels(ApplyModels::Request& req, ApplyModels::Response& res);
  // The case's own parameters, in reconfigure form; throws ConfigError for an unknown case.
  CellDesignerConfig configForCase(const std::string& name, const CellDesignerConfig& base) const;
  // Designs on `machine` and publishes; false (and `why`) when the design fails. On success the
  // margins_ are the new design's. `source` names the models in the log line.
  bool designAndPublish(const CellDesignerConfig& config, const MachineModel& machine,
                        const std::string& source, std::string* why, bool await_acceptance = true);
  // The switch cycle of the next design, from the cycle master (ReserveSwitch); none within
  // cycle_timeout_ (no bridge running).
  std::optional<std::uint64_t> switchCycle();
  // The config's models, or those of a plants file prepared as apply_models does; `source`
  // names them. Throws ConfigError (or DesignError) for a file that does not load.
  MachineModel models(const std::string& plants_file, double cancel_tolerance,
                      std::uint32_t reduce_order, std::string* source) const;
  // The newest design id the blocks accepted before this designer started (their latched
  // answers), 0 for none.
  std::uint32_t designInForce();
  // Waits up to ack_timeout_ for every block's answer to design `id`; false (and `why`, naming
  // the block and its reason, or those that did not answer) unless every block accepted it.
  bool awaitAcceptance(std::uint32_t id, std::string* why);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;
  MachineConfig cfg_;
  MachineModel machine_;                   // the models designed on: the config's or applied ones
  std::string models_ = "config";          // where they come from
  std::vector<StabilityMargins> margins_;  // of the design in force
  std::size_t max_preview_ = 8;
  std::uint64_t switch_lead_ = 100;
  std::size_t blend_cycles_ = 100;
  std::uint32_t design_id_ = 0;    // the last published
  std::uint32_t accepted_id_ = 0;  // the last every block accepted (or found in force at start)
  std::string switch_service_;
  double cycle_timeout_ = 1.0;
  bool have_in_force_ = false;
  CellDesignerConfig in_force_;
  std::uint64_t rejected_ = 0;
  std::string last_error_;
  std::vector<std::string> blocks_;
  std::vector<std::string> plants_dirs_;                   // ~plants_dirs
  static constexpr std::size_t kMaxPlantsBytes = 1 << 20;  // 1 MiB
  double ack_timeout_ = 2.0;
  ros::CallbackQueue ack_queue_;  // run only while waiting for answers, on the designer's thread
  std::vector<ros::Subscriber> ack_subs_;
  std::map<std::string, DesignAck> acks_;  // "axis block" -> the newest answer
  ros::Publisher design_pub_;
  ros::ServiceServer select_srv_;
  ros::ServiceServer apply_srv_;
  boost::recursive_mutex mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<CellDesignerConfig>> server_;
  diagnostic_updater::Updater updater_;
  ros::WallTimer diag_timer_;
};

}  // namespace pmfbc_motion
