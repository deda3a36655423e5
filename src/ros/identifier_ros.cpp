#include "identifier_ros.hpp"

#include <pmfbc_motion/Excite.h>
#include <std_srvs/Trigger.h>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "pmfbc_motion/config/file_access.hpp"
#include "pmfbc_motion/config/simulation_config.hpp"
#include "pmfbc_motion/identify/commissioning.hpp"
#include "typed_param.hpp"

namespace pmfbc_motion {
namespace {

std::string coefficients(const Polynomial& p) {
  std::ostringstream s;
  s << "[";
  for (std::size_t i = 0; i < p.size(); ++i) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.17g", p[i]);  // exact: read back, the same model
    s << (i ? ", " : "") << buf;
  }
  return s.str() + "]";
}

}  // namespace

IdentifierRos::IdentifierRos(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), service_nh_(nh) {
  if (!pnh.getParam("config", config_path_))
    throw std::invalid_argument(pnh.resolveName("config") + ": required (the machine config)");
  typedParam(pnh, "plot_script", plot_script_, "");
  typedParam(pnh, "data_dir", data_dir_, "");
  cfg_ = loadMachineConfig(config_path_);
  limits_ = loadSimulationConfig(config_path_).limits;
  subs_.push_back(
      nh_.subscribe<BridgeStatus>("bridge_status", 10, [this](const BridgeStatus::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex_);
        bridge_state_ = m->state;
        bridge_reason_ = m->reason;
        changed_.notify_all();
      }));
  subs_.push_back(nh_.subscribe<TrajectoryEvent>(
      "trajectory/events", 10, [this](const TrajectoryEvent::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex_);
        contour_running_ = m->event == TrajectoryEvent::STARTED;
      }));
  identify_srv_ = service_nh_.advertiseService("identify", &IdentifierRos::onIdentify, this);
  ROS_INFO("identifier: %zu axes, %s ready", machine_.axis_names.size(),
           service_nh_.resolveName("identify").c_str());
}

IdentifierRos::~IdentifierRos() {
  // A request in progress ends first (it waits on what queue_ takes), then queue_'s callbacks.
  service_queue_.stop();
  queue_.stop();
}

