// Contour primitives of a part program: a straight line or a circular arc (CW or CCW, up to a full
// turn) in the XY, ZX or YZ plane (G17, G18, G19), or a helix (such an arc rising uniformly along
// the plane's normal), positions in m; and the corner blends the planner puts between lines
// (corner_blend.hpp). A segment is parametrised by its arc length s in
// [0, length()]; distance() is the exact shortest distance from a point to it (what the
// contour-error monitor reports; on a helix, to the rounding of a bounded 1-D minimisation).
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <optional>
#include <vector>

namespace pmfbc_motion {

enum class Plane { kXY, kZX, kYZ };

class CornerBlend;

class Segment {
 public:
  // Throws DesignError for a zero-length line or a radius that is not > 0.
  static Segment line(const Eigen::Vector3d& start, const Eigen::Vector3d& end);
  // From `start` around `center` by `sweep` [rad] (> 0; 2 pi = a full turn), counter-clockwise
  // seen from the plane's positive normal when `ccw`, rising by `rise` [m] along that normal over
  // the sweep (0: a circular arc). Start and center lie in one plane. `end`, when given (a
  // programmed end point), is where point(length()) lands exactly; it must agree with the sweep
  // to 1e-9 m.
  static Segment arc(const Eigen::Vector3d& start, const Eigen::Vector3d& center, double sweep,
                     bool ccw, Plane plane,
                     const std::optional<Eigen::Vector3d>& end = std::nullopt, double rise = 0.0);

  static Segment blend(const CornerBlend& blend);
  // The part between arc lengths from < to (0 <= from, to <= length()): a line, or an arc of the
  // same circle (a helix: its share of the rise). It starts at point(from) and ends at point(to)
  // exactly, so parts of one segment, and a blend that leaves or joins it there, meet without a
  // gap. Throws DesignError on a blend or for an empty part.
  Segment part(double from, double to) const;

  bool isArc() const { return arc_; }
  bool isBlend() const { return blend_ != nullptr; }
  double length() const { return length_; }
  Eigen::Vector3d point(double s) const;    // s clamped to [0, length()]
  Eigen::Vector3d tangent(double s) const;  // unit
  // The curvature vector at s [1/m]: towards the arc's axis (a helix: R / (R^2 + h^2), h the rise
  // per radian), zero on a line.
  Eigen::Vector3d curvature(double s) const;
  Eigen::Vector3d start() const { return point(0.0); }
  Eigen::Vector3d end() const { return end_; }
  double distance(const Eigen::Vector3d& p) const;
  // The box the segment lies in, exactly (an arc's extremes along each axis included; a blend:
  // its control points' box).
  void bounds(Eigen::Vector3d* lo, Eigen::Vector3d* hi) const;
  // The point of the segment nearest to p (on an arc's axis: the start point).
  Eigen::Vector3d closest(const Eigen::Vector3d& p) const;
  double radius() const { return radius_; }
  double sweep() const { return sweep_; }  // arc [rad]
  double rise() const { return rise_; }    // arc [m] along the plane's normal (a helix)
  bool ccw() const { return ccw_; }        // arc
  Plane plane() const { return plane_; }   // arc
  const Eigen::Vector3d& center() const { return center_; }

 private:
  Segment() = default;
  double angleAt(double s) const;  // arc: the angle turned at arc length s
  // Arc: the angle in [0, sweep] of the point nearest to p.
  double nearestAngle(const Eigen::Vector3d& p) const;
  bool arc_ = false;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();  // line start, or arc center
  Eigen::Vector3d center_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d u_ = Eigen::Vector3d::UnitX();  // line direction, or arc start direction
  Eigen::Vector3d v_ =
      Eigen::Vector3d::UnitY();  // arc: u rotated by +90 deg in the direction of travel
  double radius_ = 0.0;
  double sweep_ = 0.0;
  double rise_ = 0.0;
  Eigen::Vector3d n_ = Eigen::Vector3d::UnitZ();  // arc: the plane's normal
  bool ccw_ = true;
  Plane plane_ = Plane::kXY;
  double length_ = 0.0;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();  // arc, exact: the programmed start point
  Eigen::Vector3d end_ = Eigen::Vector3d::Zero();    // exact: the programmed end point
  std::shared_ptr<const CornerBlend> blend_;         // a blend: the curve
};

// Over a path of segments: the shortest distance from p, and the nearest point (exact).
double distanceToPath(const std::vector<Segment>& path, const Eigen::Vector3d& p);
Eigen::Vector3d closestOnPath(const std::vector<Segment>& path, const Eigen::Vector3d& p);

}  // namespace pmfbc_motion
