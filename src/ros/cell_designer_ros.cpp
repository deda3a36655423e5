#include "cell_designer_ros.hpp"

#include "cell_names.hpp"
#include "design_conversion.hpp"

#include <ros/callback_queue.h>
#include <ros/master.h>

#include <cstdio>
#include <set>
#include <sstream>

#include "pmfbc_motion/config/file_access.hpp"
#include "pmfbc_motion/control/design_check.hpp"
#include "pmfbc_motion/design/design_error.hpp"
#include "pmfbc_motion/identify/commissioning.hpp"
#include "typed_param.hpp"

namespace pmfbc_motion {

CellDesignerRos::CellDesignerRos(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), pnh_(pnh), updater_(nh, pnh) {
  std::string path;
  if (!pnh_.getParam("config", path))
    throw std::invalid_argument(pnh_.resolveName("config") +
                                ": required (the machine config file)");
  cfg_ = loadMachineConfig(path);
  machine_ = cfg_.machine;
  int max_preview = 8;
  int lead = 100;
  int blend = 100;
  typedParam(pnh_, "max_preview", max_preview, 8);
  typedParam(pnh_, "switch_lead", lead, 100);
  typedParam(pnh_, "blend_cycles", blend, 100);
  if (blend < 0 || blend > 100000)
    throw std::invalid_argument(pnh_.resolveName("blend_cycles") +
                                ": must be in [0, 100000], got " + std::to_string(blend));
  blend_cycles_ = static_cast<std::size_t>(blend);
  if (max_preview < 0 || max_preview > 100)
    throw std::invalid_argument(pnh_.resolveName("max_preview") + ": must be in [0, 100], got " +
                                std::to_string(max_preview));
  if (lead < 1) throw std::invalid_argument(pnh_.resolveName("switch_lead") + ": must be >= 1");
  max_preview_ = static_cast<std::size_t>(max_preview);
  switch_lead_ = static_cast<std::uint64_t>(lead);
  std::string initial_case;
  typedParam(pnh_, "case", initial_case, "vi");
  typedParam(pnh_, "switch_service", switch_service_, nh_.resolveName("reserve_switch"));
  typedParam(pnh_, "cycle_timeout", cycle_timeout_, 1.0);
  if (!(cycle_timeout_ > 0.0 && cycle_timeout_ <= 60.0))
    throw std::invalid_argument(pnh_.resolveName("cycle_timeout") + ": must be in (0, 60] s, got " +
                                std::to_string(cycle_timeout_));
  std::string design_topic;
  typedParam(pnh_, "design_topic", design_topic, nh_.resolveName("design"));
  pnh_.getParam("plants_dirs", plants_dirs_);
  if (!pnh_.getParam("blocks", blocks_)) blocks_ = {"zpetc", "pmfbc", "ddob"};
  if (blocks_.empty())
    throw std::invalid_argument(pnh_.resolveName("blocks") + ": must name every axis's blocks");
  typedParam(pnh_, "ack_timeout", ack_timeout_, 2.0);
  if (!(ack_timeout_ > 0.0 && ack_timeout_ <= 60.0))
    throw std::invalid_argument(pnh_.resolveName("ack_timeout") + ": must be in (0, 60] s, got " +
                                std::to_string(ack_timeout_));
  ros::NodeHandle ack_nh(nh_);
  ack_nh.setCallbackQueue(&ack_queue_);
  for (const std::string& axis : cfg_.machine.axis_names)
    for (const std::string& block : blocks_)
      ack_subs_.push_back(ack_nh.subscribe<DesignAck>(
          axis + "/" + block + "/design_ack", 10,
          [this, axis, block](const DesignAck::ConstPtr& m) { acks_[axis + " " + block] = *m; }));
  accepted_id_ = design_id_ = designInForce();
  CellDesignerConfig initial = configForCase(initial_case, CellDesignerConfig::__getDefault__());
  if (accepted_id_ > 0) {
    // Started again while the blocks run a design: the one in force, from what the parameter
    // server kept of it (the reconfigure values, the models applied), designed again and switched
    // to ahead of the running cycle (the same coefficients: nothing changes on the axes).
    initial.__fromServer__(pnh_);
    initial.__clamp__();
    std::string plants;
    double tolerance = 0.0;
    int order = 0;
    pnh_.getParam("in_force/plants_file", plants);
    pnh_.getParam("in_force/cancel_tolerance", tolerance);
    pnh_.getParam("in_force/reduce_order", order);
    machine_ = models(plants, tolerance, static_cast<std::uint32_t>(std::max(order, 0)), &models_);
    ROS_WARN(
        "cell designer: started while the blocks run design %u: design %u is the same again "
        "(case %s on the %s models), switching ahead of the running cycle",
        accepted_id_, accepted_id_ + 1, initial.case_name.c_str(), models_.c_str());
  } else {
    pnh_.deleteParam("in_force");  // of a cell before this one: the config's models now
  }

  design_pub_ = nh_.advertise<CellDesignCoefficients>(design_topic, 1, true);
  updater_.setHardwareID(hardwareId(nh_.getNamespace()));
  updater_.add("cell designer", this, &CellDesignerRos::diagnose);
  diag_timer_ = nh_.createWallTimer(
      ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { updater_.force_update(); });

  server_ = std::make_unique<dynamic_reconfigure::Server<CellDesignerConfig>>(mutex_, pnh_);
  server_->updateConfig(initial);
  // Before the first design is published: whoever sees it finds the services there (their calls
  // wait for the spinner, after this constructor).
  select_srv_ = pnh_.advertiseService("select_case", &CellDesignerRos::onSelectCase, this);
  apply_srv_ = pnh_.advertiseService("apply_models", &CellDesignerRos::onApplyModels, this);
  server_->setCallback(
      [this](CellDesignerConfig& c, std::uint32_t level) { onReconfigure(c, level); });
  if (!have_in_force_)
    throw DesignError("the initial case '" + initial_case + "' cannot be designed: " + last_error_);
}

std::optional<std::uint64_t> CellDesignerRos::switchCycle() {
  if (!ros::service::waitForService(switch_service_, ros::Duration(cycle_timeout_)))
    return std::nullopt;
  ReserveSwitch r;
  r.request.lead = static_cast<std::uint32_t>(switch_lead_);
  if (!ros::service::call(switch_service_, r)) return std::nullopt;
  return r.response.switch_cycle;
}

MachineModel CellDesignerRos::models(const std::string& plants_file, double cancel_tolerance,
                                     std::uint32_t reduce_order, std::string* source) const {
  *source = "config";
  if (plants_file.empty()) return cfg_.machine;
  ModelPreparation prep;
  if (cancel_tolerance > 0.0) prep.cancel_tolerance = cancel_tolerance;
  prep.reduce_order = reduce_order;
  *source = plants_file;
  if (reduce_order > 0) *source += " (reduced to " + std::to_string(reduce_order) + ")";
  const std::string text =
      readCallerFile(plants_file, plants_dirs_, kMaxPlantsBytes, "plants file");
  return withIdentifiedModels(cfg_.machine, parsePlantsFile(text, plants_file), prep);
}

std::uint32_t CellDesignerRos::designInForce() {
  // Every block answers at its start (design 0: none yet) and for every design, latched: each one
  // that is there (the master lists its answer topic) gives its last answer on connecting.
  ros::master::V_TopicInfo topics;
  ros::master::getTopics(topics);
  std::set<std::string> there;
  for (const ros::master::TopicInfo& t : topics) there.insert(t.name);
  std::size_t expected = 0;
  for (const ros::Subscriber& s : ack_subs_) expected += there.count(s.getTopic());
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(cycle_timeout_);
  while (acks_.size() < expected && ros::ok() && ros::WallTime::now() < end)
    ack_queue_.callAvailable(ros::WallDuration(0.01));
  std::uint32_t newest = 0;
  for (const auto& [key, ack] : acks_)
    if (ack.accepted) newest = std::max(newest, ack.design_id);
  return newest;
}

bool CellDesignerRos::awaitAcceptance(std::uint32_t id, std::string* why) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(ack_timeout_);
  const auto answered = [&] {
    for (const std::string& axis : cfg_.machine.axis_names)
      for (const std::string& block : blocks_) {
        const auto it = acks_.find(axis + " " + block);
        if (it == acks_.end() || it->second.design_id != id) return false;
      }
    return true;
  };
  while (!answered() && ros::ok() && ros::WallTime::now() < end)
    ack_queue_.callAvailable(ros::WallDuration(0.01));
  std::string refused, silent;
  for (const std::string& axis : cfg_.machine.axis_names)
    for (const std::string& block : blocks_) {
      const auto it = acks_.find(axis + " " + block);
      if (it == acks_.end() || it->second.design_id != id)
        silent += (silent.empty() ? "" : ", ") + block + " " + axis;
      else if (!it->second.accepted && refused.empty())
        refused = block + " " + axis + ": " + it->second.reason;
    }
  if (!refused.empty()) {
    *why = "design " + std::to_string(id) + " refused by " + refused;
  } else if (!silent.empty()) {
    char timeout[32];
    std::snprintf(timeout, sizeof(timeout), "%g", ack_timeout_);
    *why = "design " + std::to_string(id) + ": no answer within " + timeout + " s from " + silent;
  } else {
    accepted_id_ = id;
    return true;
  }
  ++rejected_;
  last_error_ = *why;
  ROS_ERROR("cell designer: %s; design %u stays in force", why->c_str(), accepted_id_);
  return false;
}