bool IdentifierRos::onIdentify(Identify::Request& req, Identify::Response& res) {
  const auto refuse = [&](const std::string& why) {
    res.success = false;
    res.message = why;
    ROS_WARN("identifier: refused: %s", why.c_str());
    return true;
  };
  std::vector<std::size_t> axes;
  for (const std::string& a : req.axes) {
    const auto it = std::find(machine_.axis_names.begin(), machine_.axis_names.end(), a);
    if (it == machine_.axis_names.end()) return refuse("axes: unknown axis '" + a + "'");
    axes.push_back(static_cast<std::size_t>(it - machine_.axis_names.begin()));
  }
  if (axes.empty())
    for (std::size_t i = 0; i < machine_.axis_names.size(); ++i) axes.push_back(i);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (bridge_state_ != "running")
      return refuse("the bridge is " + (bridge_state_.empty() ? "not there" : bridge_state_));
    if (contour_running_) return refuse("a contour is running");
  }
  if (!req.design_case.empty()) {
    try {
      cfg_.caseSpec(req.design_case);
    } catch (const ConfigError& e) {
      return refuse(std::string("design_case: ") + e.what());
    }
  }
  if (!(req.cancel_tolerance >= 0.0)) return refuse("cancel_tolerance: must be >= 0 (0 = 0.05)");
  std::string file;  // where the models go, checked before anything moves
  if (!req.plants_file.empty()) {
    try {
      file = callerWritePath(req.plants_file, data_dir_, "plants file");
    } catch (const FileAccessError& e) {
      return refuse(e.what());
    }
  }
  PrbsSpec spec;
  spec.bias = req.bias;
  spec.amplitude = req.amplitude;
  spec.register_bits = req.register_bits == 0 ? 12 : req.register_bits;
  const std::size_t max_order = req.max_order == 0 ? 6 : req.max_order;
  std::vector<IdentifiedAxis> results;
  std::vector<std::vector<double>> us(axes.size()), ys(axes.size());
  try {
    // Every excitation is built (and refused) before any axis moves.
    std::vector<Excitation> excitations;
    std::vector<double> travels;
    for (std::size_t a : axes) {
      const ExcitationLimits limits{
          req.max_velocity > 0.0 ? req.max_velocity : limits_[a].max_velocity,
          req.max_travel > 0.0 ? req.max_travel : 0.3};
      excitations.push_back(prbsExcitation(spec, machine_.sample_time, limits));
      travels.push_back(limits.max_travel);
    }
    for (std::size_t j = 0; j < axes.size(); ++j)
      results.push_back(identifyOne(axes[j], excitations[j], travels[j], max_order, us[j], ys[j]));
  } catch (const std::exception& e) {
    return refuse(e.what());
  }
  std::ostringstream yaml, msg;
  yaml << "# Identified by " << service_nh_.resolveName("identify") << " (PRBS, bias " << spec.bias
       << " m/s, amplitude " << spec.amplitude << " m/s, " << spec.register_bits << " bits)\n";
  yaml << "sample_time: " << machine_.sample_time << "\naxes:\n";
  for (std::size_t j = 0; j < axes.size(); ++j) {
    const std::size_t a = axes[j];
    const IdentifiedAxis& r = results[j];
    const double nominal = frequencyResponseError(r.model, machine_.nominal[a], 1000.0);
    res.axes.push_back(machine_.axis_names[a]);
    res.orders.push_back(static_cast<std::uint32_t>(r.orders.na));
    res.fit_validation.push_back(r.fit_validation);
    res.nominal_difference.push_back(nominal);
    yaml << "  " << machine_.axis_names[a] << ": {num: " << coefficients(r.model.num())
         << ", den: " << coefficients(r.model.den()) << "}\n";
    char line[200];
    std::snprintf(line, sizeof(line),
                  "%s%s: order %zu, fit %.1f %%, %.1f %% from the nominal model", j ? "; " : "",
                  machine_.axis_names[a].c_str(), r.orders.na, r.fit_validation, nominal * 100);
    msg << line;
  }
  if (!req.design_case.empty()) {
    predict(req, axes, results, res);
    msg << "; " << res.design_message;
  }
  if (!req.plants_file.empty()) {
    std::ofstream f(file);
    f << yaml.str();
    f.close();
    if (!f) return refuse("plants_file: cannot write " + file);
    const std::string data = file + ".csv";
    std::ofstream d(data);
    d << "axis,sample,u,y\n";
    for (std::size_t j = 0; j < axes.size(); ++j)
      for (std::size_t k = 0; k < us[j].size(); ++k) {
        char line[96];
        std::snprintf(line, sizeof(line), ",%zu,%.12g,%.12g\n", k, us[j][k], ys[j][k]);
        d << machine_.axis_names[axes[j]] << line;
      }
    d.close();
    if (!d) return refuse("plants_file: cannot write " + data);
    msg << "; written to " << file << " (data: " << data;
    if (!plot_script_.empty()) {
      const std::string png = file + ".png";
      const std::string failed = plot(file, png);
      if (failed.empty()) {
        res.png_file = png;
        msg << ", responses: " << png;
      } else {
        msg << "; no PNG: " << failed;
      }
    }
    msg << ")";
  }
  res.success = true;
  res.message = msg.str();
  ROS_INFO("identifier: %s", res.message.c_str());
  return true;
}

