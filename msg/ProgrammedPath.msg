# The contour the trajectory generator runs (/cell/path, latched): its exact geometry and when its
# references run. The reference of cycle start_cycle is at rest on the first segment's start; at
# 100 % feed override the one of end_cycle is the first at rest on the last segment's end. A long
# program read and planned as it runs comes in parts: one message per plan with the segments new in
# it (from first_segment of the program), `more` set until the last part, end_cycle an estimate
# until then.
uint32 contour_id
string name           # circle, line or gcode
string frame_id       # the machine frame
uint64 start_cycle
uint64 end_cycle      # at 100 % override
float64 feed          # [m/s] the largest programmed feed
float64 length        # [m] of these segments
uint32 first_segment  # the program's index of segments[0] (0: the first part)
bool more             # more parts of the path follow in later messages of this contour_id
PathSegment[] segments
