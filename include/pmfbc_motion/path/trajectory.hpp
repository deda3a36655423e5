// A path of segments run as jerk-limited moves, sampled at the cycle time: the reference r(k) of
// every cycle. Before the start it is the start point, after the end the end point, so a
// trajectory can be sampled ahead by the ZPETC preview. A dwell (G4) holds at rest before a
// segment or after the last. TrajectoryRunner samples the same moves cycle by cycle under a feed
// override, and holds before a segment until resumed (M0, M1).
//
// Each segment's end is run under its path mode (path_mode.hpp): exact stop ends at rest; exact
// path and continuous go on through a joint at the speed the joint allows; continuous first
// merges runs of short lines within Q (naive_cam.hpp) and blends corners within P where that
// saves time (corner_blend.hpp: G2, between lines and arcs alike, its speed capped by its
// curvature and the rate of change of its curvature). A joint where the path turns by an angle
// theta, or its curvature changes by dk, allows at most the speed that changes the velocity by
// jerk * Ts^2 and the acceleration by jerk * Ts within a cycle (the tangential jerk): the speed
// v <= jerk Ts^2 / theta and v^2 <= jerk Ts / dk; below jerk Ts^2 (a turn of more than a radian)
// the joint is a stop. The look-ahead plans
// every joint's speed over the whole path (a backward and a forward pass) so that each move between
// stops can slow to the next joint's speed within its length; every move is an S-curve from its
// entry speed to its exit speed at zero acceleration.
//
// A long program is planned in parts (path_stream.hpp): a plan of a window of segments that more
// segments follow starts at the speed the plan before it left off at, ends at rest after its last
// segment as if the program ended there, and says up to which joint it is final (cut()): where no
// segment after the window could change a speed, a merge or a blend. The runner goes on into the
// next plan at that joint, so a program run in parts gives the samples of the whole.
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "pmfbc_motion/path/naive_cam.hpp"
#include "pmfbc_motion/path/path_mode.hpp"
#include "pmfbc_motion/path/s_curve.hpp"
#include "pmfbc_motion/path/segment.hpp"

namespace pmfbc_motion {

struct PathLimits {
  double acceleration = 1.0;  // tangential [m/s^2]
  double jerk = 20.0;         // tangential [m/s^3]
  // Per machine axis (x, y, z); infinite = no limit.
  Eigen::Vector3d axis_velocity =
      Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d axis_acceleration =
      Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  // The jerk each axis may see [m/s^3]: half of it for the motion along a segment, a quarter each
  // for the velocity and the acceleration step at a joint (a cycle's worth).
  Eigen::Vector3d axis_jerk = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
};

// What one segment runs under. On a line, axis i moves |t_i| of the path: the speed is capped at
// min v_i / |t_i| and the tangential acceleration at min a_i / |t_i|. On an arc, an axis's
// velocity is at most the path speed and its acceleration at most sqrt(a_t^2 + (v^2/R)^2): the
// speed is capped so that the centripetal part v^2/R stays within half of the smallest axis
// acceleration of the plane, and the tangential acceleration at sqrt(a^2 - (v_cap^2/R)^2); on a
// helix the normal axis moves |rise| / length of the path and is capped as on a line. The caps
// hold for any speed up to max_velocity, so a feed override cannot break them. An axis jerk J
// (half of axis_jerk) caps the tangential jerk at J / |t_i| on a line; on an arc or a blend, where
// an axis's jerk is at most j + v^3 k^2 + 3 a v k (+ v^3 |dk/ds| on a blend), each term at a third
// (a quarter on a blend) of J.
struct SegmentLimits {
  MotionLimits motion;  // velocity = min(feed, max_velocity)
  double feed;          // as programmed [m/s]
  double max_velocity;  // [m/s] the most any override may ask for
};
SegmentLimits segmentLimits(const Segment& segment, double feed, const PathLimits& limits);

// How a plan joins the program around it (path_stream.hpp).
struct PathContinuation {
  double entry_speed = 0.0;  // [m/s] at the first segment's start (0: from rest)
  bool more = false;         // segments follow the last one: find the cut
  // A blend before the first segment in the plan before: the first piece (the segment, or the
  // naive-CAM run it starts) starts `trim` [m] in, where that blend ended.
  double trim = 0.0;
};

class Trajectory {
 public:
  // One feed per segment; `dwells` empty or one per segment and one more: [s] at rest before
  // segment i (dwells[n]: after the last); `modes` empty (every segment an exact stop) or one per
  // segment: how its end joins the next (the last always ends at rest). Throws DesignError for no
  // segments, a feed that is not finite and > 0, a dwell that is not finite and >= 0, a tolerance
  // that is not finite and >= 0, invalid limits, a sample time that is not > 0, or an entry speed
  // that is negative, above the first segment's speed or into a dwell.
  Trajectory(std::vector<Segment> segments, std::vector<double> feeds, const PathLimits& limits,
             double sample_time, std::vector<double> dwells = {},
             std::vector<SegmentMode> modes = {}, const PathContinuation& continuation = {});
  // Every segment at limits.velocity, no axis limits.
  Trajectory(const std::vector<Segment>& segments, const MotionLimits& limits, double sample_time,
             const std::vector<double>& feeds = {});

