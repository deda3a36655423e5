# One segment of the programmed path, exact (what the monitor measures the contour error against).
uint8 LINE = 0
uint8 ARC = 1
uint8 PLANE_XY = 0   # G17
uint8 PLANE_ZX = 1   # G18
uint8 PLANE_YZ = 2   # G19
uint8 type
geometry_msgs/Point start    # [m]
geometry_msgs/Point end      # [m] exact: the programmed end point
geometry_msgs/Point center   # [m] arc
uint8 plane                  # arc
bool ccw                     # arc: counter-clockwise seen from the plane's positive normal
float64 sweep                # [rad] arc, > 0 (2 pi = full circle)
float64 rise                 # [m] arc: along the plane's normal over the sweep (a helix; 0: none)
float64 feed                 # [m/s] as programmed
float64 tolerance            # [m] how far the path may leave it (G64 P); 0: none
