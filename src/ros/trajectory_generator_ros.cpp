#include "trajectory_generator_ros.hpp"

#include <nav_msgs/Path.h>
#include <pmfbc_motion/AxisReference.h>
#include <pmfbc_motion/PartProgramEvent.h>
#include <pmfbc_motion/ProgramProgress.h>
#include <pmfbc_motion/ProgrammedPath.h>
#include <pmfbc_motion/TrajectoryEvent.h>

#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "cell_names.hpp"
#include "own_publish.hpp"
#include "path_conversion.hpp"
#include "pmfbc_motion/config/file_access.hpp"
#include "pmfbc_motion/config/machine_config.hpp"
#include "pmfbc_motion/design/design_error.hpp"
#include "pmfbc_motion/path/contours.hpp"
#include "pmfbc_motion/path/travel.hpp"
#include "typed_param.hpp"

namespace pmfbc_motion {

TrajectoryGeneratorRos::TrajectoryGeneratorRos(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), pnh_(pnh) {
  std::string config;
  if (!pnh_.getParam("config", config))
    throw std::invalid_argument(pnh_.resolveName("config") + ": required (the machine config)");
  config_ = loadTrajectoryConfig(config);
  int preview = 8;
  typedParam(pnh_, "max_preview", preview, 8);
  if (preview < 0 || preview > 100)
    throw std::invalid_argument(pnh_.resolveName("max_preview") + ": must be in [0, 100], got " +
                                std::to_string(preview));
  max_preview_ = static_cast<std::size_t>(preview);
  typedParam(pnh_, "frame_id", frame_id_, "machine");
  int lead = 1;
  typedParam(pnh_, "lead", lead, 1);
  if (lead < 0 || lead > 7)
    throw std::invalid_argument(pnh_.resolveName("lead") + ": must be in [0, 7], got " +
                                std::to_string(lead));
  lead_ = static_cast<std::uint64_t>(lead);

  // Contour ids go on from the last one this node ran (the parameter server keeps it): a
  // generator loaded again does not reuse the ids of the reports and records made before.
  int last_id = 0;
  typedParam(pnh_, "last_contour_id", last_id, 0);
  next_id_ = static_cast<std::uint32_t>(std::max(last_id, 0)) + 1;
  for (auto& entry : recent_) entry.first = UINT64_MAX;
  const std::size_t n = config_.axis_names.size();
  feedback_cycle_.assign(n, 0);
  feedback_position_.assign(n, 0.0);
  feedback_seen_.assign(n, false);
  far_.assign(n, FarCycles());
  for (std::size_t i = 0; i < n; ++i) {
    const std::string& axis = config_.axis_names[i];
    // A long outgoing queue: a subscriber over TCP must not lose cycles in lockstep bursts.
    reference_pub_.push_back(nh_.advertise<AxisReference>(axis + "/reference", 10000));
    subs_.push_back(nh_.subscribe<AxisFeedback>(
        axis + "/feedback", 100, [this, i](const AxisFeedback::ConstPtr& m) { onFeedback(i, m); },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
  }
  subs_.push_back(nh_.subscribe("bridge_status", 10, &TrajectoryGeneratorRos::onStatus, this));
  subs_.push_back(nh_.subscribe("feed_override", 10, &TrajectoryGeneratorRos::onOverride, this));
  path_pub_ = nh_.advertise<ProgrammedPath>("path", 100, true);  // a long program in parts
  display_pub_ = nh_.advertise<nav_msgs::Path>("path_display", 1, true);
  event_pub_ = nh_.advertise<TrajectoryEvent>("trajectory/events", 10, true);
  program_event_pub_ = nh_.advertise<PartProgramEvent>("trajectory/program_events", 100);
  progress_pub_ = nh_.advertise<ProgramProgress>("trajectory/progress", 10);
  pnh_.getParam("program_dirs", program_dirs_);
  typedParam(pnh_, "interpreter", interpreter_.interpreter, PMFBC_RS274);
  if (access(interpreter_.interpreter.c_str(), X_OK) != 0)
    throw std::invalid_argument(pnh_.resolveName("interpreter") + ": " + interpreter_.interpreter +
                                " is not an executable");
  typedParam(pnh_, "tool_table", interpreter_.tool_table, "");
  typedParam(pnh_, "parameter_file", interpreter_.parameters, "");
  for (const auto& [param, file] :
       {std::pair<const char*, const std::string&>{"tool_table", interpreter_.tool_table},
        {"parameter_file", interpreter_.parameters}}) {
    struct stat st {};
    if (!file.empty() && (stat(file.c_str(), &st) != 0 || !S_ISREG(st.st_mode)))
      throw std::invalid_argument(pnh_.resolveName(param) + ": " + file +
                                  " is not a readable file");
  }
  typedParam(pnh_, "interpreter_timeout", interpreter_.timeout, 30.0);
  if (!(interpreter_.timeout > 0.0) || !(interpreter_.timeout <= 3600.0))
    throw std::invalid_argument(pnh_.resolveName("interpreter_timeout") +
                                ": must be in (0, 3600] s, got " +
                                std::to_string(interpreter_.timeout));
  typedParam(pnh_, "optional_stop", optional_stop_, true);
  run_srv_ = service_nh_.advertiseService("trajectory/run", &TrajectoryGeneratorRos::onRun, this);
  resume_srv_ =
      service_nh_.advertiseService("trajectory/resume", &TrajectoryGeneratorRos::onResume, this);
  updater_.setHardwareID(hardwareId(nh_.getNamespace()));
  updater_.add("trajectory generator", this, &TrajectoryGeneratorRos::diagnose);
  diag_timer_ = nh_.createWallTimer(
      ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { updater_.force_update(); });
  planner_ = std::thread([this] { plannerLoop(); });
  ROS_INFO("trajectory generator: %zu axes, preview %zu cycles, a %.3g m/s^2, j %.3g m/s^3", n,
           max_preview_, config_.limits.acceleration, config_.limits.jerk);
}

TrajectoryGeneratorRos::~TrajectoryGeneratorRos() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;  // a callback waiting for a plan (lockstep) gives up
  }
  work_cv_.notify_all();
  done_cv_.notify_all();
  service_queue_.stop();  // a request in progress ends first
  queue_.stop();          // before the publishers its callbacks use (own_callback_queue.hpp)
  planner_.join();        // a plan being read ends within the interpreter's timeout
}

void TrajectoryGeneratorRos::plannerLoop() {
  // Below the node's other threads (nice 10): its bursts of reading and planning must not hold up
  // the threads the cycle hands messages to.
  if (setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 10) != 0)
    ROS_WARN("trajectory generator: the planner thread keeps its priority (setpriority: %s)",
             std::strerror(errno));
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    work_cv_.wait(lock, [&] { return stopping_ || work_; });
    if (stopping_) return;
    const PlanWork w = std::move(*work_);
    work_.reset();
    lock.unlock();
    PlanDone d{w.contour_id, w.start, nullptr, {}, ""};
    try {
      d.plan = w.feed->program->plan(w.start);
      d.read = w.feed->program->take();
      d.ended = w.feed->program->ended();
    } catch (const std::exception& e) {
      d.error = e.what();
    }
    lock.lock();
    done_ = std::move(d);
    done_cv_.notify_all();
  }
}