  // Cycles from the first sample (k = 0, at rest on the start) to the first at rest on the end
  // (after the last dwell; a pause of the runner is not counted).
  std::size_t cycles() const { return cycles_; }
  double duration() const { return duration_; }
  double sampleTime() const { return ts_; }
  Eigen::Vector3d at(std::int64_t k) const;
  // The programmed segments, and what each one runs under.
  const std::vector<Segment>& segments() const { return segments_; }
  const std::vector<SegmentLimits>& limits() const { return limits_; }
  double dwellBefore(std::size_t segment) const { return dwells_[segment]; }  // [s], n: after
  double length() const { return ends_.back(); }  // of the programmed segments
  // The path as it runs: the programmed segments, runs of them merged (naive CAM), corners
  // blended.
  const std::vector<PathPiece>& pieces() const { return pieces_; }
  // S-curves, each from its entry speed to its exit speed (0 at a stop); how many of them start at
  // rest; whether the path is at rest before a segment (where a pause may hold it).
  std::size_t moves() const { return moves_.size(); }
  std::size_t stops() const;
  // Every joint between two moves, in order: the programmed segment it ends, its speed at 100 %
  // (0: a stop) and the lower of the two moves' feeds [m/s].
  struct Joint {
    std::size_t segment;
    double speed, feed;
  };
  std::vector<Joint> joints() const;
  bool startsAtRest(std::size_t segment) const { return restBefore(segment).has_value(); }
  // The time [s] at 100 % at which the path reaches programmed arc length s: what a progress
  // estimate needs, not a sample.
  double plannedTimeAt(double s) const;
  // Shortest distance from p to the programmed path.
  double distance(const Eigen::Vector3d& p) const;
  double entrySpeed() const { return entry_speed_; }
  // A plan with more segments after it: the last joint up to which it is final, the move that
  // starts there (the next plan starts with `segment` at `speed`, `trim` into it where a blend
  // before it ends). Empty for the program's last plan, and for a plan no joint of which is
  // final (its window is within a stop of its end).
  struct Cut {
    std::size_t move, segment;
    double speed;
    double trim;
  };
  const std::optional<Cut>& cut() const { return cut_; }
  bool more() const { return more_; }

 private:
  friend class TrajectoryRunner;
  // Pieces [first, last] run as one S-curve over their summed length.
  struct Move {
    std::size_t first_piece, last_piece;
    double length;        // [m] as it runs
    double start;         // [m] as it runs, from the path's start
    MotionLimits motion;  // velocity: at 100 %
    double feed;          // [m/s] as programmed
    double max_velocity;  // [m/s] the most any override may ask for
    double exit_speed;    // [m/s] at the joint after it (0: a stop)
    double dwell;         // [s] at rest before it
  };
  // Move m's target under a feed override, and the S-curve from entry speed v_in.
  MotionLimits target(std::size_t m, double feed_override) const;
  double exitSpeed(std::size_t m, double feed_override) const;
  SCurve plan(std::size_t m, double v_in, double feed_override) const;
  // Planned arc length (as it runs) to programmed arc length; the segment at programmed s.
  double programmed(double run_s) const;
  std::size_t segmentAt(double s) const;
  // What a piece stands for: programmed arc length [from, to]; its dwell before, its feed, and
  // whether the path stops after it.
  struct Span {
    double from, to, dwell, feed;
    bool stop_after;
  };
  double jointSpeed(const Segment& a, const Segment& b, const PathLimits& limits) const;
  // The move that starts at rest at the start of `segment`, if one does.
  std::optional<std::size_t> restBefore(std::size_t segment) const;
  void blendCorners(const PathLimits& limits, const std::vector<SegmentMode>& modes);
  void planMoves(const PathLimits& limits);
  void findCut(const std::vector<double>& caps);

  std::vector<Segment> segments_;
  std::vector<SegmentLimits> limits_;
  std::vector<double> ends_;    // programmed arc length at the end of each segment (front: 0)
  std::vector<double> dwells_;  // one per segment and one after the last
  std::vector<PathPiece> pieces_;
  std::vector<Span> spans_;         // one per piece
  std::vector<double> piece_ends_;  // arc length as it runs at each piece's end (front: 0)
  std::vector<Move> moves_;
  std::vector<SCurve> curves_;  // one per move, at 100 %
  std::vector<double> starts_;  // start time of each curve
  double duration_ = 0.0;
  double ts_;
  std::size_t cycles_ = 0;
  double entry_speed_ = 0.0;
  bool more_ = false;
  double trim_ = 0.0;  // PathContinuation's
  std::optional<Cut> cut_;
};

// Samples a trajectory one cycle after the other under a feed override (a scale of every
// segment's feed, 0 = feed hold, up to max_override): a change re-plans the move from its current
// speed and acceleration, so the feed changes smoothly and no limit of the trajectory is broken
// (the override never raises a segment above its max_velocity, nor a joint above its speed). With
// the override at 1 it gives exactly Trajectory::at(k). A program planned in parts runs from one
// plan into the next offered at its cut; segments and path positions count from the program's
// start. Not realtime-safe only in its constructor and in pauseBefore().
class TrajectoryRunner {
 public:
  explicit TrajectoryRunner(const Trajectory& trajectory, double max_override = 1.5);
  explicit TrajectoryRunner(std::shared_ptr<const Trajectory> first, double max_override = 1.5);

