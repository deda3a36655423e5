#include "pmfbc_motion/path/trajectory.hpp"

#include <algorithm>
#include <cmath>

#include "pmfbc_motion/design/design_error.hpp"
#include "pmfbc_motion/path/corner_blend.hpp"

namespace pmfbc_motion {
namespace {

// The machine axes an arc turns in, and the normal one (a helix rises along it).
std::array<int, 3> planeAxes(const Segment& arc) {
  switch (arc.plane()) {
    case Plane::kYZ:
      return {1, 2, 0};
    case Plane::kZX:
      return {0, 2, 1};
    case Plane::kXY:
      break;
  }
  return {0, 1, 2};
}

PathLimits fromMotion(const MotionLimits& l) {
  PathLimits p;
  p.acceleration = l.acceleration;
  p.jerk = l.jerk;
  return p;
}

}  // namespace

SegmentLimits segmentLimits(const Segment& s, double feed, const PathLimits& l) {
  if (!(feed > 0.0) || !std::isfinite(feed))
    throw DesignError("trajectory: the feed must be finite and > 0");
  for (double x : {l.acceleration, l.jerk})
    if (!(x > 0.0) || !std::isfinite(x))
      throw DesignError("trajectory: acceleration and jerk must be finite and > 0");
  for (int i = 0; i < 3; ++i)
    if (!(l.axis_velocity[i] > 0.0) || !(l.axis_acceleration[i] > 0.0) || !(l.axis_jerk[i] > 0.0))
      throw DesignError("trajectory: axis velocity, acceleration and jerk limits must be > 0");
  double vmax = std::numeric_limits<double>::infinity();
  double amax = l.acceleration;
  double jmax = l.jerk;
  // Along a segment an axis gets half its jerk (the other half is for the joints).
  const Eigen::Vector3d axis_jerk = 0.5 * l.axis_jerk;
  // A curved segment of curvature up to `kappa` in the axes `moved`: j, v^3 k^2 and 3 a v k (and
  // `rate`: v^3 |dk/ds|) each within a share of the smallest axis jerk.
  const auto curved = [&](double kappa, double rate, const std::array<bool, 3>& moved) {
    double jerk = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i)
      if (moved[static_cast<std::size_t>(i)]) jerk = std::min(jerk, axis_jerk[i]);
    if (!std::isfinite(jerk)) return;
    const double share = jerk / (rate > 0.0 ? 4.0 : 3.0);
    jmax = std::min(jmax, share);
    vmax = std::min(vmax, std::cbrt(share / (kappa * kappa)));
    if (rate > 0.0) vmax = std::min(vmax, std::cbrt(share / rate));
    amax = std::min(amax, share / (3.0 * vmax * kappa));
  };
  if (s.isBlend()) {
    // At constant speed v a blend's acceleration is v^2 k and its jerk v^3 dk/ds (k the curvature
    // vector), sampled: the speed is capped so that the first stays within half the smallest
    // acceleration of the axes it moves and the second within half the jerk.
    Eigen::Vector3d lo, hi;
    s.bounds(&lo, &hi);
    double va = std::numeric_limits<double>::infinity();
    double aa = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i)
      if (hi[i] > lo[i]) {
        va = std::min(va, l.axis_velocity[i]);
        aa = std::min(aa, l.axis_acceleration[i]);
      }
    constexpr int kSamples = 256;
    const double ds = s.length() / kSamples;
    double kmax = 0.0;
    double rate = 0.0;
    Eigen::Vector3d before = s.curvature(0.0);
    for (int k = 1; k <= kSamples; ++k) {
      const Eigen::Vector3d c = s.curvature(k * ds);
      kmax = std::max(kmax, c.norm());
      rate = std::max(rate, (c - before).norm() / ds);
      before = c;
    }
    vmax = std::min(va, std::cbrt(0.5 * l.jerk / rate));
    if (std::isfinite(aa)) {
      vmax = std::min(vmax, std::sqrt(0.5 * aa / kmax));
      const double centripetal = vmax * vmax * kmax;
      amax = std::min(amax, std::sqrt(aa * aa - centripetal * centripetal));
    }
    curved(kmax, rate, {hi[0] > lo[0], hi[1] > lo[1], hi[2] > lo[2]});
  } else if (!s.isArc()) {
    const Eigen::Vector3d t = s.tangent(0.0).cwiseAbs();
    for (int i = 0; i < 3; ++i) {
      if (t[i] < 1e-12) continue;
      vmax = std::min(vmax, l.axis_velocity[i] / t[i]);
      amax = std::min(amax, l.axis_acceleration[i] / t[i]);
      jmax = std::min(jmax, axis_jerk[i] / t[i]);
    }
  } else {
    const std::array<int, 3> ax = planeAxes(s);
    const double va = std::min(l.axis_velocity[ax[0]], l.axis_velocity[ax[1]]);
    const double aa = std::min(l.axis_acceleration[ax[0]], l.axis_acceleration[ax[1]]);
    vmax = va;
    if (std::isfinite(aa)) {
      vmax = std::min(vmax, std::sqrt(0.5 * aa * s.radius()));
      const double centripetal = vmax * vmax / s.radius();
      amax = std::min(amax, std::sqrt(aa * aa - centripetal * centripetal));
    }
    // A helix: the normal axis moves |rise| / length of the path, at a constant share of the
    // speed (the in-plane share is below 1: the bounds above hold with room).
    const double t_n = std::abs(s.rise()) / s.length();
    if (t_n > 1e-12) {
      vmax = std::min(vmax, l.axis_velocity[ax[2]] / t_n);
      amax = std::min(amax, l.axis_acceleration[ax[2]] / t_n);
      jmax = std::min(jmax, axis_jerk[ax[2]] / t_n);
    }
    std::array<bool, 3> moved{};
    moved[static_cast<std::size_t>(ax[0])] = moved[static_cast<std::size_t>(ax[1])] = true;
    curved(1.0 / s.radius(), 0.0, moved);
  }
  SegmentLimits out;
  out.feed = feed;
  out.max_velocity = vmax;
  out.motion = MotionLimits{std::min(feed, vmax), amax, jmax};
  return out;
}

