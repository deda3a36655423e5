// A corner blend for G64 P: a quintic Bezier curve from a point on the segment before the corner
// to a point on the segment after it that matches each segment's position, direction and
// curvature vector where it leaves or joins it (G2 Hermite): the axes' acceleration has no step
// where the blend starts or ends. Its parametric speed at both ends is 2 L (`reach` L); between
// lines the control points lie at L, 0.6 L and 0.2 L from the corner on either side, and the
// middle of the blend passes 0.375 sin(theta / 2) L from the corner for a turn by theta; at a
// corner with an arc the distance from the path is measured (deviation()). Parametrised by arc
// length (a table of Gauss-Legendre integrals, Newton's method within an interval), positions in
// m.
#pragma once

#include <Eigen/Dense>
#include <array>

namespace pmfbc_motion {

class Segment;

// Where a blend leaves a segment or joins one.
struct BlendEnd {
  Eigen::Vector3d point;
  Eigen::Vector3d tangent;    // unit, in the direction of travel
  Eigen::Vector3d curvature;  // [1/m], perpendicular to the tangent (zero on a line)
};

class CornerBlend {
 public:
  // Between two lines through `corner`: `in` and `out` are their unit directions; they must turn
  // by more than 0 and less than pi. Throws DesignError otherwise or for a reach that is not
  // finite and > 0.
  CornerBlend(const Eigen::Vector3d& corner, const Eigen::Vector3d& in, const Eigen::Vector3d& out,
              double reach);
  // From `from` to `to`; the two tangents must not be opposite. Throws DesignError for that, a
  // non-finite end or a reach that is not finite and > 0.
  CornerBlend(const BlendEnd& from, const BlendEnd& to, double reach);
  // The reach whose blend between lines passes `tolerance` from the corner at a turn by `turn`
  // [rad].
  static double reachFor(double tolerance, double turn);

  double length() const { return table_.back(); }
  Eigen::Vector3d point(double s) const;  // s clamped to [0, length()]
  Eigen::Vector3d tangent(double s) const;
  Eigen::Vector3d curvature(double s) const;  // [1/m], the vector towards the centre of curvature
  Eigen::Vector3d start() const { return p_[0]; }
  Eigen::Vector3d end() const { return p_[5]; }
  Eigen::Vector3d closest(const Eigen::Vector3d& p) const;
  // The box of the control points: the curve lies inside it (the convex hull's box).
  void bounds(Eigen::Vector3d* lo, Eigen::Vector3d* hi) const;
  // The largest distance of the curve from the nearer of two segments (the path it replaces):
  // 64 samples, the farthest refined by golden-section search in its bracket.
  double deviation(const Segment& before, const Segment& after) const;

 private:
  static constexpr int kIntervals = 32;
  void tabulate();
  Eigen::Vector3d at(double u) const;
  Eigen::Vector3d first(double u) const;   // dB/du
  Eigen::Vector3d second(double u) const;  // d2B/du2
  double lengthTo(double u) const;         // arc length from 0 to u
  double parameterAt(double s) const;

  std::array<Eigen::Vector3d, 6> p_;
  std::array<double, kIntervals + 1> table_{};  // arc length at u = i / kIntervals
};

}  // namespace pmfbc_motion
