// The monitor's figures on synthetic paths and points with known answers: the contour error is the
// analytic distance, the tracking error the analytic one, the roundness and the ISO 230-4
// circular deviation of a shifted, an elliptical and a noisy circle what geometry says.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pmfbc_motion/design/design_error.hpp"
#include "pmfbc_motion/metrics/contour_metrics.hpp"

namespace pmfbc_motion {
namespace {

Segment circle(double r) {
  return Segment::arc(Eigen::Vector3d(r, 0.0, 0.0), Eigen::Vector3d::Zero(), 2.0 * M_PI, true,
                      Plane::kXY);
}

TEST(ContourMetrics, ContourErrorIsTheAnalyticDistanceOnAnLShapedPath) {
  // Along x to (10, 0) mm, then a quarter arc up to (20, 10) mm around (10, 10), then up.
  const double mm = 1e-3;
  std::vector<Segment> path{
      Segment::line(Eigen::Vector3d::Zero(), Eigen::Vector3d(10 * mm, 0, 0)),
      Segment::arc(Eigen::Vector3d(10 * mm, 0, 0), Eigen::Vector3d(10 * mm, 10 * mm, 0), M_PI / 2.0,
                   true, Plane::kXY),
      Segment::line(Eigen::Vector3d(20 * mm, 10 * mm, 0), Eigen::Vector3d(20 * mm, 30 * mm, 0))};
  ContourMetrics m(path);
  EXPECT_NEAR(m.distance(Eigen::Vector3d(5 * mm, 0.3 * mm, 0)), 0.3 * mm, 1e-15);  // above the line
  EXPECT_NEAR(m.distance(Eigen::Vector3d(-3 * mm, -4 * mm, 0)), 5 * mm, 1e-15);  // beyond its start
  // Inside the arc's corner: 10 mm from its centre minus the distance to it.
  const Eigen::Vector3d inside(10 * mm + 4 * mm, 10 * mm - 3 * mm, 0);  // 5 mm from the centre
  EXPECT_NEAR(m.distance(inside), std::min(5 * mm, 6 * mm), 1e-15);
  EXPECT_NEAR(m.distance(Eigen::Vector3d(21 * mm, 25 * mm, 2 * mm)), std::hypot(1 * mm, 2 * mm),
              1e-15)
      << "off the plane: 3-D distance";
  EXPECT_LT(
      (m.closest(Eigen::Vector3d(5 * mm, 0.3 * mm, 0)) - Eigen::Vector3d(5 * mm, 0, 0)).norm(),
      1e-15);
  // Accumulated: RMS and max of known errors.
  m.add(Eigen::Vector3d(5 * mm, 0, 0), Eigen::Vector3d(5 * mm, 0.3 * mm, 0));
  m.add(Eigen::Vector3d(20 * mm, 20 * mm, 0), Eigen::Vector3d(20.4 * mm, 19.7 * mm, 0));
  const ContourFigures f = m.figures();
  EXPECT_EQ(f.samples, 2u);
  EXPECT_NEAR(f.contour_rms, std::sqrt((0.09 + 0.16) / 2.0) * mm, 1e-15);
  EXPECT_NEAR(f.contour_max, 0.4 * mm, 1e-15);
  EXPECT_NEAR(f.tracking_rms, std::sqrt((0.09 + 0.25) / 2.0) * mm, 1e-15);
  EXPECT_NEAR(f.tracking_max, 0.5 * mm, 1e-15);
  EXPECT_NEAR(f.tracking_rms_axis.x(), std::sqrt(0.16 / 2.0) * mm, 1e-15);
  EXPECT_FALSE(f.circle);
  EXPECT_THROW(ContourMetrics({}), DesignError);
}

// Beyond the tolerance: a segment's G64 P is a band about it; without one, the contour error.
TEST(ContourMetrics, BeyondTheToleranceIsTheDistanceOutsideEachSegmentsBand) {
  const double mm = 1e-3;
  const std::vector<Segment> path{
      Segment::line(Eigen::Vector3d::Zero(), Eigen::Vector3d(10 * mm, 0, 0)),
      Segment::line(Eigen::Vector3d(10 * mm, 0, 0), Eigen::Vector3d(10 * mm, 10 * mm, 0))};
  ContourMetrics banded(path, {0.01 * mm, 0.0});
  banded.add(Eigen::Vector3d(5 * mm, 0, 0), Eigen::Vector3d(5 * mm, 0.008 * mm, 0));  // inside
  EXPECT_EQ(banded.figures().beyond_tolerance_max, 0.0);
  banded.add(Eigen::Vector3d(5 * mm, 0, 0), Eigen::Vector3d(5 * mm, 0.013 * mm, 0));
  EXPECT_NEAR(banded.figures().beyond_tolerance_max, 0.003 * mm, 1e-15);
  // By the second segment, which has none: the distance itself.
  banded.add(Eigen::Vector3d(10 * mm, 5 * mm, 0), Eigen::Vector3d(10.004 * mm, 5 * mm, 0));
  EXPECT_NEAR(banded.figures().beyond_tolerance_max, 0.004 * mm, 1e-15);
  EXPECT_NEAR(banded.figures().contour_max, 0.013 * mm, 1e-15);
  // No tolerances: beyond them is the contour error.
  ContourMetrics plain(path);
  plain.add(Eigen::Vector3d(5 * mm, 0, 0), Eigen::Vector3d(5 * mm, 0.013 * mm, 0));
  EXPECT_EQ(plain.figures().beyond_tolerance_max, plain.figures().contour_max);
  EXPECT_THROW(ContourMetrics(path, {1e-5}), DesignError);
  EXPECT_THROW(ContourMetrics(path, {1e-5, -1.0}), DesignError);
  EXPECT_THROW(ContourMetrics(path, {1e-5, std::nan("")}), DesignError);
}

// A path in parts (a program planned as it runs): each part extends what is measured against, the
// oldest segments beyond `keep` are dropped, and tolerances that do not fit are refused.
TEST(ContourMetrics, APathInPartsKeepsItsLatestSegments) {
  const auto line = [](double x0, double x1) {
    return Segment::line(Eigen::Vector3d(x0, 0, 0), Eigen::Vector3d(x1, 0, 0));
  };
  ContourMetrics m({line(0.0, 1.0)}, {0.0});
  const Eigen::Vector3d p(2.5, 1e-3, 0.0);
  EXPECT_NEAR(m.distance(p), std::hypot(1.5, 1e-3), 1e-15);
  m.extend({line(1.0, 2.0), line(2.0, 3.0)}, {0.0, 2e-3}, 2);
  EXPECT_NEAR(m.distance(p), 1e-3, 1e-15) << "the part that came";
  EXPECT_EQ(m.path().size(), 2u) << "the first segment dropped";
  EXPECT_NEAR(m.distance(Eigen::Vector3d(-1.0, 0.0, 0.0)), 2.0, 1e-15);
  EXPECT_NEAR(m.add(p, p), 1e-3, 1e-15);
  EXPECT_EQ(m.figures().beyond_tolerance_max, 0.0) << "within the new segment's band";
  EXPECT_THROW(m.extend({line(3.0, 4.0)}, {0.0, 0.0}, 2), DesignError);
  EXPECT_THROW(m.extend({line(3.0, 4.0)}, {-1.0}, 2), DesignError);
}

TEST(ContourMetrics, RoundnessAndCircularDeviationOfKnownShapes) {
  const double r = 0.03;
  const int n = 3600;
  const auto run = [&](const auto& shape) {
    ContourMetrics m({circle(r)});
    for (int i = 0; i < n; ++i) {
      const double t = 2.0 * M_PI * i / n;
      m.add(shape(t), shape(t));
    }
    return m.figures();
  };
  // A perfect circle shifted by 0.1 mm: roundness 0.2 mm about the programmed centre, but the
  // least-squares centre follows the shift: circular deviation 0.
  const ContourFigures shifted =
      run([&](double t) { return Eigen::Vector3d(1e-4 + r * std::cos(t), r * std::sin(t), 0.0); });
  EXPECT_TRUE(shifted.circle);
  EXPECT_NEAR(shifted.roundness, 2e-4, 1e-9);
  EXPECT_NEAR(shifted.circular_deviation, 0.0, 1e-12);
  EXPECT_NEAR(shifted.contour_max, 1e-4, 1e-9);
  // An ellipse with semi-axes r + 20 um and r - 20 um (the signature of mismatched gains): both
  // figures 40 um.
  const ContourFigures ellipse = run([&](double t) {
    return Eigen::Vector3d((r + 2e-5) * std::cos(t), (r - 2e-5) * std::sin(t), 0.0);
  });
  EXPECT_NEAR(ellipse.roundness, 4e-5, 1e-9);
  EXPECT_NEAR(ellipse.circular_deviation, 4e-5, 1e-9);
  EXPECT_NEAR(ellipse.tracking_rms, 0.0, 0.0);
  // Radial noise of +-5 um on the shifted circle: the band is 10 um wide about the fitted centre.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-5e-6, 5e-6);
  const ContourFigures noisy = run([&](double t) {
    const double rr = r + (t == 0.0 ? 5e-6 : (t < 1e-3 ? -5e-6 : u(rng)));
    return Eigen::Vector3d(3e-5 + rr * std::cos(t), -2e-5 + rr * std::sin(t), 0.0);
  });
  EXPECT_NEAR(noisy.circular_deviation, 1e-5, 3e-7);
  EXPECT_GT(noisy.roundness, noisy.circular_deviation) << "the shift adds to the roundness";
}

}  // namespace
}  // namespace pmfbc_motion