Trajectory::Trajectory(std::vector<Segment> segments, std::vector<double> feeds,
                       const PathLimits& limits, double sample_time, std::vector<double> dwells,
                       std::vector<SegmentMode> modes, const PathContinuation& continuation)
    : segments_(std::move(segments)),
      dwells_(std::move(dwells)),
      ts_(sample_time),
      entry_speed_(continuation.entry_speed),
      more_(continuation.more),
      trim_(continuation.trim) {
  if (segments_.empty()) throw DesignError("trajectory: no segments");
  if (!(sample_time > 0.0) || !std::isfinite(sample_time))
    throw DesignError("trajectory: sample_time must be > 0");
  const std::size_t n = segments_.size();
  if (feeds.size() != n) throw DesignError("trajectory: one feed per segment");
  if (dwells_.empty()) dwells_.assign(n + 1, 0.0);
  if (dwells_.size() != n + 1)
    throw DesignError("trajectory: one dwell per segment and one after the last");
  for (double d : dwells_)
    if (!(d >= 0.0) || !std::isfinite(d))
      throw DesignError("trajectory: a dwell must be finite and >= 0 s");
  if (modes.empty()) modes.assign(n, SegmentMode{});
  if (modes.size() != n) throw DesignError("trajectory: one path mode per segment");
  for (const SegmentMode& m : modes)
    if (!(m.tolerance >= 0.0) || !std::isfinite(m.tolerance) || !(m.naivecam_tolerance >= 0.0) ||
        !std::isfinite(m.naivecam_tolerance))
      throw DesignError("trajectory: a path tolerance (G64 P, Q) must be finite and >= 0 m");
  if (!(entry_speed_ >= 0.0) || !std::isfinite(entry_speed_) ||
      (entry_speed_ > 0.0 && dwells_.front() > 0.0))
    throw DesignError("trajectory: the entry speed must be finite, >= 0, and 0 before a dwell");
  ends_.push_back(0.0);
  for (std::size_t i = 0; i < n; ++i) {
    ends_.push_back(ends_.back() + segments_[i].length());
    limits_.push_back(segmentLimits(segments_[i], feeds[i], limits));
  }
  // Naive CAM: lines at one feed in G64 Q, nothing between them.
  std::vector<double> merge(n, 0.0);
  for (std::size_t i = 0; i + 1 < n; ++i)
    if (modes[i].path == PathMode::kContinuous && feeds[i] == feeds[i + 1] && dwells_[i + 1] == 0.0)
      merge[i] = modes[i].naivecam_tolerance;
  pieces_ = mergeNaiveCam(segments_, merge);
  if (!(trim_ >= 0.0) || !(trim_ < pieces_.front().segment.length()))
    throw DesignError("trajectory: a trim must be finite, >= 0 and within the first piece");
  for (const PathPiece& p : pieces_)
    spans_.push_back(Span{ends_[p.first], ends_[p.last + 1], dwells_[p.first], feeds[p.first],
                          modes[p.last].path == PathMode::kExactStop || dwells_[p.last + 1] > 0.0});
  blendCorners(limits, modes);
  piece_ends_.push_back(0.0);
  for (const PathPiece& p : pieces_) piece_ends_.push_back(piece_ends_.back() + p.segment.length());
  planMoves(limits);
  if (entry_speed_ > moves_.front().motion.velocity * (1.0 + 1e-9))
    throw DesignError("trajectory: the entry speed " + std::to_string(entry_speed_) +
                      " m/s is above the first segment's " +
                      std::to_string(moves_.front().motion.velocity) + " m/s");

  double t = 0.0;
  double v = entry_speed_;
  for (std::size_t m = 0; m < moves_.size(); ++m) {
    t += moves_[m].dwell;
    starts_.push_back(t);
    curves_.push_back(plan(m, v, 1.0));
    t += curves_.back().duration();
    v = curves_.back().endSpeed();
  }
  duration_ = t + dwells_.back();
  // A bound before the conversion to a count: 1e10 cycles are 116 days at 1 kHz.
  if (!(duration() / ts_ < 1e10))
    throw DesignError("trajectory: " + std::to_string(duration()) +
                      " s is longer than 1e10 cycles (a coordinate or length out of range?)");
  cycles_ = static_cast<std::size_t>(std::ceil(duration() / ts_ - 1e-9)) + 1;
}