void TrajectoryGeneratorRos::feedPlans(std::unique_lock<std::mutex>& lock) {
  const std::uint32_t id = contour_->id;
  for (;;) {
    if (!contour_ || contour_->id != id) return;  // aborted while it waited
    Contour& c = *contour_;
    if (done_ && done_->contour_id != id) done_.reset();  // of a contour that has gone
    if (done_) {
      PlanDone d = std::move(*done_);
      done_.reset();
      c.requested.reset();
      try {
        if (!d.error.empty()) throw std::runtime_error(d.error);
        takePlan(c, *d.plan, d.start.segment, d.read);
        c.read_all = d.ended;
        if (c.runner->offer(d.plan, d.start.segment)) {
          ++plans_made_;
          publishPath(c, *d.plan, d.start.segment);
          holdAtPauses(c);
        }
      } catch (const std::exception& e) {
        c.failed = e.what();
        ROS_ERROR("trajectory generator: %s: %s: the axes stop at the end of what is planned",
                  c.name.c_str(), c.failed.c_str());
        return;
      }
    }
    // The sources of the segments run.
    while (c.sources.size() > 1 && c.first < c.runner->segment()) {
      c.sources.pop_front();
      ++c.first;
    }
    if (!c.failed.empty()) return;
    const std::optional<TrajectoryRunner::NextPlan> w = c.runner->wanted();
    if (!w) return;
    if (c.runner->starved() > c.starved) {
      plans_late_ += c.runner->starved() - c.starved;
      c.starved = c.runner->starved();
      ROS_WARN("trajectory generator: %s: the next plan came late: the axes stop at segment %zu",
               c.name.c_str(), w->segment);
    }
    if (!c.requested || c.requested->segment != w->segment || c.requested->speed != w->speed) {
      work_ = PlanWork{c.feed, id, *w};  // instead of one not yet taken: this is the one wanted
      c.requested = w;
      work_cv_.notify_one();
    }
    // In lockstep the references wait for the plan (the samples stay those of the whole program);
    // in realtime they go on, and a plan that comes after the cut stops the axes at the end of the
    // one in force, from where the next one starts.
    if (bridge_mode_ != "lockstep") return;
    done_cv_.wait(lock, [&] { return stopping_ || done_.has_value(); });
    if (stopping_) return;
  }
}

