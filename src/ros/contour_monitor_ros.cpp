#include "contour_monitor_ros.hpp"

#include <pmfbc_motion/ContourError.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "cell_names.hpp"
#include "path_conversion.hpp"
#include "pmfbc_motion/config/machine_config.hpp"
#include "pmfbc_motion/design/design_error.hpp"
#include "typed_param.hpp"

namespace pmfbc_motion {
namespace {

std_msgs::ColorRGBA colour(double r, double g, double b) {
  std_msgs::ColorRGBA c;
  c.r = static_cast<float>(r);
  c.g = static_cast<float>(g);
  c.b = static_cast<float>(b);
  c.a = 1.0f;
  return c;
}

}  // namespace

ContourMonitorRos::ContourMonitorRos(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh) {
  std::string config;
  if (!pnh_.getParam("config", config))
    throw std::invalid_argument(pnh_.resolveName("config") + ": required (the machine config)");
  axes_ = loadMachineConfig(config).machine.axis_names;
  if (axes_.size() > 3)
    throw std::invalid_argument("contour monitor: at most 3 axes (X, Y, Z), the config has " +
                                std::to_string(axes_.size()));
  int settle = 300;
  typedParam(pnh_, "settle_cycles", settle, 300);
  if (settle < 0)
    throw std::invalid_argument(pnh_.resolveName("settle_cycles") + ": must be >= 0, got " +
                                std::to_string(settle));
  settle_cycles_ = static_cast<std::uint64_t>(settle);
  double marker_rate = 20.0;
  typedParam(pnh_, "marker_rate", marker_rate, 20.0);
  if (!(marker_rate >= 0.0) || !std::isfinite(marker_rate))
    throw std::invalid_argument(pnh_.resolveName("marker_rate") + ": must be >= 0 [Hz]");
  int max_points = 4000;
  typedParam(pnh_, "max_marker_points", max_points, 4000);
  if (max_points < 2)
    throw std::invalid_argument(pnh_.resolveName("max_marker_points") + ": must be >= 2");
  max_marker_points_ = static_cast<std::size_t>(max_points);
  typedParam(pnh_, "color_scale", color_scale_, 0.0);
  if (!(color_scale_ >= 0.0) || !std::isfinite(color_scale_))
    throw std::invalid_argument(pnh_.resolveName("color_scale") + ": must be >= 0 [m]");
  typedParam(pnh_, "frame_id", frame_id_, "machine");
  typedParam(pnh_, "record_dir", record_dir_, "");
  double magnification = 100.0;
  typedParam(pnh_, "magnification", magnification, 100.0);
  pnh_.setParam("magnification", magnification);

  const std::size_t n = axes_.size();
  reference_cycle_.assign(n, {});
  for (auto& c : reference_cycle_) c.fill(UINT64_MAX);
  reference_value_.assign(n, {});
  feedback_cycle_.assign(n, 0);
  feedback_position_.assign(n, 0.0);
  feedback_seen_.assign(n, false);
  far_.assign(n, FarCycles());
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  for (std::size_t i = 0; i < n; ++i) {
    subs_.push_back(nh_.subscribe<AxisReference>(
        axes_[i] + "/reference", kQueue,
        [this, i](const AxisReference::ConstPtr& m) { onReference(i, m); }, ros::VoidConstPtr(),
        hints));
    subs_.push_back(nh_.subscribe<AxisFeedback>(
        axes_[i] + "/feedback", kQueue,
        [this, i](const AxisFeedback::ConstPtr& m) { onFeedback(i, m); }, ros::VoidConstPtr(),
        hints));
  }
  subs_.push_back(nh_.subscribe("path", 100, &ContourMonitorRos::onPath, this));  // parts
  subs_.push_back(nh_.subscribe("trajectory/events", 20, &ContourMonitorRos::onEvent, this));
  subs_.push_back(nh_.subscribe("design", 5, &ContourMonitorRos::onDesign, this));
  // A long outgoing queue: a subscriber over TCP must not lose cycles in lockstep bursts.
  error_pub_ = nh_.advertise<ContourError>("contour_error", 10000);
  report_pub_ = nh_.advertise<ContourReport>("report", 10, true);
  marker_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("contour_markers", 2);
  updater_.setHardwareID(hardwareId(nh_.getNamespace()));
  updater_.add("contour monitor", this, &ContourMonitorRos::diagnose);
  diag_timer_ = nh_.createWallTimer(
      ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { updater_.force_update(); });
  if (marker_rate > 0.0)
    marker_timer_ = nh_.createWallTimer(ros::WallDuration(1.0 / marker_rate),
                                        [this](const ros::WallTimerEvent&) { publishMarkers(); });
}

ContourMonitorRos::~ContourMonitorRos() {
  queue_.stop();  // before the publishers and the runs its callbacks use (own_callback_queue.hpp)
}

void ContourMonitorRos::onDesign(const CellDesignCoefficients::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex_);
  designs_.emplace_back(m->switch_cycle, m->case_name);
}