namespace {

// The time of a jerk-limited change of the speed by dv >= 0, at zero acceleration at both ends.
double rampTime(double dv, const MotionLimits& l) {
  const double a = l.acceleration;
  return dv >= a * a / l.jerk ? dv / a + a / l.jerk : 2.0 * std::sqrt(dv / l.jerk);
}

// The distance of such a change between v0 and v1 (the profile is symmetric: the mean speed is
// the mean of the two).
double changeDistance(double v0, double v1, const MotionLimits& l) {
  return 0.5 * (v0 + v1) * rampTime(std::abs(v1 - v0), l);
}

// The time lost against cruising at v when slowing from v to w and back (two symmetric ramps).
double rampLoss(double v, double w, const MotionLimits& l) {
  const double dv = std::max(0.0, v - w);
  return rampTime(dv, l) * dv / v;
}

// The largest speed (at most l.velocity) reachable from w within `distance` (or back down to w).
double reachable(double w, double distance, const MotionLimits& l) {
  if (w >= l.velocity || changeDistance(w, l.velocity, l) <= distance) return l.velocity;
  double lo = w;
  double hi = l.velocity;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (changeDistance(w, mid, l) <= distance ? lo : hi) = mid;
  }
  return lo * (1.0 - 1e-9);  // a margin for the S-curve's own rounding
}

bool same(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b)) || a == b;
}

}  // namespace

// The speed a joint between a and b allows: a turn by theta changes the velocity by v theta, a
// change of the curvature vector by dk the acceleration by v^2 dk, at once; within a cycle the
// tangential jerk changes them by jerk Ts^2 and jerk Ts (and each axis's by a quarter of its own).
double Trajectory::jointSpeed(const Segment& a, const Segment& b, const PathLimits& limits) const {
  const double jerk = limits.jerk;
  const Eigen::Vector3d ta = a.tangent(a.length());
  const Eigen::Vector3d tb = b.tangent(0.0);
  const double theta = std::atan2(ta.cross(tb).norm(), ta.dot(tb));
  const Eigen::Vector3d dkv = a.curvature(a.length()) - b.curvature(0.0);
  const double dk = dkv.norm();
  double v = std::numeric_limits<double>::infinity();
  if (theta > 0.0) v = std::min(v, jerk * ts_ * ts_ / theta);
  if (dk > 0.0) v = std::min(v, std::sqrt(jerk * ts_ / dk));
  // Each axis's velocity and acceleration step within a quarter of its jerk each.
  const Eigen::Vector3d dt = (tb - ta).cwiseAbs();
  const Eigen::Vector3d dka = dkv.cwiseAbs();
  double least = jerk;
  for (int i = 0; i < 3; ++i) {
    const double j = 0.25 * limits.axis_jerk[i];
    if (!std::isfinite(j)) continue;
    least = std::min(least, j);
    if (dt[i] > 0.0) v = std::min(v, j * ts_ * ts_ / dt[i]);
    if (dka[i] > 0.0) v = std::min(v, std::sqrt(j * ts_ / dka[i]));
  }
  // Below what one cycle of jerk reaches from rest, a joint is a stop.
  return v < least * ts_ * ts_ ? 0.0 : v;
}

namespace {

// The most a blend may take of a segment besides what is left of it: a quarter turn of an arc
// (further the quintic cannot follow it within any useful tolerance).
double arcReach(const Segment& s) {
  return s.isArc() ? 0.5 * M_PI * s.length() / s.sweep() : std::numeric_limits<double>::infinity();
}

BlendEnd blendEnd(const Segment& s, double at) {
  return BlendEnd{s.point(at), s.tangent(at), s.curvature(at)};
}

CornerBlend blendAt(const Segment& a, const Segment& b, double reach) {
  return CornerBlend(blendEnd(a, a.length() - reach), blendEnd(b, reach), reach);
}

// The blend of the corner between a and b that takes at most `most` of either and stays within
// `tolerance` of them, and its reach. Between lines the reach follows from the turn; with an arc
// the deviation is measured: the largest reach found to keep it (halving from `most` until one
// does, then bisecting in ratio to 1 %). Empty when none longer than 1 nm does.
struct Blend {
  CornerBlend curve;
  double reach;
};
std::optional<Blend> blendWithin(const Segment& a, const Segment& b, double most, double tolerance,
                                 double turn) {
  if (!a.isArc() && !b.isArc()) {
    const double reach = std::min(CornerBlend::reachFor(tolerance, turn), most);
    if (!(reach > 1e-9)) return std::nullopt;
    return Blend{blendAt(a, b, reach), reach};
  }
  const auto fits = [&](double reach) { return blendAt(a, b, reach).deviation(a, b) <= tolerance; };
  double hi = most;
  if (fits(hi)) return Blend{blendAt(a, b, hi), hi};
  double lo = turn > 0.0 ? std::min(CornerBlend::reachFor(tolerance, turn), 0.5 * hi) : 0.5 * hi;
  while (!fits(lo)) {
    hi = lo;
    lo *= 0.5;
    if (lo < 1e-9) return std::nullopt;
  }
  while (hi > 1.01 * lo) {
    const double mid = std::sqrt(lo * hi);
    (fits(mid) ? lo : hi) = mid;
  }
  return Blend{blendAt(a, b, lo), lo};
}

}  // namespace

