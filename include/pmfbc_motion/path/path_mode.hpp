// How a segment's end joins the next one, as LinuxCNC's path control modes say it: G61.1 exact
// stop (at rest at every segment end), G61 exact path (on the programmed path; through a joint
// only where the path goes on smoothly), G64 P Q continuous (as G61, and runs of short lines
// within Q of one line or arc run as that line or arc: naive_cam.hpp).
#pragma once

namespace pmfbc_motion {

enum class PathMode { kExactStop, kExactPath, kContinuous };  // G61.1, G61, G64

struct SegmentMode {
  PathMode path = PathMode::kExactStop;
  double tolerance = 0.0;           // [m] G64 P (0 = none given)
  double naivecam_tolerance = 0.0;  // [m] G64 Q (LinuxCNC: P when not given)
};

}  // namespace pmfbc_motion