void TrajectoryGeneratorRos::publishPath(Contour& c, const Trajectory& plan,
                                         std::size_t first_segment) {
  auto path = boost::make_shared<ProgrammedPath>();
  path->contour_id = c.id;
  path->name = c.name;
  path->frame_id = frame_id_;
  path->start_cycle = c.start_cycle;
  // The end at 100 %: exact for a contour planned whole; for a program planned as it runs, an
  // estimate that grows with every plan (more is set until the last).
  const std::uint64_t now = next_reference_cycle_ ? *next_reference_cycle_ : c.start_cycle;
  path->end_cycle = (first_segment == 0 ? c.start_cycle : now) + plan.cycles() - 1;
  path->first_segment = static_cast<std::uint32_t>(c.published);
  path->more = plan.more();
  const std::vector<Segment>& segments = plan.segments();
  for (std::size_t i = c.published - std::min(c.published, first_segment); i < segments.size();
       ++i) {
    const double feed = plan.limits()[i].feed;
    const std::size_t at = first_segment + i;
    const double tolerance =
        at >= c.first && at - c.first < c.sources.size() ? c.sources[at - c.first].tolerance : 0.0;
    path->segments.push_back(toMsg(segments[i], feed, tolerance));
    path->feed = std::max(path->feed, feed);
    path->length += segments[i].length();
  }
  c.published = first_segment + segments.size();
  path_pub_.publish(path);
  nav_msgs::Path display = displayPath(segments, frame_id_);
  display.header.stamp = ros::Time::now();
  display_pub_.publish(display);
}

void TrajectoryGeneratorRos::onFeedback(std::size_t axis, const AxisFeedback::ConstPtr& m) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!std::isfinite(m->position)) {
    ROS_ERROR_THROTTLE(1.0, "trajectory generator: %s: non-finite position at cycle %lu, ignored",
                       subs_[axis].getTopic().c_str(), static_cast<unsigned long>(m->cycle));
    return;
  }
  // A cycle far from the last one answered is not the cycle master's (CycleJoin's rule): one such
  // message would move the numbering to where no feedback follows. A run of them is taken: a new
  // numbering (a far cycle had come first, or this node lagged). Cycle 0 is a restart (below).
  bool resync = false;
  if (last_cycle_ && m->cycle != 0 && FarCycles::far(*last_cycle_, m->cycle)) {
    if (!far_[axis].resyncs(m->cycle)) {
      ++feedback_refused_;
      ROS_ERROR_THROTTLE(1.0,
                         "trajectory generator: %s: refused cycle %lu, more than %lu cycles "
                         "from cycle %lu",
                         subs_[axis].getTopic().c_str(), static_cast<unsigned long>(m->cycle),
                         static_cast<unsigned long>(FarCycles::kMaxDistance),
                         static_cast<unsigned long>(*last_cycle_));
      return;
    }
    resync = true;
  } else {
    far_[axis].near();
  }
  feedback_cycle_[axis] = m->cycle;
  feedback_position_[axis] = m->position;
  feedback_seen_[axis] = true;
  if (resync) resync_pending_ = true;
  for (std::size_t i = 0; i < feedback_cycle_.size(); ++i)
    if (!feedback_seen_[i] || feedback_cycle_[i] != m->cycle) return;
  publishReferences(m->cycle, lock);
}