// G64 P: a corner that would slow the feed gets a blend within P (reaching at most all that is
// left of the segment before it and half of the one after it, a quarter turn of an arc) where the
// blend saves time: the ramps down to its speed and back lose less than the ramps to the corner's
// speed by more than the blend's length costs at its speed, and it runs at least 10 % faster than
// the corner (the estimate leaves out the moves around it), both bounded by a stop at the end of
// the piece after it. A sharp corner at a small P is faster stopped (the blend is short but slow),
// a shallow one blended. The pieces it joins are cut back to where it leaves and joins them
// (Segment::part: the same points exactly).
void Trajectory::blendCorners(const PathLimits& limits, const std::vector<SegmentMode>& modes) {
  std::vector<PathPiece> pieces;
  std::vector<Span> spans;
  double trim = trim_;  // of the present piece's start, by the blend before it
  for (std::size_t p = 0; p < pieces_.size(); ++p) {
    const PathPiece& piece = pieces_[p];
    const Span& span = spans_[p];
    const Segment& a = piece.segment;
    std::optional<Segment> blend;
    double reach = 0.0;
    const SegmentMode& mode = modes[piece.last];
    if (p + 1 < pieces_.size() && !span.stop_after && mode.path == PathMode::kContinuous &&
        mode.tolerance > 0.0) {
      const Segment& b = pieces_[p + 1].segment;
      const Eigen::Vector3d in = a.tangent(a.length());
      const Eigen::Vector3d out = b.tangent(0.0);
      const double turn = std::atan2(in.cross(out).norm(), in.dot(out));
      const double feed = std::min(span.feed, spans_[p + 1].feed);
      const double corner = jointSpeed(a, b, limits);
      const MotionLimits before = segmentLimits(a, feed, limits).motion;
      const MotionLimits after = segmentLimits(b, feed, limits).motion;
      const double cap = std::min(before.velocity, after.velocity);
      const double most = std::min({a.length() - trim, 0.5 * b.length(), arcReach(a), arcReach(b)});
      if (corner < cap && turn < M_PI - 1e-6 && most > 1e-9)
        if (const std::optional<Blend> c = blendWithin(a, b, most, mode.tolerance, turn)) {
          Segment candidate = Segment::blend(c->curve);
          // A piece after it that ends at rest bounds the speed at the corner (and the blend's):
          // a stop programmed there or the program's end (a plan's last piece is uncertain when
          // more follow, path_stream.hpp: left as it is).
          const bool rest_after = (p + 2 == pieces_.size() && !more_) || spans_[p + 1].stop_after;
          const auto bound = [&](double v, double cut) {
            return rest_after ? std::min(v, reachable(0.0, b.length() - cut, after)) : v;
          };
          const double at_corner = bound(corner, 0.0);
          const double through =
              bound(segmentLimits(candidate, feed, limits).motion.velocity, c->reach);
          if (through > 1.1 * at_corner &&
              rampLoss(cap, at_corner, before) >
                  rampLoss(cap, through, before) +
                      candidate.length() * (1.0 / through - 1.0 / cap)) {
            blend = candidate;
            reach = c->reach;
          }
        }
    }
    const double scale = (span.to - span.from) / a.length();  // programmed per run length
    if (trim == 0.0 && reach == 0.0) {
      pieces.push_back(piece);
      spans.push_back(span);
    } else if (a.length() - trim - reach > 1e-12) {
      pieces.push_back(PathPiece{a.part(trim, a.length() - reach), piece.first, piece.last, trim});
      Span s = span;
      s.from += trim * scale;
      s.to -= reach * scale;
      spans.push_back(s);
    }
    trim = 0.0;
    if (blend) {
      const Span& next = spans_[p + 1];
      const double next_scale = (next.to - next.from) / pieces_[p + 1].segment.length();
      pieces.push_back(PathPiece{*blend, piece.last, pieces_[p + 1].first});
      spans.push_back(Span{span.to - reach * scale, span.to + reach * next_scale, 0.0,
                           std::min(span.feed, next.feed), false});
      trim = reach;
    }
  }
  pieces_ = std::move(pieces);
  spans_ = std::move(spans);
}

