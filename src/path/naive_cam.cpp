#include "pmfbc_motion/path/naive_cam.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The vertices of segments [first, last]: the first start, then every end.
struct Run {
  const std::vector<Segment>& segments;
  std::size_t first, last;
  std::size_t size() const { return last - first + 2; }
  Eigen::Vector3d operator[](std::size_t i) const {
    return i == 0 ? segments[first].start() : segments[first + i - 1].end();
  }
};

std::optional<Segment> fitLine(const Run& run, double tolerance) {
  const Eigen::Vector3d a = run[0];
  const Eigen::Vector3d b = run[run.size() - 1];
  const double length = (b - a).norm();
  if (!(length > 0.0)) return std::nullopt;
  const Eigen::Vector3d u = (b - a) / length;
  double along = 0.0;
  for (std::size_t i = 1; i + 1 < run.size(); ++i) {
    const Eigen::Vector3d d = run[i] - a;
    const double t = d.dot(u);
    // Within the tolerance of the line, never going back along it nor beyond its end.
    if ((d - t * u).norm() > tolerance || t < along - tolerance || t > length + tolerance)
      return std::nullopt;
    along = std::max(along, t);
  }
  return Segment::line(a, b);
}

// The in-plane coordinates (counter-clockwise seen from the normal) and the normal of a plane.
struct PlaneAxes {
  Plane plane;
  int a, b, normal;
};
constexpr PlaneAxes kPlanes[] = {
    {Plane::kXY, 0, 1, 2}, {Plane::kZX, 2, 0, 1}, {Plane::kYZ, 1, 2, 0}};

std::optional<Segment> fitArc(const Run& run, double tolerance) {
  const Eigen::Vector3d first = run[0];
  const PlaneAxes* in = nullptr;
  for (const PlaneAxes& p : kPlanes) {
    bool flat = true;
    for (std::size_t i = 1; i < run.size() && flat; ++i)
      flat = std::abs(run[i][p.normal] - first[p.normal]) <= 1e-9;
    if (flat) {
      in = &p;
      break;
    }
  }
  if (!in) return std::nullopt;
  const auto flat = [&](const Eigen::Vector3d& v) { return Eigen::Vector2d(v[in->a], v[in->b]); };
  // The circle through the first, the middle and the last vertex.
  const Eigen::Vector2d p0 = flat(first);
  const Eigen::Vector2d p1 = flat(run[run.size() / 2]);
  const Eigen::Vector2d p2 = flat(run[run.size() - 1]);
  const Eigen::Vector2d d1 = p1 - p0;
  const Eigen::Vector2d d2 = p2 - p0;
  const double det = 2.0 * (d1.x() * d2.y() - d1.y() * d2.x());
  if (!(std::abs(det) > 1e-12 * d1.squaredNorm() * d2.norm())) return std::nullopt;  // collinear
  const Eigen::Vector2d c =
      p0 + Eigen::Vector2d(d2.y() * d1.squaredNorm() - d1.y() * d2.squaredNorm(),
                           d1.x() * d2.squaredNorm() - d2.x() * d1.squaredNorm()) /
               det;
  const double radius = (p0 - c).norm();
  double sweep = 0.0;
  for (std::size_t i = 0; i + 1 < run.size(); ++i) {
    const Eigen::Vector2d r0 = flat(run[i]) - c;
    const Eigen::Vector2d r1 = flat(run[i + 1]) - c;
    const double turn = std::atan2(r0.x() * r1.y() - r0.y() * r1.x(), r0.dot(r1));
    // One sense of rotation, every vertex and every chord's middle within the tolerance.
    if (turn == 0.0 || (i > 0 && (turn > 0.0) != (sweep > 0.0))) return std::nullopt;
    if (std::abs(r1.norm() - radius) > tolerance ||
        std::abs((0.5 * (r0 + r1)).norm() - radius) > tolerance)
      return std::nullopt;
    sweep += turn;
  }
  if (std::abs(sweep) > kPi) return std::nullopt;
  Eigen::Vector3d center = first;
  center[in->a] = c.x();
  center[in->b] = c.y();
  try {
    return Segment::arc(first, center, std::abs(sweep), sweep > 0.0, in->plane,
                        run[run.size() - 1]);
  } catch (const DesignError&) {
    return std::nullopt;  // the summed turns disagree with the end point: not an arc to take
  }
}

}  // namespace

std::vector<PathPiece> mergeNaiveCam(const std::vector<Segment>& segments,
                                     const std::vector<double>& tolerance, std::size_t max_run) {
  if (tolerance.size() != segments.size())
    throw DesignError("naive CAM: one tolerance per segment");
  std::vector<PathPiece> out;
  out.reserve(segments.size());
  for (std::size_t i = 0; i < segments.size();) {
    PathPiece best{segments[i], i, i};
    double tol = std::numeric_limits<double>::infinity();
    for (std::size_t j = i + 1; j < segments.size() && j - i < max_run; ++j) {
      if (!(tolerance[j - 1] > 0.0) || segments[j - 1].isArc() || segments[j].isArc()) break;
      tol = std::min(tol, tolerance[j - 1]);
      const Run run{segments, i, j};
      std::optional<Segment> fit = fitLine(run, tol);
      if (!fit) fit = fitArc(run, tol);
      if (!fit) break;
      best = PathPiece{*fit, i, j};
    }
    out.push_back(best);
    i = best.last + 1;
  }
  return out;
}

}  // namespace pmfbc_motion
