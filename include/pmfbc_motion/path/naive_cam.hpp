// LinuxCNC's naive-CAM rule (G64 Q), for CAM output of many short lines: a run of consecutive
// lines whose vertices all lie within the tolerance Q of one line is run as that line. Extended
// here to arcs: a run whose vertices lie within Q of one circular arc in a coordinate plane (and
// whose chords stay within Q of it) is run as that arc, so a circle posted as chords is contoured
// as the circle. A run keeps its first start and its last end exactly: the path still passes
// through the programmed points where runs meet.
#pragma once

#include <cstddef>
#include <vector>

#include "pmfbc_motion/path/segment.hpp"

namespace pmfbc_motion {

struct PathPiece {
  Segment segment;
  std::size_t first, last;  // the programmed segments it stands for
  double trim = 0.0;        // [m] of the run the blend before it took (the planner's)
};

// `tolerance[i]` > 0: line i may be merged with segment i + 1 within that distance [m] (the
// caller's rule: both lines, at one feed, in G64 with Q > 0, nothing between them); 0: not. A
// piece stands for at most `max_run` segments (the merge looks at every vertex of a run: its time
// grows with the square of the run). Throws DesignError for sizes that do not match.
std::vector<PathPiece> mergeNaiveCam(const std::vector<Segment>& segments,
                                     const std::vector<double>& tolerance,
                                     std::size_t max_run = 1000);

}  // namespace pmfbc_motion