void TrajectoryGeneratorRos::publishReferences(std::uint64_t k,
                                               std::unique_lock<std::mutex>& lock) {
  if (last_cycle_ && ((k == 0 && *last_cycle_ > 0) || resync_pending_)) {
    // The cycle master restarted (a bridge loaded again), or the numbering taken was a far cycle's:
    // a new numbering from the axes' present position; a contour of the old one cannot go on.
    resync_pending_ = false;
    ROS_WARN(
        "trajectory generator: a new cycle numbering (cycle %lu after %lu): references "
        "from the present position",
        static_cast<unsigned long>(k), static_cast<unsigned long>(*last_cycle_));
    ++restarts_;
    if (contour_) {
      ++contours_aborted_;
      publishEvent(TrajectoryEvent::ABORTED, *last_cycle_, "the cycle master restarted");
      contour_.reset();
    }
    last_cycle_.reset();
    next_reference_cycle_.reset();
    // Contour ids go on from the last one this node ran (the parameter server keeps it): a
    // generator loaded again does not reuse the ids of the reports and records made before.
    int last_id = 0;
    typedParam(pnh_, "last_contour_id", last_id, 0);
    next_id_ = static_cast<std::uint32_t>(std::max(last_id, 0)) + 1;
    for (auto& entry : recent_) entry.first = UINT64_MAX;
    hold_valid_ = false;
  }
  if (last_cycle_ && k <= *last_cycle_) {
    // Cycle 0 published again (lockstep start-up) or a duplicate: answer with the same references.
    if (k == *last_cycle_)
      for (const auto& [cycle, r] : recent_)
        if (cycle != UINT64_MAX) publish(cycle, r);
    return;
  }
  if (last_cycle_ && k != *last_cycle_ + 1) {
    skipped_cycles_ += k - *last_cycle_ - 1;
    ROS_WARN_THROTTLE(1.0, "trajectory generator: feedback jumped from cycle %lu to %lu",
                      static_cast<unsigned long>(*last_cycle_), static_cast<unsigned long>(k));
  }
  last_cycle_ = k;
  Eigen::Vector3d actual = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < feedback_position_.size(); ++i)
    actual[static_cast<Eigen::Index>(i)] = feedback_position_[i];
  if (!hold_valid_ || (!bridge_state_.empty() && bridge_state_ != "running")) {
    hold_ = actual;  // halted: follow the axes, so recovering steps nothing
    hold_valid_ = true;
  }
  if (!next_reference_cycle_) next_reference_cycle_ = k + max_preview_;
  for (; *next_reference_cycle_ <= k + max_preview_ + lead_; ++*next_reference_cycle_) {
    const std::uint64_t cycle = *next_reference_cycle_;
    Eigen::Vector3d r = hold_;
    if (contour_ && contour_->feed) feedPlans(lock);
    if (contour_) {
      r = contour_->runner->next();
      programEvents(cycle);
      if ((cycle - contour_->start_cycle) % 100 == 0 || contour_->runner->done())
        publishProgress(cycle);
      if (!contour_->failed.empty() && contour_->runner->waiting()) {
        hold_ = r;  // at rest at the end of what was planned
        ++contours_aborted_;
        publishEvent(TrajectoryEvent::ABORTED, cycle, contour_->failed);
        ROS_ERROR("trajectory generator: contour %u %s aborted: %s", contour_->id,
                  contour_->name.c_str(), contour_->failed.c_str());
        contour_.reset();
      } else if (contour_->runner->done()) {
        hold_ = r;
        ++contours_done_;
        std::ostringstream msg;
        msg << contour_->name << " done in " << cycle - contour_->start_cycle << " cycles";
        publishEvent(TrajectoryEvent::DONE, cycle, msg.str());
        ROS_INFO("trajectory generator: contour %u %s", contour_->id, msg.str().c_str());
        contour_.reset();
      }
    }
    recent_[cycle % recent_.size()] = {cycle, r};
    publish(cycle, r);
  }
}

void TrajectoryGeneratorRos::publish(std::uint64_t cycle, const Eigen::Vector3d& r) {
  for (std::size_t i = 0; i < reference_pub_.size(); ++i) {
    AxisReference::Ptr msg(new AxisReference);
    msg->cycle = cycle;
    msg->position = r[static_cast<Eigen::Index>(i)];
    publishOwn(reference_pub_[i], msg);  // ZPETC computes it here, inline (own_publish.hpp)
  }
}

void TrajectoryGeneratorRos::onStatus(const BridgeStatus::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex_);
  bridge_state_ = m->state;
  bridge_reason_ = m->reason;
  bridge_mode_ = m->mode;
  if (m->state != "running" && contour_) {
    const std::string why = "bridge " + m->state + (m->reason.empty() ? "" : ": " + m->reason);
    ROS_WARN("trajectory generator: contour %u %s aborted: %s", contour_->id,
             contour_->name.c_str(), why.c_str());
    ++contours_aborted_;
    publishEvent(TrajectoryEvent::ABORTED, next_reference_cycle_ ? *next_reference_cycle_ - 1 : 0,
                 why);
    contour_.reset();
  }
}