namespace {

// A path message's segments and their tolerances; throws DesignError for a segment it refuses.
void segmentsOf(const ProgrammedPath& m, std::vector<Segment>* segments,
                std::vector<double>* tolerance) {
  for (const PathSegment& s : m.segments) {
    segments->push_back(fromMsg(s));
    tolerance->push_back(s.tolerance);
  }
}

}  // namespace

void ContourMonitorRos::onPath(const ProgrammedPath::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (m->first_segment > 0) {
    onPathPart(*m);
    return;
  }
  if (run_ && run_->active) finish("aborted");  // a new contour before the last one was measured
  std::vector<Segment> segments;
  std::vector<double> tolerance;
  try {
    segmentsOf(*m, &segments, &tolerance);
    Run r;
    r.metrics = std::make_unique<ContourMetrics>(segments, tolerance);
    for (const geometry_msgs::PoseStamped& p : displayPath(segments, frame_id_).poses)
      r.programmed.push_back(p.pose.position);
    r.path = *m;
    r.path.segments.clear();  // held by the metrics
    r.segments = segments.size();
    run_ = std::move(r);
  } catch (const DesignError& e) {
    ROS_ERROR("contour monitor: %s: contour %u rejected: %s",
              subs_[2 * axes_.size()].getTopic().c_str(), m->contour_id, e.what());
    ++paths_rejected_;
    return;
  }
  if (!record_dir_.empty()) {
    const std::string file = record_dir_ + "/contour_" + std::to_string(m->contour_id) + ".csv";
    run_->record.open(file);
    if (!run_->record) ROS_ERROR("contour monitor: ~record_dir: cannot write %s", file.c_str());
    run_->record << "# contour " << m->contour_id << " " << m->name << ", feed " << m->feed
                 << " m/s\ncycle";
    for (const std::string& a : axes_) run_->record << ",r_" << a;
    for (const std::string& a : axes_) run_->record << ",a_" << a;
    run_->record << ",contour_error,tracking_error\n";
  }
  run_->next_cycle = m->start_cycle;
  catchUp();  // the cycles of the contour that ran before its path arrived
}

// A later part of a program's path: measured against with the parts before it (the last
// kPathKept segments), its points added to the markers (the latest kMaxProgrammedPoints).
void ContourMonitorRos::onPathPart(const ProgrammedPath& m) {
  if (!run_ || !run_->active || run_->path.contour_id != m.contour_id ||
      m.first_segment != run_->segments) {
    ROS_ERROR(
        "contour monitor: %s: part of contour %u from segment %u does not follow the path "
        "measured (contour %u, %zu segments): ignored",
        subs_[2 * axes_.size()].getTopic().c_str(), m.contour_id, m.first_segment,
        run_ ? run_->path.contour_id : 0u, run_ ? run_->segments : 0u);
    ++paths_rejected_;
    return;
  }
  Run& r = *run_;
  try {
    std::vector<Segment> segments;
    std::vector<double> tolerance;
    segmentsOf(m, &segments, &tolerance);
    r.metrics->extend(segments, tolerance, kPathKept);
    for (const geometry_msgs::PoseStamped& p : displayPath(segments, frame_id_).poses)
      r.programmed.push_back(p.pose.position);
    if (r.programmed.size() > kMaxProgrammedPoints)
      r.programmed.erase(r.programmed.begin(), r.programmed.end() - static_cast<std::ptrdiff_t>(
                                                                        kMaxProgrammedPoints / 2));
    r.segments += segments.size();
  } catch (const DesignError& e) {
    ROS_ERROR("contour monitor: contour %u: part from segment %u rejected: %s", m.contour_id,
              m.first_segment, e.what());
    ++paths_rejected_;
    return;
  }
  r.path.end_cycle = m.end_cycle;
  r.path.more = m.more;
  r.path.feed = std::max(r.path.feed, m.feed);
  r.path.length += m.length;
}

