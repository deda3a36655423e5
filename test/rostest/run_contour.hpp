// The rostests' contour run: a request through /cell/trajectory/run, then its /cell/report.
#pragma once

#include <gtest/gtest.h>
#include <pmfbc_motion/ContourReport.h>
#include <pmfbc_motion/RunContour.h>
#include <ros/ros.h>

#include <cstdint>
#include <map>

#include "spin_until.hpp"

namespace pmfbc_motion::test {

// A circle of `radius` [m] from where the axes are, at `feed` [m/s] (5 m/min).
inline RunContour circle(double radius, double feed = 5.0 / 60.0) {
  RunContour c;
  c.request.contour = "circle";
  c.request.radius = radius;
  c.request.feed = feed;
  return c;
}

// A line of `length` [m] at `angle` [rad] from where the axes are, at `feed` [m/s] (5 m/min).
inline RunContour line(double length, double angle, double feed = 5.0 / 60.0) {
  RunContour c;
  c.request.contour = "line";
  c.request.length = length;
  c.request.angle = angle;
  c.request.feed = feed;
  return c;
}

// Runs `c` (its response says what was planned) and waits up to `timeout` wall seconds for its
// report in `reports`, which the caller's /cell/report subscription fills. Every step that fails
// is a test failure; the report, or after a failure an empty one (status "").
inline ContourReport runContour(RunContour& c,
                                const std::map<std::uint32_t, ContourReport>& reports,
                                double timeout) {
  EXPECT_TRUE(ros::service::call("/cell/trajectory/run", c)) << "/cell/trajectory/run";
  EXPECT_TRUE(c.response.success) << c.response.message;
  if (!c.response.success) return ContourReport();
  const std::uint32_t id = c.response.contour_id;
  EXPECT_TRUE(spinUntil([&] { return reports.count(id) > 0; }, timeout))
      << "no report of contour " << id;
  return reports.count(id) ? reports.at(id) : ContourReport();
}

}  // namespace pmfbc_motion::test