void TrajectoryGeneratorRos::onOverride(const std_msgs::Float64::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!(m->data >= 0.0) || !(m->data <= config_.max_override)) {
    ++overrides_rejected_;
    ROS_ERROR(
        "trajectory generator: %s: %g is outside [0, %g] (1 = 100 %%); the override stays "
        "at %g",
        subs_[subs_.size() - 1].getTopic().c_str(), m->data, config_.max_override, override_);
    return;
  }
  override_ = m->data;
  if (contour_) contour_->runner->setOverride(override_);
  ROS_INFO("trajectory generator: feed override %.0f %%", override_ * 100.0);
}

std::optional<TrajectoryGeneratorRos::PathProblem> TrajectoryGeneratorRos::pathProblem(
    const std::vector<Segment>& segments, const Eigen::Vector3d& start) const {
  // Every point the path can reach must lie in the machine's axes.
  const std::size_t n = config_.axis_names.size();
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const Segment& s = segments[k];
    for (Eigen::Index i = static_cast<Eigen::Index>(n); i < 3; ++i) {
      const bool moves_axis = std::abs(s.start()[i]) > 1e-12 || std::abs(s.end()[i]) > 1e-12 ||
                              (s.isArc() && (s.center()[i] != 0.0 || s.plane() != Plane::kXY));
      if (moves_axis)
        return PathProblem{k,
                           std::string("moves axis ") + "XYZ"[i] + " but the machine has " +
                               std::to_string(n) + " axes",
                           false};
    }
  }
  // The soft travel limits: no point of the path beyond them (an axis outside may come back in).
  Eigen::Vector3d lo, hi;
  travelBox(config_, &lo, &hi);
  if (const auto out = leavesTravel(segments, start, lo, hi))
    return PathProblem{out->segment, out->why, true};
  return std::nullopt;
}

std::shared_ptr<TrajectoryGeneratorRos::ProgramFeed> TrajectoryGeneratorRos::startProgram(
    const RunContour::Request& req, const Eigen::Vector3d& here, Contour& c) const {
  auto feed = std::make_shared<ProgramFeed>(config_.limits, config_.sample_time);
  InterpreterOptions interpreter = interpreter_;
  if (!program_dirs_.empty()) interpreter.directory = program_dirs_.front();
  ProgramOptions options;
  options.label = "gcode";
  std::string path;
  if (!req.program.empty()) {
    if (req.program.size() > kMaxProgramText)
      throw ProgramError("gcode", 0,
                         "the program text is " + std::to_string(req.program.size()) +
                             " bytes, more than the " + std::to_string(kMaxProgramText) +
                             " allowed (give a file)");
    feed->text = std::make_unique<ScratchFile>(req.program);
    path = feed->text->path();
    if (path.empty())
      throw ProgramError("gcode", 0, "cannot write the program to a private file in /tmp");
  } else {
    if (req.file.empty()) throw ProgramError("gcode", 0, "give program or file");
    try {
      path = findCallerFile(req.file, program_dirs_, kMaxProgramBytes, "program");
    } catch (const FileAccessError& e) {
      throw ProgramError("gcode", 0, e.what());
    }
    // Subroutine files (o<name> call) are looked for beside the program, as LinuxCNC does.
    interpreter.directory = path.substr(0, path.find_last_of('/'));
    c.name = "gcode " + req.file;
    options.label = c.name;
  }
  // The program's own lines, for the share done.
  std::FILE* f = std::fopen(path.c_str(), "r");
  if (f) {
    char buf[65536];
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0)
      c.program_lines += static_cast<std::size_t>(std::count(buf, buf + n, '\n'));
    std::fclose(f);
  }
  options.start = here;
  options.axes = config_.axis_names.size();
  options.ignore_axes = req.ignore_axes;
  options.rapid_feed = config_.rapid_feed;
  options.path_mode = config_.path_mode;
  feed->program = std::make_unique<ProgramStream>(path, options, interpreter, feed->path);
  return feed;
}