CellDesignerConfig CellDesignerRos::configForCase(const std::string& name,
                                                  const CellDesignerConfig& base) const {
  const CaseSpec& spec = cfg_.caseSpec(name);
  CellDesignerConfig c = base;
  c.case_name = name;
  if (spec.feedback == FeedbackKind::kPmfbc) c.alpha = spec.alpha[0];
  c.unacceptable_zero_radius = cfg_.machine.unacceptable_zero_radius;
  c.ddob = spec.ddob.has_value();
  if (spec.ddob) {
    c.lpf_order = spec.ddob->lpf_order;
    c.lpf_cutoff = spec.ddob->lpf_cutoff;
  }
  c.zpetc = spec.zpetc.has_value();
  if (spec.zpetc) {
    c.zpetc_terms = static_cast<int>(spec.zpetc->terms);
    if (spec.zpetc->terms > 0) c.zpetc_band = spec.zpetc->band;
  }
  return c;
}

bool CellDesignerRos::designAndPublish(const CellDesignerConfig& c, const MachineModel& models,
                                       const std::string& source, std::string* why,
                                       bool await_acceptance) {
  try {
    CaseSpec spec = cfg_.caseSpec(c.case_name);
    if (spec.feedback == FeedbackKind::kPmfbc) {
      // alpha sets the constant term; a polynomial alpha keeps its shape.
      spec.alpha = spec.alpha * (c.alpha / spec.alpha[0]);
    }
    spec.ddob =
        c.ddob ? std::optional<DdobOptions>(DdobOptions{c.lpf_order, c.lpf_cutoff}) : std::nullopt;
    if (c.zpetc) {
      ZpetcOptions z = spec.zpetc.value_or(ZpetcOptions{});
      z.terms = static_cast<std::size_t>(c.zpetc_terms);
      z.band = c.zpetc_band;
      spec.zpetc = z;
    } else {
      spec.zpetc.reset();
    }
    MachineModel machine = models;
    machine.unacceptable_zero_radius = c.unacceptable_zero_radius;
    const CellDesign d = designCell(machine, spec);
    for (const AxisDesign& a : d.axes) {
      if (a.zpetc && a.zpetc->preview > max_preview_)
        throw DesignError("axis " + a.name + ": ZPETC needs a preview of " +
                          std::to_string(a.zpetc->preview) + " samples, above max_preview " +
                          std::to_string(max_preview_));
    }
    // What every block checks again before it runs the design (control/design_check.hpp), here on
    // the models designed on.
    for (std::size_t i = 0; i < d.axes.size(); ++i) {
      const std::string unfit = checkAxisDesign(runtimeDesign(d.axes[i]), loopPlant(machine, i),
                                                max_preview_, cfg_.design_limits);
      if (!unfit.empty()) throw DesignError("axis " + d.axes[i].name + ": " + unfit);
    }
    std::vector<StabilityMargins> margins;
    std::string margin_text;
    for (std::size_t i = 0; i < d.axes.size(); ++i) {
      margins.push_back(axisMargins(d.axes[i], loopPlant(machine, i)));
      char line[128];
      std::snprintf(line, sizeof(line), "%s%s %.1f dB %.1f deg", i ? ", " : "",
                    d.axes[i].name.c_str(), margins.back().gain_margin_db,
                    margins.back().phase_margin_deg);
      margin_text += line;
    }
    // The first design is made before the cell runs (the blocks wait for it): it is in force at
    // once. Unless the blocks run one already (this designer started again).
    std::optional<std::uint64_t> at;
    if (have_in_force_ || accepted_id_ > 0) {
      at = switchCycle();
      if (!at)
        ROS_WARN(
            "cell designer: no answer from %s within %g s (no bridge running?): design %u is "
            "in force at once",
            switch_service_.c_str(), cycle_timeout_, design_id_ + 1);
    }
    const std::uint64_t switch_cycle = at ? *at : 0;
    const std::string description = cfg_.caseSpec(c.case_name).feedback == FeedbackKind::kPmfbc
                                        ? "alpha " + std::to_string(c.alpha)
                                        : std::string("proportional");
    // Newer than every design a block runs, whoever made it (the blocks take only newer ids).
    ack_queue_.callAvailable(ros::WallDuration(0));
    for (const auto& [key, ack] : acks_)
      if (ack.accepted) design_id_ = std::max(design_id_, ack.design_id);
    if (design_id_ == UINT32_MAX)
      throw DesignError("no design id is left above the one in force (" +
                        std::to_string(design_id_) + "): load the blocks again");
    auto msg = boost::make_shared<CellDesignCoefficients>(
        toMessage(d, ++design_id_, switch_cycle, max_preview_, description));
    msg->blend_cycles = static_cast<std::uint32_t>(blend_cycles_);
    design_pub_.publish(msg);
    ROS_INFO(
        "cell designer: design %u, case %s (%s%s%s) on the %s models, all axes switch at "
        "cycle %lu; predicted margins %s",
        design_id_, c.case_name.c_str(), description.c_str(), c.ddob ? ", DDOB" : "",
        c.zpetc ? ", ZPETC" : "", source.c_str(), static_cast<unsigned long>(switch_cycle),
        margin_text.c_str());
    if (await_acceptance && !awaitAcceptance(design_id_, why)) return false;
    if (!await_acceptance) accepted_id_ = design_id_;  // the blocks answer when they come
    margins_ = std::move(margins);
    return true;
  } catch (const std::exception& e) {
    ++rejected_;
    last_error_ = e.what();
    *why = e.what();
    ROS_ERROR("cell designer: design of case %s rejected: %s%s", c.case_name.c_str(), e.what(),
              have_in_force_ ? "; the design in force stays" : "");
    return false;
  }
}