void Trajectory::planMoves(const PathLimits& limits) {
  const std::size_t pieces = pieces_.size();
  std::vector<SegmentLimits> lim;
  for (std::size_t p = 0; p < pieces; ++p)
    lim.push_back(segmentLimits(pieces_[p].segment, spans_[p].feed, limits));
  // The speed each joint allows (jointSpeed).
  std::vector<double> joint(pieces > 0 ? pieces - 1 : 0, 0.0);
  for (std::size_t p = 0; p + 1 < pieces; ++p)
    if (!spans_[p].stop_after)
      joint[p] = jointSpeed(pieces_[p].segment, pieces_[p + 1].segment, limits);
  // Pieces under the same limits, joined where the joint does not slow them, are one move, up to
  // twice the distance of a stop from its speed: a longer one goes on as the next move from that
  // speed (the same motion where it cruises there), so that long programs have joints to be cut
  // at (path_stream.hpp).
  const auto start_move = [&](std::size_t p) {
    Move m;
    m.first_piece = m.last_piece = p;
    m.length = pieces_[p].segment.length();
    m.start = piece_ends_[p];
    m.motion = lim[p].motion;
    m.feed = lim[p].feed;
    m.max_velocity = lim[p].max_velocity;
    m.exit_speed = 0.0;
    m.dwell = spans_[p].dwell;
    moves_.push_back(m);
  };
  start_move(0);
  for (std::size_t p = 0; p + 1 < pieces; ++p) {
    Move& m = moves_.back();
    const SegmentLimits& next = lim[p + 1];
    if (joint[p] >= std::max(m.motion.velocity, next.motion.velocity) && m.feed == next.feed &&
        m.length < 2.0 * changeDistance(0.0, m.motion.velocity, m.motion) &&
        same(m.motion.velocity, next.motion.velocity) &&
        same(m.motion.acceleration, next.motion.acceleration)) {
      m.last_piece = p + 1;
      m.length += pieces_[p + 1].segment.length();
      m.motion.velocity = std::min(m.motion.velocity, next.motion.velocity);
      m.motion.acceleration = std::min(m.motion.acceleration, next.motion.acceleration);
      m.max_velocity = std::min({m.max_velocity, next.max_velocity, joint[p]});
      continue;
    }
    m.exit_speed = std::min({joint[p], m.motion.velocity, next.motion.velocity});
    start_move(p + 1);
  }
  // Look-ahead: every move can slow to its exit speed (backward), and reach it (forward).
  std::vector<double> caps;
  if (more_)
    for (const Move& m : moves_) caps.push_back(m.exit_speed);
  for (std::size_t m = moves_.size() - 1; m-- > 0;) {
    MotionLimits l = moves_[m + 1].motion;
    moves_[m].exit_speed = std::min(moves_[m].exit_speed,
                                    reachable(moves_[m + 1].exit_speed, moves_[m + 1].length, l));
  }
  double entry = entry_speed_;
  for (Move& m : moves_) {
    m.exit_speed = std::min(m.exit_speed, reachable(entry, m.length, m.motion));
    entry = m.exit_speed;
  }
  moves_.back().exit_speed = 0.0;
  if (more_) findCut(caps);
}

// The segments after this plan's last can change its last piece (a naive-CAM run may go on), a
// blend before that piece and the piece that blend trims, and so the moves that hold them: the
// exit speed of the move before those lies anywhere between 0 and its own cap. A joint whose
// backward speed is the same from both ends of that range does not depend on what follows (the
// backward pass is monotone, the forward pass does not look ahead); the last such joint before a
// piece that is not a blend (a segment's start, or a piece's where a blend before it ends) is the
// cut.
void Trajectory::findCut(const std::vector<double>& caps) {
  const std::size_t pieces = pieces_.size();
  std::size_t uncertain = pieces - 1;
  if (pieces >= 3 && pieces_[pieces - 2].segment.isBlend()) uncertain = pieces - 3;
  std::size_t mu = 0;  // the first move that holds an uncertain piece
  while (mu < moves_.size() && moves_[mu].last_piece < uncertain) ++mu;
  if (mu < 2) return;
  double lo = 0.0;
  double hi = caps[mu - 1];
  for (std::size_t m = mu - 1; m-- > 0;) {
    const MotionLimits& l = moves_[m + 1].motion;
    lo = std::min(caps[m], reachable(lo, moves_[m + 1].length, l));
    hi = std::min(caps[m], reachable(hi, moves_[m + 1].length, l));
    const PathPiece& after = pieces_[moves_[m + 1].first_piece];
    if (lo == hi && !after.segment.isBlend()) {
      // After a blend the piece starts where the blend ends (its trim); else at its start.
      cut_ = Cut{m + 1, after.first, moves_[m].exit_speed, after.trim};
      return;
    }
  }
}