void TrajectoryGeneratorRos::takePlan(Contour& c, const Trajectory& plan, std::size_t first_segment,
                                      PartProgram& read) const {
  // The program's own tolerance: also where the path stops for an event.
  for (const ProgramMove& m : read.moves)
    c.sources.push_back(
        Contour::Source{m.line, m.file, m.mode == PathMode::kContinuous ? m.tolerance : 0.0});
  c.moves_read += read.moves.size();
  for (ProgramEvent& e : read.events) c.events.push_back(std::move(e));
  if (!read.files.empty()) c.file_names = read.files;
  const std::size_t at = first_segment - std::min(first_segment, c.first);
  const auto where = [&](std::size_t segment) {
    return c.name + " " + c.where(c.sources[std::min(at + segment, c.sources.size() - 1)]);
  };
  const std::vector<Segment>& segments = plan.segments();
  if (const auto problem = pathProblem(segments, segments.front().start()))
    throw std::runtime_error(where(problem->segment) + ": the path " + problem->why);
}

void TrajectoryGeneratorRos::build(const RunContour::Request& req, const Eigen::Vector3d& here,
                                   Contour& c) const {
  std::vector<Segment> segments;
  std::vector<double> feeds;
  std::vector<double> dwells;
  std::vector<SegmentMode> modes;
  c.name = req.contour;
  if (req.contour == "circle" || req.contour == "line") {
    if (!(req.feed > 0.0) || !std::isfinite(req.feed))
      throw std::runtime_error("feed must be finite and > 0 [m/s], got " +
                               std::to_string(req.feed));
    if (req.contour == "circle") {
      segments.push_back(circleFrom(here, req.radius, req.start_angle, !req.clockwise));
      if (!req.center.empty()) {
        if (req.center.size() != 2) throw std::runtime_error("center: expected x and y");
        if (!std::isfinite(req.center[0]) || !std::isfinite(req.center[1]))
          throw std::runtime_error("center: must be finite [m]");
        const Eigen::Vector3d centre(req.center[0], req.center[1], here.z());
        if ((segments.back().center() - centre).norm() > 1e-6) {
          std::ostringstream msg;
          msg << "center (" << centre.x() << ", " << centre.y() << ") m is not radius "
              << req.radius << " m from the axes at (" << here.x() << ", " << here.y()
              << ") m at start_angle " << req.start_angle << " rad";
          throw std::runtime_error(msg.str());
        }
      }
    } else {
      segments.push_back(lineFrom(here, req.length, req.angle));
    }
    feeds.push_back(req.feed);
  } else if (req.contour == "gcode") {
    c.feed = startProgram(req, here, c);
    c.trajectory = c.feed->program->plan(0);
    PartProgram read = c.feed->program->take();
    c.read_all = c.feed->program->ended();
    takePlan(c, *c.trajectory, 0, read);
    return;
  } else {
    throw std::runtime_error("contour: unknown '" + req.contour +
                             "' (expected circle, line or gcode)");
  }
  if (const auto problem = pathProblem(segments, here))
    throw std::runtime_error((problem->travel ? "the " + req.contour + " " : "the path ") +
                             problem->why);
  c.trajectory = std::make_shared<const Trajectory>(segments, feeds, config_.limits,
                                                    config_.sample_time, dwells, modes);
}

void TrajectoryGeneratorRos::programEvents(std::uint64_t cycle) {
  Contour& c = *contour_;
  const std::size_t at = c.runner->segment();
  for (; !c.events.empty() && c.events.front().before_move <= at; c.events.pop_front()) {
    const ProgramEvent& e = c.events.front();
    const std::string kind = pauses(e) ? ProgramEvent::kPause : e.kind;
    publishProgramEvent(e, kind, cycle);
    if (kind == ProgramEvent::kPause && c.runner->paused()) {
      c.paused_line = e.line;
      ROS_WARN("trajectory generator: %s %s: %s: paused, call trajectory/resume to go on",
               c.name.c_str(), c.where(e.line, e.file).c_str(), e.text.c_str());
    } else if (kind != ProgramEvent::kDwell) {
      ROS_INFO("trajectory generator: %s %s: %s %s%s", c.name.c_str(),
               c.where(e.line, e.file).c_str(), kind.c_str(), e.text.c_str(),
               kind == "spindle" || kind == "coolant" || kind == "tool" || kind == "output" ||
                       kind == "input" || kind == "other"
                   ? " (no machine for it here)"
                   : "");
    }
  }
}

void TrajectoryGeneratorRos::holdAtPauses(Contour& c) const {
  // Again at every plan: one read for a plan the runner did not take is held at with the next.
  for (const ProgramEvent& e : c.events)
    if (pauses(e) && !(c.read_all && e.before_move >= c.moves_read))
      c.runner->pauseBefore(e.before_move);
}