std::string CellDesignerRos::outOfRange(const CellDesignerConfig& c) {
  // The ranges the parameters' descriptions give (cfg/CellDesigner.cfg, which sets no min or max:
  // dynamic_reconfigure would clamp silently).
  const auto range = [](const char* name, double v, double lo, double hi) -> std::string {
    if (v >= lo && v <= hi) return "";
    std::ostringstream msg;
    msg << name << " must be in [" << lo << ", " << hi << "], got " << v;
    return msg.str();
  };
  // alpha's sign is that of the product of the axes' B^u(1) (the loop gain alpha prod B^u(1) > 0):
  // negative with a Z axis of config/dyna1007_3axis.yaml. Its size is bounded.
  for (const std::string& why :
       {range("|alpha|", std::abs(c.alpha), 1e-9, 1.0),
        range("unacceptable_zero_radius", c.unacceptable_zero_radius, 0.01, 1.0),
        range("lpf_order", c.lpf_order, 1, 12), range("lpf_cutoff", c.lpf_cutoff, 1.0, 3000.0),
        range("zpetc_terms", c.zpetc_terms, 0, 10), range("zpetc_band", c.zpetc_band, 1.0, 3000.0)})
    if (!why.empty()) return why;
  return "";
}

void CellDesignerRos::onReconfigure(CellDesignerConfig& config, std::uint32_t /*level*/) {
  if (const std::string why = outOfRange(config); !why.empty()) {
    ++rejected_;
    last_error_ = why;
    ROS_ERROR("cell designer: %s; %s", why.c_str(),
              have_in_force_ ? "the design in force stays" : "no design");
    if (have_in_force_) config = in_force_;
    return;
  }
  if (have_in_force_ && config.case_name != in_force_.case_name) {
    try {
      config = configForCase(config.case_name, config);
    } catch (const ConfigError& e) {
      ++rejected_;
      last_error_ = e.what();
      ROS_ERROR("cell designer: %s; the design in force stays", e.what());
      config = in_force_;
      return;
    }
  }
  std::string why;
  // The first design (from setCallback) is made before the blocks may be there: not awaited.
  if (designAndPublish(config, machine_, models_, &why, have_in_force_)) {
    in_force_ = config;
    have_in_force_ = true;
  } else if (have_in_force_) {
    config = in_force_;
  }
}