Trajectory::Trajectory(const std::vector<Segment>& segments, const MotionLimits& limits,
                       double sample_time, const std::vector<double>& feeds)
    : Trajectory(segments,
                 feeds.empty() ? std::vector<double>(segments.size(), limits.velocity) : feeds,
                 fromMotion(limits), sample_time) {}

MotionLimits Trajectory::target(std::size_t m, double feed_override) const {
  MotionLimits l = moves_[m].motion;
  l.velocity = std::min(feed_override * moves_[m].feed, moves_[m].max_velocity);
  return l;
}

double Trajectory::exitSpeed(std::size_t m, double feed_override) const {
  if (m + 1 >= moves_.size()) return 0.0;
  return std::min({moves_[m].exit_speed, target(m, feed_override).velocity,
                   target(m + 1, feed_override).velocity});
}

SCurve Trajectory::plan(std::size_t m, double v_in, double feed_override) const {
  const MotionLimits l = target(m, feed_override);
  const double length = moves_[m].length;
  if (auto c = SCurve::fromState(length, v_in, 0.0, l, exitSpeed(m, feed_override))) return *c;
  // The look-ahead leaves every exit speed reachable at 100 %; under an override that is not
  // always so: stop as soon as the limits allow (the runner goes on from rest), or else keep the
  // entry speed over the move.
  MotionLimits hold = l;
  hold.velocity = 0.0;
  if (auto c = SCurve::fromState(length, v_in, 0.0, hold)) return *c;
  hold.velocity = v_in;
  return *SCurve::fromState(length, v_in, 0.0, hold, v_in);
}

double Trajectory::programmed(double run_s) const {
  if (run_s <= 0.0) return spans_.front().from;  // a plan that starts trimmed: past its start
  if (run_s >= piece_ends_.back()) return length();
  const std::size_t p =
      static_cast<std::size_t>(std::upper_bound(piece_ends_.begin(), piece_ends_.end(), run_s) -
                               piece_ends_.begin()) -
      1;
  const double f = (run_s - piece_ends_[p]) / pieces_[p].segment.length();
  return spans_[p].from + f * (spans_[p].to - spans_[p].from);
}

std::size_t Trajectory::segmentAt(double s) const {
  const std::size_t i =
      static_cast<std::size_t>(std::upper_bound(ends_.begin(), ends_.end(), s) - ends_.begin());
  return std::min(i, segments_.size()) - 1;
}

std::vector<Trajectory::Joint> Trajectory::joints() const {
  std::vector<Joint> out;
  for (std::size_t m = 0; m + 1 < moves_.size(); ++m)
    out.push_back(Joint{pieces_[moves_[m].last_piece].last, moves_[m].exit_speed,
                        std::min(moves_[m].feed, moves_[m + 1].feed)});
  return out;
}

std::size_t Trajectory::stops() const {
  std::size_t n = 1;
  for (std::size_t m = 0; m + 1 < moves_.size(); ++m) n += moves_[m].exit_speed == 0.0 ? 1 : 0;
  return n;
}

std::optional<std::size_t> Trajectory::restBefore(std::size_t segment) const {
  // The first move whose first piece starts with the segment (pieces start in segment order).
  const auto it = std::lower_bound(
      moves_.begin(), moves_.end(), segment,
      [&](const Move& move, std::size_t s) { return pieces_[move.first_piece].first < s; });
  if (it == moves_.end() || pieces_[it->first_piece].first != segment) return std::nullopt;
  const auto m = static_cast<std::size_t>(it - moves_.begin());
  if ((m > 0 ? moves_[m - 1].exit_speed : entry_speed_) != 0.0) return std::nullopt;
  return m;
}

Eigen::Vector3d Trajectory::at(std::int64_t k) const {
  const double t = static_cast<double>(k) * ts_;
  if (t <= starts_.front()) return segments_.front().start();
  if (t >= duration()) return segments_.back().end();
  const std::size_t m = static_cast<std::size_t>(
                            std::upper_bound(starts_.begin(), starts_.end(), t) - starts_.begin()) -
                        1;
  const double run_s = moves_[m].start + curves_[m].position(t - starts_[m]);
  std::size_t p =
      static_cast<std::size_t>(std::upper_bound(piece_ends_.begin(), piece_ends_.end(), run_s) -
                               piece_ends_.begin()) -
      1;
  p = std::clamp(p, moves_[m].first_piece, moves_[m].last_piece);
  return pieces_[p].segment.point(run_s - piece_ends_[p]);
}