bool TrajectoryGeneratorRos::pauses(const ProgramEvent& e) const {
  return e.kind == ProgramEvent::kPause ||
         (e.kind == ProgramEvent::kOptionalPause && optional_stop_);
}

void TrajectoryGeneratorRos::publishProgramEvent(const ProgramEvent& e, const std::string& kind,
                                                 std::uint64_t cycle) {
  auto m = boost::make_shared<PartProgramEvent>();
  m->contour_id = contour_ ? contour_->id : 0;
  m->line = static_cast<std::uint32_t>(std::max(e.line, 0));
  if (contour_ && e.file < contour_->file_names.size()) m->file = contour_->file_names[e.file];
  m->kind = kind;
  m->text = e.text;
  m->seconds = e.seconds;
  m->cycle = cycle;
  program_event_pub_.publish(m);
}

void TrajectoryGeneratorRos::publishProgress(std::uint64_t cycle) {
  Contour& c = *contour_;
  auto m = boost::make_shared<ProgramProgress>();
  m->contour_id = c.id;
  m->name = c.name;
  const bool whole = !c.trajectory->more();
  m->segment = static_cast<std::uint32_t>(c.runner->segment());
  m->segments = static_cast<std::uint32_t>(whole ? c.trajectory->segments().size() : c.moves_read);
  if (!c.sources.empty()) {
    const Contour::Source& s = c.source();
    m->line = static_cast<std::uint32_t>(std::max(s.line, 0));
    m->file = c.file_names.at(s.file);
  }
  m->done = doneShare(c);
  m->elapsed = static_cast<double>(cycle - c.start_cycle) * c.trajectory->sampleTime();
  if (c.runner->done())
    m->time_left = 0.0;
  else if (whole)
    m->time_left = c.trajectory->duration() - c.trajectory->plannedTimeAt(c.runner->pathPosition());
  else  // at the pace so far
    m->time_left = m->done > 0.0 ? m->elapsed * (1.0 - m->done) / m->done : 0.0;
  m->paused = c.runner->paused();
  m->cycle = cycle;
  progress_pub_.publish(m);
}

double TrajectoryGeneratorRos::doneShare(Contour& c) const {
  if (c.runner->done()) return 1.0;
  if (!c.trajectory->more())
    return std::clamp(c.runner->pathPosition() / c.trajectory->length(), 0.0, 1.0);
  // A program planned as it runs: the line of its own file in execution over its lines.
  if (!c.sources.empty() && c.program_lines > 0 && c.source().file == 0)
    c.last_done = std::max(c.last_done, std::clamp(static_cast<double>(c.source().line) /
                                                       static_cast<double>(c.program_lines),
                                                   0.0, 1.0));
  return c.last_done;
}

bool TrajectoryGeneratorRos::onResume(std_srvs::Trigger::Request&,
                                      std_srvs::Trigger::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!contour_ || !contour_->runner->paused()) {
    res.success = false;
    res.message = contour_ ? contour_->name + " is not paused" : "no program runs";
    return true;
  }
  contour_->runner->resume();
  const ProgramEvent resumed{0, contour_->paused_line, PartProgramEvent::RESUMED, "", 0.0};
  publishProgramEvent(resumed, resumed.kind, next_reference_cycle_ ? *next_reference_cycle_ : 0);
  res.success = true;
  res.message = contour_->name + ": resumed after line " + std::to_string(contour_->paused_line);
  ROS_INFO("trajectory generator: %s", res.message.c_str());
  contour_->paused_line = 0;
  return true;
}

std::string TrajectoryGeneratorRos::whyNotRunnable() const {
  if (contour_)
    return "contour " + std::to_string(contour_->id) + " (" + contour_->name + ") is running";
  if (bridge_state_.empty()) return "no bridge status yet (bridge_status)";
  if (bridge_state_ != "running")
    return "the bridge is " + bridge_state_ +
           (bridge_reason_.empty() ? "" : " (" + bridge_reason_ + ")") + ": call recover first";
  if (!hold_valid_ || !next_reference_cycle_) return "no feedback from every axis yet";
  return "";
}