void ContourMonitorRos::onEvent(const TrajectoryEvent::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!run_ || !run_->active || m->contour_id != run_->path.contour_id) return;
  if (m->event == TrajectoryEvent::DONE) {
    run_->end_cycle = m->cycle + settle_cycles_;
    if (run_->next_cycle > *run_->end_cycle + 1) {
      ROS_WARN(
          "contour monitor: the done event of contour %u came more than %lu cycles late: the "
          "report has %lu samples more",
          m->contour_id, static_cast<unsigned long>(kEventLag),
          static_cast<unsigned long>(run_->next_cycle - *run_->end_cycle - 1));
      ++late_events_;
      finish("complete");
      return;
    }
    catchUp();
  }
  if (m->event == TrajectoryEvent::ABORTED) {
    catchUp(true);
    if (run_->active) finish("aborted");
  }
}

void ContourMonitorRos::onReference(std::size_t axis, const AxisReference::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::size_t slot = m->cycle % kReferenceSlots;
  reference_cycle_[axis][slot] = m->cycle;
  reference_value_[axis][slot] = m->position;
}

void ContourMonitorRos::onFeedback(std::size_t axis, const AxisFeedback::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex_);
  // Far ahead of the newest cycle measured: not the cycle master's (CycleJoin's rule), and taken
  // it would read as a restart at the next real cycle; a run of them is (this monitor lagged).
  if (newest_cycle_ && m->cycle > *newest_cycle_ && FarCycles::far(*newest_cycle_, m->cycle)) {
    if (!far_[axis].resyncs(m->cycle)) {
      ++feedback_refused_;
      ROS_ERROR_THROTTLE(1.0,
                         "contour monitor: refused feedback of cycle %lu, more than %lu cycles "
                         "from cycle %lu",
                         static_cast<unsigned long>(m->cycle),
                         static_cast<unsigned long>(FarCycles::kMaxDistance),
                         static_cast<unsigned long>(*newest_cycle_));
      return;
    }
  } else {
    far_[axis].near();
  }
  feedback_cycle_[axis] = m->cycle;
  feedback_position_[axis] = m->position;
  feedback_seen_[axis] = true;
  const std::uint64_t k = m->cycle;
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  const std::size_t slot = k % kReferenceSlots;
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    if (!feedback_seen_[i] || feedback_cycle_[i] != k) return;
    const Eigen::Index j = static_cast<Eigen::Index>(i);
    a[j] = feedback_position_[i];
    if (reference_cycle_[i][slot] != k) return;  // not measurable without its reference
    r[j] = reference_value_[i][slot];
  }
  tool_ = a;
  if (!a.allFinite() || !r.allFinite()) {
    ++non_finite_samples_;
    ROS_WARN_THROTTLE(1.0,
                      "contour monitor: cycle %lu has a non-finite reference or feedback: "
                      "not measured",
                      static_cast<unsigned long>(k));
    return;
  }
  if (newest_cycle_ && k < *newest_cycle_) {
    // Only a restarted cycle master goes back (each axis's feedback comes in order): the old
    // numbering's samples are gone, and so is a contour of it.
    ROS_WARN("contour monitor: the cycle master restarted (cycle %lu after %lu)",
             static_cast<unsigned long>(k), static_cast<unsigned long>(*newest_cycle_));
    ++restarts_;
    catchUp(true);
    if (run_ && run_->active) finish("aborted");
    for (Sample& old : samples_) old.cycle = UINT64_MAX;
  }
  samples_[slot] = Sample{k, r, a};
  newest_cycle_ = k;
  catchUp();
}

