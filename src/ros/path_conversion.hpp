// Programmed path <-> messages: the exact segments (PathSegment, for the monitor) and a sampled
// nav_msgs/Path (for rviz).
#pragma once

#include <nav_msgs/Path.h>
#include <pmfbc_motion/PathSegment.h>

#include <string>
#include <vector>

#include "pmfbc_motion/path/segment.hpp"

namespace pmfbc_motion {

geometry_msgs::Point toPoint(const Eigen::Vector3d& p);
PathSegment toMsg(const Segment& segment, double feed, double tolerance = 0.0);
// Throws DesignError for a segment that is not valid geometry (names what is wrong).
Segment fromMsg(const PathSegment& msg);
// Points every `step` [m] along the path (arcs at least every 2 degrees), ends exact.
nav_msgs::Path displayPath(const std::vector<Segment>& segments, const std::string& frame_id,
                           double step = 5e-4);

}  // namespace pmfbc_motion