bool CellDesignerRos::onSelectCase(SelectCase::Request& req, SelectCase::Response& res) {
  boost::recursive_mutex::scoped_lock lock(mutex_);
  std::string why;
  try {
    const CellDesignerConfig c = configForCase(req.case_name, in_force_);
    res.success = designAndPublish(c, machine_, models_, &why);
    if (res.success) {
      in_force_ = c;
      server_->updateConfig(c);
    }
  } catch (const ConfigError& e) {
    res.success = false;
    why = e.what();
  }
  res.design_id = accepted_id_;
  res.message = res.success ? "design " + std::to_string(design_id_) + " in force" : why;
  return true;
}

bool CellDesignerRos::onApplyModels(ApplyModels::Request& req, ApplyModels::Response& res) {
  boost::recursive_mutex::scoped_lock lock(mutex_);
  std::string why;
  res.success = false;
  try {
    if (!(req.cancel_tolerance >= 0.0))
      throw ConfigError("cancel_tolerance: must be >= 0 (0 = 0.05)");
    std::string source;
    MachineModel machine = models(req.plants_file, req.cancel_tolerance, req.reduce_order, &source);
    const CellDesignerConfig c = req.case_name.empty() || req.case_name == in_force_.case_name
                                     ? in_force_
                                     : configForCase(req.case_name, in_force_);
    if (designAndPublish(c, machine, source, &why)) {
      res.success = true;
      machine_ = std::move(machine);
      models_ = source;
      // Kept for a designer started again (designInForce): the models in force.
      pnh_.setParam("in_force/plants_file", req.plants_file);
      pnh_.setParam("in_force/cancel_tolerance", req.cancel_tolerance);
      pnh_.setParam("in_force/reduce_order", static_cast<int>(req.reduce_order));
      in_force_ = c;
      server_->updateConfig(c);
    }
  } catch (const std::exception& e) {
    why = e.what();
    ++rejected_;
    last_error_ = why;
    ROS_ERROR("cell designer: apply_models %s refused: %s; the design in force stays",
              req.plants_file.c_str(), e.what());
  }
  res.design_id = accepted_id_;
  for (std::size_t i = 0; res.success && i < margins_.size(); ++i) {
    res.axes.push_back(machine_.axis_names[i]);
    res.gain_margin_db.push_back(margins_[i].gain_margin_db);
    res.phase_margin_deg.push_back(margins_[i].phase_margin_deg);
    res.modulus_margin.push_back(margins_[i].modulus_margin);
  }
  res.message = res.success ? "design " + std::to_string(design_id_) + " on the models of " +
                                  models_ + " in force"
                            : why;
  return true;
}

void CellDesignerRos::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  if (rejected_ > 0) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "last rejected: " + last_error_);
  } else {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "case " + in_force_.case_name);
  }
  stat.add("design id", accepted_id_);
  stat.add("last published", design_id_);
  stat.add("case", in_force_.case_name);
  stat.add("alpha", in_force_.alpha);
  stat.add("ddob", in_force_.ddob);
  stat.add("zpetc", in_force_.zpetc);
  stat.add("rejected designs", rejected_);
  stat.add("config", cfg_.source);
  stat.add("models", models_);
  for (std::size_t i = 0; i < margins_.size() && i < machine_.axis_names.size(); ++i) {
    char text[96];
    std::snprintf(text, sizeof(text), "%.2f dB, %.1f deg, |1+L| >= %.3f",
                  margins_[i].gain_margin_db, margins_[i].phase_margin_deg,
                  margins_[i].modulus_margin);
    stat.add("predicted margins " + machine_.axis_names[i], std::string(text));
  }
}

}  // namespace pmfbc_motion