bool TrajectoryGeneratorRos::onRun(RunContour::Request& req, RunContour::Response& res) {
  std::unique_lock<std::mutex> lock(mutex_);
  const auto refuse = [&](const std::string& why) {  // with the lock held
    ++requests_refused_;
    res.success = false;
    res.message = why;
    ROS_WARN("trajectory generator: %s refused: %s", req.contour.c_str(), why.c_str());
    return true;
  };
  if (const std::string why = whyNotRunnable(); !why.empty()) return refuse(why);
  const Eigen::Vector3d here = hold_;
  // Read and planned without the lock, on this service's own thread: the references go on
  // meanwhile (a long program takes a while), then the state is looked at again.
  lock.unlock();
  Contour c;
  std::string failed;
  try {
    build(req, here, c);
  } catch (const std::exception& e) {
    failed = e.what();
  }
  lock.lock();
  if (!failed.empty()) return refuse(failed);
  if (const std::string why = whyNotRunnable(); !why.empty()) return refuse(why);
  if ((hold_ - here).norm() > 1e-9) return refuse("the axes moved while it was planned: run again");
  c.runner = std::make_unique<TrajectoryRunner>(c.trajectory, config_.max_override);
  c.runner->setOverride(override_);
  try {
    holdAtPauses(c);
  } catch (const DesignError& e) {
    return refuse(e.what());  // not where the path stops: a planner's fault, said as it is
  }
  c.id = next_id_++;
  pnh_.setParam("last_contour_id", static_cast<int>(c.id));
  c.start_cycle = *next_reference_cycle_;
  const std::uint64_t end_cycle = c.start_cycle + c.trajectory->cycles() - 1;
  publishPath(c, *c.trajectory, 0);

  const Trajectory& t = *c.trajectory;
  res.success = true;
  res.contour_id = c.id;
  res.start_cycle = c.start_cycle;
  res.end_cycle = end_cycle;
  res.duration = t.duration();
  res.streamed = t.more();
  std::ostringstream msg;
  if (t.more()) {
    msg << c.name << ": read and planned as it runs, " << t.segments().size()
        << " segments in its first plan";
  } else {
    msg << c.name << ": " << t.segments().size() << " segments, " << t.length() * 1e3 << " mm, "
        << t.duration() << " s at 100 %, " << t.stops() << " moves from rest";
    if (t.pieces().size() != t.segments().size())
      msg << ", run as " << t.pieces().size() << " pieces (G64 P Q)";
  }
  res.message = msg.str();
  contour_ = std::move(c);
  publishEvent(TrajectoryEvent::STARTED, contour_->start_cycle, res.message);
  ROS_INFO("trajectory generator: contour %u %s, cycles %lu-%lu", contour_->id, res.message.c_str(),
           static_cast<unsigned long>(res.start_cycle), static_cast<unsigned long>(end_cycle));
  return true;
}

void TrajectoryGeneratorRos::publishEvent(const std::string& event, std::uint64_t cycle,
                                          const std::string& message) {
  // Published as a pointer, like every message of the cycle: delivered in-process at once, in
  // order with the references (a message published by value waits for the poll thread).
  auto e = boost::make_shared<TrajectoryEvent>();
  e->event = event;
  e->contour_id = contour_ ? contour_->id : 0;
  e->name = contour_ ? contour_->name : "";
  e->start_cycle = contour_ ? contour_->start_cycle : 0;
  e->cycle = cycle;
  e->message = message;
  event_pub_.publish(e);
  last_event_ = event + " " + e->name;
}

void TrajectoryGeneratorRos::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!last_cycle_)
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no feedback yet");
  else if (contour_)
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "running " + contour_->name);
  else
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "idle");
  stat.add("last cycle", last_cycle_ ? std::to_string(*last_cycle_) : "none");
  stat.add("feed override", override_);
  stat.add("contour id", contour_ ? contour_->id : 0u);
  stat.add("contours done", contours_done_);
  stat.add("contours aborted", contours_aborted_);
  stat.add("requests refused", requests_refused_);
  stat.add("overrides rejected", overrides_rejected_);
  stat.add("cycles skipped", skipped_cycles_);
  stat.add("cycle master restarts", restarts_);
  stat.add("feedback refused (cycle far off)", feedback_refused_);
  stat.add("last event", last_event_);
  stat.add("program plans made", plans_made_);
  stat.add("program plans late (stopped for)", plans_late_);
  if (contour_ && !contour_->sources.empty()) {
    stat.add("program line", contour_->where(contour_->source()));
    stat.add("program done [%]", 100.0 * doneShare(*contour_));
    stat.add("program segments read", contour_->moves_read);
    stat.add("paused", contour_->runner->paused()
                           ? "yes, at line " + std::to_string(contour_->paused_line)
                           : "no");
  }
  stat.add("bridge", bridge_state_);
}

}  // namespace pmfbc_motion