  // Throws DesignError outside [0, max_override] or for a non-finite scale.
  void setOverride(double scale);
  double feedOverride() const { return override_; }
  // The sample of the next cycle (k = 0, 1, ...).
  Eigen::Vector3d next() noexcept;
  // Holds at rest before program segment `segment` (after its dwell) until resume(); before the
  // first sample, also before the first move. Throws DesignError for a segment not ahead in the
  // program, and for one of the plan in force or the one offered that the plan does not stop before
  // (Trajectory::startsAtRest); a later segment is held at when its plan comes (where that plan
  // does not stop, it is not).
  void pauseBefore(std::size_t segment);
  bool paused() const { return paused_; }
  void resume() { paused_ = false; }
  // The programmed segment in execution, from the program's start (its count once every segment
  // has run).
  std::size_t segment() const { return segment_base_ + segment_; }
  // The last sample returned was at rest on the end point, after the last dwell.
  bool done() const { return move_ >= plan_->moves_.size() && end_reached_ && !plan_->more(); }
  std::int64_t cycle() const { return k_; }
  // Programmed arc length from the program's start to the last sample returned [m].
  double pathPosition() const { return length_base_ + path_position_; }

  // A program planned in parts (path_stream.hpp). The next plan the runner can take: from program
  // segment `segment` at `speed` (the present plan's cut; once the runner has gone past the cut
  // without a next plan, or for a plan with no cut, the present plan's end at rest). Empty for the
  // program's last plan and once a plan is offered.
  struct NextPlan {
    std::size_t segment;
    double speed;
    double trim;  // Trajectory::Cut's: where in the segment it starts
  };
  std::optional<NextPlan> wanted() const;
  // Takes `next`, the plan of the program's segments from `first_segment` on, if it starts where
  // wanted() says (that segment, that entry speed and trim); false (and nothing changes) when it
  // does not, e.g. a plan from the cut offered once the runner has gone past it. The plan in force
  // is released when the runner leaves it: a caller that keeps its own reference frees it
  // elsewhere.
  bool offer(std::shared_ptr<const Trajectory> next, std::size_t first_segment);
  // Times the runner went past a cut with no next plan, stopping at the present plan's end.
  std::size_t starved() const { return starved_; }
  // At rest on the end of a plan that more of the program follows, with no next plan yet.
  bool waiting() const { return move_ >= plan_->moves_.size() && plan_->more() && !next_; }

 private:
  void replan(double t) noexcept;
  void enter(double t, double v_in) noexcept;
  void adopt(double t, double v_in) noexcept;  // next_ from its first move
  Eigen::Vector3d heldAtStart(double t) noexcept;
  Eigen::Vector3d pointAt(double run_s) noexcept;
  // The plan's moves the runner holds before (per move, from the program's pauses).
  std::vector<bool> pausesOf(const Trajectory& plan, std::size_t base) const;

  std::shared_ptr<const Trajectory> own_;  // the plan in force when the runner shares it
  const Trajectory* plan_;
  std::shared_ptr<const Trajectory> next_;  // offered, from the cut or the end
  std::size_t next_base_ = 0;
  double next_length_base_ = 0.0;
  std::size_t segment_base_ = 0;  // the plan's first segment in the program
  double length_base_ = 0.0;      // [m] programmed arc length before it
  double max_override_;
  double override_ = 1.0;
  bool replan_ = false;

  std::size_t move_ = 0;
  std::size_t segment_ = 0;
  std::size_t piece_ = 0;                    // the piece the last sample was on
  std::vector<bool> pauses_;                 // per move of the plan in force
  std::vector<std::size_t> pause_segments_;  // program segments, sorted
  bool paused_ = false;
  bool end_reached_ = false;
  bool past_cut_ = false;  // in the plan's moves after its cut, with no next plan
  std::size_t starved_ = 0;
  SCurve curve_;
  double move_start_ = 0.0;   // [s] time of curve_'s start
  double move_offset_ = 0.0;  // [m] where in the move curve_ starts
  std::int64_t k_ = 0;
  double end_time_ = 0.0;  // [s] at rest on the end, after the last dwell
  double path_position_ = 0.0;
};

}  // namespace pmfbc_motion