void ContourMonitorRos::catchUp(bool to_newest) {
  if (!run_ || !run_->active || !newest_cycle_) return;
  Run& run = *run_;
  const std::uint64_t newest = *newest_cycle_;
  // The oldest cycle still in the ring; older ones of this contour are lost (counted).
  if (newest >= kReferenceSlots && run.next_cycle + kReferenceSlots <= newest) {
    const std::uint64_t oldest = newest - kReferenceSlots + 1;
    lost_samples_ += oldest - run.next_cycle;
    run.next_cycle = oldest;
  }
  for (; run.active && run.next_cycle <= newest; ++run.next_cycle) {
    const std::uint64_t k = run.next_cycle;
    if (run.end_cycle && k > *run.end_cycle) {
      finish("complete");
      return;
    }
    // Past the planned end (settling included) the done event decides where the report ends:
    // wait for it up to kEventLag cycles, so that a late event (a subscription that connected
    // late, a busy machine) still gives the report of exactly its cycles.
    if (!run.end_cycle && !to_newest && k > run.path.end_cycle + settle_cycles_ &&
        newest - k < kEventLag)
      return;
    const Sample& s = samples_[k % kReferenceSlots];
    if (s.cycle == k) measure(k, s.reference, s.actual);
  }
  if (run.active && run.end_cycle && run.next_cycle > *run.end_cycle) finish("complete");
}

void ContourMonitorRos::measure(std::uint64_t k, const Eigen::Vector3d& r,
                                const Eigen::Vector3d& a) {
  Run& run = *run_;
  run.last_cycle = k;
  const double e = run.metrics->add(r, a);
  auto msg = boost::make_shared<ContourError>();
  msg->cycle = k;
  msg->contour_id = run.path.contour_id;
  msg->contour_error = e;
  msg->tracking_error = (r - a).norm();
  for (std::size_t i = 0; i < axes_.size(); ++i)
    msg->tracking_error_axis.push_back(r[static_cast<Eigen::Index>(i)] -
                                       a[static_cast<Eigen::Index>(i)]);
  error_pub_.publish(msg);
  if (run.record.is_open()) {
    run.record << k;
    for (std::size_t i = 0; i < axes_.size(); ++i)
      run.record << "," << r[static_cast<Eigen::Index>(i)];
    for (std::size_t i = 0; i < axes_.size(); ++i)
      run.record << "," << a[static_cast<Eigen::Index>(i)];
    char buf[64];
    std::snprintf(buf, sizeof(buf), ",%.9g,%.9g\n", e, msg->tracking_error);
    run.record << buf;
  }
  const std::uint64_t planned = run.path.end_cycle - run.path.start_cycle + settle_cycles_ + 1;
  const std::uint64_t stride = std::max<std::uint64_t>(1, planned / max_marker_points_ + 1);
  if ((k - run.path.start_cycle) % stride == 0) {
    run.actual.push_back(a);
    run.actual_error.push_back(e);
    run.magnified_base.push_back(run.metrics->closest(a));
  }
}

void ContourMonitorRos::finish(const std::string& status) {
  Run& run = *run_;
  const ContourFigures f = run.metrics->figures();
  // The design in force at the start (looked up now: the latched design may connect late).
  run.case_name = "?";
  for (const auto& [cycle, name] : designs_)
    if (cycle <= run.path.start_cycle) run.case_name = name;
  ContourReport rep;
  rep.contour_id = run.path.contour_id;
  rep.name = run.path.name;
  rep.case_name = run.case_name;
  rep.status = status;
  rep.feed = run.path.feed;
  rep.start_cycle = run.path.start_cycle;
  rep.end_cycle = run.last_cycle;
  rep.samples = f.samples;
  rep.contour_rms = f.contour_rms;
  rep.contour_max = f.contour_max;
  rep.beyond_tolerance_max = f.beyond_tolerance_max;
  rep.tracking_rms = f.tracking_rms;
  rep.tracking_max = f.tracking_max;
  for (std::size_t i = 0; i < axes_.size(); ++i)
    rep.tracking_rms_axis.push_back(f.tracking_rms_axis[static_cast<Eigen::Index>(i)]);
  rep.circle = f.circle;
  rep.roundness = f.roundness;
  rep.circular_deviation = f.circular_deviation;
  report_pub_.publish(rep);
  ++reports_;
  ROS_INFO(
      "contour report | id %u | case %s | %s | %.0f mm/min | %s | contour RMS %.4f max %.4f mm, "
      "beyond the tolerance %.4f mm | tracking RMS %.4f max %.4f mm | roundness %.4f mm | "
      "circular deviation %.4f mm | %lu samples",
      rep.contour_id, rep.case_name.c_str(), rep.name.c_str(), rep.feed * 6e4, status.c_str(),
      rep.contour_rms * 1e3, rep.contour_max * 1e3, rep.beyond_tolerance_max * 1e3,
      rep.tracking_rms * 1e3, rep.tracking_max * 1e3, rep.roundness * 1e3,
      rep.circular_deviation * 1e3, static_cast<unsigned long>(rep.samples));
  // Stop measuring; the run's markers stay on screen until the next contour.
  run.active = false;
  run.record.close();
}

