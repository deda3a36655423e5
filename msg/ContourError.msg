# The contour monitor's errors of one cycle (/cell/contour_error, while a contour is measured).
uint64 cycle
uint32 contour_id
float64 contour_error          # [m] shortest distance from the actual point to the programmed path
float64 tracking_error         # [m] |r(k) - a(k)|
float64[] tracking_error_axis  # [m] r_i(k) - a_i(k), in the config's axis order