IdentifiedAxis IdentifierRos::identifyOne(std::size_t axis, const Excitation& e, double max_travel,
                                          std::size_t max_order, std::vector<double>& u,
                                          std::vector<double>& y) {
  const std::string& name = machine_.axis_names[axis];
  const double ts = machine_.sample_time;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    record_.clear();
    recording_ = static_cast<int>(axis);
  }
  // The axis's feedback only while it is recorded: a subscriber per cycle costs every cycle two
  // thread hand-offs in the manager. It is connected once a sample has come.
  ros::Subscriber feedback = nh_.subscribe<AxisFeedback>(
      name + "/feedback", 100000, [this, axis](const AxisFeedback::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (recording_ == static_cast<int>(axis))
          record_[m->cycle] = Sample{m->velocity, m->applied_command};
        changed_.notify_all();
      });
  {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!changed_.wait_for(lock, std::chrono::seconds(10), [&] { return !record_.empty(); }))
      throw IdentifyError("axis " + name + ": no feedback on " + feedback.getTopic());
  }
  Excite ex;
  ex.request.axis = name;
  ex.request.velocity = e.velocity;
  ex.request.max_travel = max_travel;
  // Open loop the position drifts from the integrated command by the DC-gain error and friction:
  // a tenth of the excursion plus 5 mm.
  ex.request.max_following_error = 0.1 * peakExcursion(e.velocity, ts) + 0.005;
  ex.request.gain = machine_.nominal[axis].dcGain();
  if (!ros::service::call("excite", ex))
    throw IdentifyError("the bridge's excite service did not answer");
  if (!ex.response.success) throw IdentifyError("the bridge refused: " + ex.response.message);
  ROS_INFO("identifier: exciting %s", ex.response.message.c_str());
  const std::uint64_t s = ex.response.start_cycle;
  const std::uint64_t end = s + e.velocity.size() + 1;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    const auto timeout = std::chrono::duration<double>(30.0 + 10.0 * ts * e.velocity.size());
    const bool over = changed_.wait_for(lock, timeout, [&] {
      return bridge_state_ == "faulted" ||
             (bridge_state_ == "halted" && !record_.empty() && record_.rbegin()->first >= end);
    });
    recording_ = -1;
    if (!over) throw IdentifyError("axis " + name + ": the excitation did not finish in time");
    if (bridge_state_ == "faulted")
      throw IdentifyError("axis " + name + ": the bridge faulted: " + bridge_reason_);
  }
  recover();
  // u(k): the command applied in cycle k (in the feedback of k + 1); y(k): measured in k. Per
  // sample.
  u.clear();
  y.clear();
  for (std::uint64_t k = s + e.first; k < s + e.last; ++k) {
    if (!record_.count(k) || !record_.count(k + 1))
      throw IdentifyError("axis " + name + ": the feedback of cycle " + std::to_string(k) +
                          " was not recorded");
    u.push_back(record_[k + 1].applied * ts);
    y.push_back(record_[k].velocity * ts);
  }
  const auto part = [](const std::vector<double>& x, std::size_t from, std::size_t to) {
    return std::vector<double>(x.begin() + static_cast<std::ptrdiff_t>(from),
                               x.begin() + static_cast<std::ptrdiff_t>(to));
  };
  return identifyAxis(part(u, 0, e.period), part(y, 0, e.period), part(u, e.period, u.size()),
                      part(y, e.period, y.size()), 1, max_order, ts);
}

void IdentifierRos::predict(const Identify::Request& req, const std::vector<std::size_t>& axes,
                            const std::vector<IdentifiedAxis>& results,
                            Identify::Response& res) const {
  MachineModel found;
  found.sample_time = machine_.sample_time;
  for (std::size_t j = 0; j < axes.size(); ++j) {
    found.axis_names.push_back(machine_.axis_names[axes[j]]);
    found.plants.push_back(results[j].model);
  }
  found.nominal = found.plants;
  ModelPreparation prep;
  if (req.cancel_tolerance > 0.0) prep.cancel_tolerance = req.cancel_tolerance;
  prep.reduce_order = req.reduce_order;
  std::ostringstream m;
  try {
    const Commissioning c = commission(machine_, found, cfg_.caseSpec(req.design_case), prep);
    m << "case " << req.design_case << " designed on them, predicted margins";
    for (std::size_t i = 0; i < c.design.axes.size(); ++i) {
      const StabilityMargins& g = c.margins[i];
      res.design_axes.push_back(c.design.axes[i].name);
      res.gain_margin_db.push_back(g.gain_margin_db);
      res.phase_margin_deg.push_back(g.phase_margin_deg);
      res.modulus_margin.push_back(g.modulus_margin);
      char line[160];
      std::snprintf(line, sizeof(line), "%s %s %.1f dB, %.1f deg, |1+L| >= %.2f", i ? "," : "",
                    c.design.axes[i].name.c_str(), g.gain_margin_db, g.phase_margin_deg,
                    g.modulus_margin);
      m << line;
    }
    std::size_t cancelled = 0;
    for (std::size_t n : c.cancelled) cancelled += n;
    if (cancelled > 0) m << " (" << cancelled << " near pole-zero pairs cancelled)";
  } catch (const std::exception& e) {
    m << "case " << req.design_case << " cannot be designed on them: " << e.what();
  }
  res.design_message = m.str();
}

std::string IdentifierRos::plot(const std::string& plants_file, const std::string& png) const {
  // posix_spawn with an argument vector: the file names come from a service request and never
  // pass through a shell.
  std::vector<std::string> args = {"/usr/bin/python3", plot_script_, plants_file, png,
                                   config_path_};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0)
    return "cannot run /usr/bin/python3 " + plot_script_;
  int status = 0;
  if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return plot_script_ + " failed (exit status " + std::to_string(WEXITSTATUS(status)) + ")";
  return "";
}

void IdentifierRos::recover() {
  std_srvs::Trigger t;
  if (!ros::service::call("recover", t) || !t.response.success)
    throw IdentifyError("recover after the excitation failed: " + t.response.message);
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait_for(lock, std::chrono::seconds(10), [&] { return bridge_state_ == "running"; });
}

}  // namespace pmfbc_motion