double Trajectory::plannedTimeAt(double s) const {
  if (s <= 0.0) return 0.0;
  if (s >= length()) return duration_;
  // Programmed arc length to the arc length as it runs (in proportion within a piece).
  const std::size_t p = static_cast<std::size_t>(std::upper_bound(spans_.begin(), spans_.end(), s,
                                                                  [](double x, const Span& span) {
                                                                    return x < span.from;
                                                                  }) -
                                                 spans_.begin()) -
                        1;
  const Span& span = spans_[p];
  const double run_s =
      piece_ends_[p] + (span.to > span.from ? (s - span.from) / (span.to - span.from) : 0.0) *
                           pieces_[p].segment.length();
  const std::size_t m =
      static_cast<std::size_t>(std::upper_bound(moves_.begin(), moves_.end(), p,
                                                [](std::size_t piece, const Move& move) {
                                                  return piece < move.first_piece;
                                                }) -
                               moves_.begin()) -
      1;
  // The time on the move's S-curve at which it gets there (its position does not decrease).
  const double target = run_s - moves_[m].start;
  double lo = 0.0;
  double hi = curves_[m].duration();
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (curves_[m].position(mid) < target ? lo : hi) = mid;
  }
  return starts_[m] + hi;
}

double Trajectory::distance(const Eigen::Vector3d& p) const {
  return distanceToPath(segments_, p);
}

TrajectoryRunner::TrajectoryRunner(const Trajectory& trajectory, double max_override)
    : plan_(&trajectory),
      max_override_(max_override),
      pauses_(trajectory.moves_.size(), false),
      curve_(trajectory.curves_.front()),
      move_start_(trajectory.starts_.front()) {
  if (!(max_override >= 1.0) || !std::isfinite(max_override))
    throw DesignError("trajectory runner: max_override must be finite and >= 1");
}

TrajectoryRunner::TrajectoryRunner(std::shared_ptr<const Trajectory> first, double max_override)
    : TrajectoryRunner(*first, max_override) {
  own_ = std::move(first);
}

std::vector<bool> TrajectoryRunner::pausesOf(const Trajectory& plan, std::size_t base) const {
  std::vector<bool> out(plan.moves_.size(), false);
  const std::size_t n = plan.segments_.size();
  for (auto it = std::lower_bound(pause_segments_.begin(), pause_segments_.end(), base);
       it != pause_segments_.end() && *it < base + n; ++it)
    if (const std::optional<std::size_t> m = plan.restBefore(*it - base)) out[*m] = true;
  return out;
}

void TrajectoryRunner::pauseBefore(std::size_t segment) {
  const auto check = [&](const Trajectory& plan, std::size_t base) -> std::optional<std::size_t> {
    if (segment < base || segment >= base + plan.segments_.size()) return std::nullopt;
    if (const std::optional<std::size_t> m = plan.restBefore(segment - base)) return m;
    throw DesignError("trajectory runner: no stop before segment " + std::to_string(segment) +
                      " to pause at");
  };
  const auto beyond = [&](const Trajectory& plan, std::size_t base) {
    return !plan.more() && segment >= base + plan.segments_.size();
  };
  if (segment < segment_base_ || beyond(*plan_, segment_base_) ||
      (next_ && beyond(*next_, next_base_)))
    throw DesignError("trajectory runner: segment " + std::to_string(segment) +
                      " is not ahead in the program");
  const std::optional<std::size_t> here = check(*plan_, segment_base_);
  if (next_) check(*next_, next_base_);
  const auto at = std::lower_bound(pause_segments_.begin(), pause_segments_.end(), segment);
  if (at == pause_segments_.end() || *at != segment) pause_segments_.insert(at, segment);
  if (here) {
    pauses_[*here] = true;
    if (*here == 0 && k_ == 0) paused_ = true;
  }
}

std::optional<TrajectoryRunner::NextPlan> TrajectoryRunner::wanted() const {
  if (next_ || !plan_->more()) return std::nullopt;
  const std::optional<Trajectory::Cut>& cut = plan_->cut();
  if (cut && !past_cut_) return NextPlan{segment_base_ + cut->segment, cut->speed, cut->trim};
  return NextPlan{segment_base_ + plan_->segments_.size(), 0.0, 0.0};
}

bool TrajectoryRunner::offer(std::shared_ptr<const Trajectory> next, std::size_t first_segment) {
  const std::optional<NextPlan> w = wanted();
  if (!next || !w || w->segment != first_segment || next->entrySpeed() != w->speed ||
      next->trim_ != w->trim)
    return false;
  const std::optional<Trajectory::Cut>& cut = plan_->cut();
  next_base_ = first_segment;
  next_length_base_ =
      length_base_ + (cut && !past_cut_ ? plan_->ends_[cut->segment] : plan_->length());
  next_ = std::move(next);
  // At rest on the end of the plan in force: on at the next cycle.
  if (move_ >= plan_->moves_.size()) adopt(static_cast<double>(k_) * plan_->sampleTime(), 0.0);
  return true;
}