void ContourMonitorRos::publishMarkers() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (marker_pub_.getNumSubscribers() == 0) return;
  double magnification = 100.0;
  pnh_.getParamCached("magnification", magnification);
  if (!std::isfinite(magnification)) magnification = 100.0;
  visualization_msgs::MarkerArray array;
  const auto marker = [&](const std::string& ns, int type, double width) {
    visualization_msgs::Marker m;
    m.header.frame_id = frame_id_;  // stamp 0: the latest transform
    m.ns = ns;
    m.id = 0;
    m.type = type;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    m.scale.x = width;
    m.scale.y = width;
    m.scale.z = width;
    m.color = colour(0.8, 0.8, 0.8);
    return m;
  };
  visualization_msgs::Marker tool = marker("tool", visualization_msgs::Marker::SPHERE, 2e-3);
  tool.pose.position = toPoint(tool_);
  tool.color = colour(0.2, 0.4, 1.0);
  array.markers.push_back(tool);
  if (run_) {
    const Run& run = *run_;
    visualization_msgs::Marker programmed =
        marker("programmed", visualization_msgs::Marker::LINE_STRIP, 3e-4);
    programmed.points = run.programmed;
    array.markers.push_back(programmed);
    if (run.actual.size() >= 2) {
      double scale = color_scale_;
      if (scale <= 0.0)
        scale = std::max(1e-9, *std::max_element(run.actual_error.begin(), run.actual_error.end()));
      visualization_msgs::Marker actual =
          marker("actual", visualization_msgs::Marker::LINE_STRIP, 4e-4);
      visualization_msgs::Marker magnified =
          marker("error_magnified", visualization_msgs::Marker::LINE_STRIP, 4e-4);
      magnified.color = colour(1.0, 0.5, 0.0);
      for (std::size_t i = 0; i < run.actual.size(); ++i) {
        actual.points.push_back(toPoint(run.actual[i]));
        const double t = std::min(1.0, run.actual_error[i] / scale);
        actual.colors.push_back(colour(t, 1.0 - t, 0.0));
        magnified.points.push_back(toPoint(
            run.magnified_base[i] + magnification * (run.actual[i] - run.magnified_base[i])));
      }
      array.markers.push_back(actual);
      array.markers.push_back(magnified);
    }
  }
  marker_pub_.publish(array);
}

void ContourMonitorRos::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (lost_samples_ + late_events_ + non_finite_samples_ > 0)
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "samples lost or not measured");
  else if (run_ && run_->active)
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "measuring " + run_->path.name);
  else
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "idle");
  stat.add("newest cycle", newest_cycle_ ? std::to_string(*newest_cycle_) : "none");
  stat.add("contour id", run_ ? run_->path.contour_id : 0u);
  stat.add("reports", reports_);
  stat.add("non-finite samples", non_finite_samples_);
  stat.add("samples lost", lost_samples_);
  stat.add("late done events", late_events_);
  stat.add("paths rejected", paths_rejected_);
  stat.add("cycle master restarts", restarts_);
  stat.add("feedback refused (cycle far off)", feedback_refused_);
}

}  // namespace pmfbc_motion
