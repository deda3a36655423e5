// A corner blend for G64 P: a quintic Bezier curve from the incoming line to the outgoing one,
// its first three control points on the incoming line and its last three on the outgoing one, so
// that position, direction and curvature (zero at both ends) go on smoothly from either line (G2):
// the axes' acceleration has no step where the blend starts or ends. The control points lie at
// L, 0.6 L and 0.2 L from the corner on either side (`reach` L); the middle of the blend passes
// 0.375 sin(theta / 2) L from the corner for a turn by theta. Parametrised by arc length (a table
// of Gauss-Legendre integrals, Newton's method within an interval), positions in m.
#pragma once

#include <Eigen/Dense>
#include <array>

namespace pmfbc_motion {

class CornerBlend {
 public:
  // `in` and `out` are the unit directions of the lines before and after the corner; they must
  // turn by more than 0 and less than pi. Throws DesignError otherwise or for a reach that is not
  // finite and > 0.
  CornerBlend(const Eigen::Vector3d& corner, const Eigen::Vector3d& in, const Eigen::Vector3d& out,
              double reach);
  // The reach whose blend passes `tolerance` from the corner at a turn by `turn` [rad].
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

 private:
  static constexpr int kIntervals = 32;
  Eigen::Vector3d at(double u) const;
  Eigen::Vector3d first(double u) const;   // dB/du
  Eigen::Vector3d second(double u) const;  // d2B/du2
  double lengthTo(double u) const;         // arc length from 0 to u
  double parameterAt(double s) const;

  std::array<Eigen::Vector3d, 6> p_;
  std::array<double, kIntervals + 1> table_{};  // arc length at u = i / kIntervals
};

}  // namespace pmfbc_motion