void TrajectoryRunner::adopt(double t, double v_in) noexcept {
  segment_base_ = next_base_;
  length_base_ = next_length_base_;
  own_ = std::move(next_);
  next_.reset();
  plan_ = own_.get();
  move_ = 0;
  piece_ = 0;
  segment_ = 0;  // until its first sample: at its start
  path_position_ = plan_->programmed(0.0);
  past_cut_ = false;
  end_reached_ = false;
  pauses_ = pausesOf(*plan_, segment_base_);
  enter(t, v_in);
}

// At the start of move_ at time t with speed v_in: its dwell, then its pause.
void TrajectoryRunner::enter(double t, double v_in) noexcept {
  move_start_ = t + plan_->moves_[move_].dwell;
  move_offset_ = 0.0;
  curve_ = plan_->plan(move_, v_in, override_);
  if (pauses_[move_]) paused_ = true;
}

void TrajectoryRunner::setOverride(double scale) {
  if (!(scale >= 0.0) || !(scale <= max_override_))
    throw DesignError("feed override must be in [0, " + std::to_string(max_override_) + "], got " +
                      std::to_string(scale));
  if (scale == override_) return;
  override_ = scale;
  replan_ = true;
}

void TrajectoryRunner::replan(double t) noexcept {
  const Trajectory::Move& move = plan_->moves_[move_];
  if (t < move_start_) {  // in a dwell, at rest: the move from rest at the new feed, on time
    curve_ = plan_->plan(move_, 0.0, override_);
    return;
  }
  const SCurve::State x = curve_.at(t - move_start_);
  try {
    std::optional<SCurve> next =
        SCurve::fromState(move.length - move_offset_ - x.s, x.v, x.a,
                          plan_->target(move_, override_), plan_->exitSpeed(move_, override_));
    if (!next) return;  // already in the final change: it ends where it must
    move_offset_ += x.s;
    move_start_ = t;
    curve_ = *next;
  } catch (const DesignError&) {
    // Unreachable with validated limits; the curve in force stays.
  }
}

Eigen::Vector3d TrajectoryRunner::next() noexcept {
  const double t = static_cast<double>(k_++) * plan_->sampleTime();
  if (paused_ && move_ < plan_->moves_.size()) return heldAtStart(t);
  while (move_ < plan_->moves_.size() && curve_.reachesEnd() &&
         t >= move_start_ + curve_.duration()) {
    const double end = move_start_ + curve_.duration();
    const double v = curve_.endSpeed();
    ++move_;
    const std::optional<Trajectory::Cut>& cut = plan_->cut();
    if (cut && move_ == cut->move && !past_cut_) {
      if (next_) {
        adopt(end, v);
        if (paused_) return heldAtStart(t);
        continue;
      }
      past_cut_ = true;  // on to this plan's end, where it stops
      ++starved_;
    }
    if (move_ < plan_->moves_.size()) {
      enter(end, v);
      if (paused_) return heldAtStart(t);
    } else if (plan_->more() && next_) {
      adopt(end, 0.0);  // the next plan, from this one's end at rest
      if (paused_) return heldAtStart(t);
    } else {
      end_time_ = end + (plan_->more() ? 0.0 : plan_->dwellBefore(plan_->segments().size()));
    }
  }
  if (move_ >= plan_->moves_.size()) {
    segment_ = plan_->segments().size();
    path_position_ = plan_->length();
    end_reached_ = t >= end_time_;
    return plan_->segments().back().end();
  }
  // At rest short of the end (a feed hold) with a feed again: on from rest.
  if (!curve_.reachesEnd() && override_ > 0.0 && t >= move_start_ + curve_.duration())
    replan_ = true;
  if (replan_) {
    replan_ = false;
    replan(t);
  }
  if (t <= 0.0) {
    path_position_ = 0.0;
    return plan_->segments().front().start();
  }
  return pointAt(plan_->moves_[move_].start + move_offset_ +
                 curve_.position(std::max(0.0, t - move_start_)));  // 0 in a dwell
}

Eigen::Vector3d TrajectoryRunner::pointAt(double run_s) noexcept {
  const auto& pieces = plan_->pieces_;
  const auto& ends = plan_->piece_ends_;
  const Trajectory::Move& move = plan_->moves_[move_];
  piece_ = std::clamp(piece_, move.first_piece, move.last_piece);
  while (piece_ < move.last_piece && ends[piece_ + 1] <= run_s) ++piece_;
  path_position_ = plan_->programmed(run_s);
  segment_ = plan_->segmentAt(path_position_);
  return pieces[piece_].segment.point(run_s - ends[piece_]);
}

// Paused at rest on the move's start: its curve (after what is left of its dwell) begins with the
// first sample after resume().
Eigen::Vector3d TrajectoryRunner::heldAtStart(double t) noexcept {
  move_start_ = std::max(move_start_, t + plan_->sampleTime());
  const Trajectory::Move& move = plan_->moves_[move_];
  piece_ = move.first_piece;
  segment_ = plan_->pieces_[piece_].first;
  path_position_ = plan_->programmed(move.start);
  return plan_->pieces_[piece_].segment.start();
}

}  // namespace pmfbc_motion
