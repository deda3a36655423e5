# The figures of one contour run (/cell/report, latched), over the samples from the contour's first
# reference cycle to settle_cycles after its last (DESIGN.md, Test contours and metrics).
uint32 contour_id
string name                    # circle, line or gcode ...
string case_name               # the design in force at the start
string status                  # complete, or aborted (the bridge halted or faulted)
float64 feed                   # [m/s] the largest programmed feed
uint64 start_cycle
uint64 end_cycle               # the last cycle measured
uint64 samples
float64 contour_rms            # [m]
float64 contour_max            # [m]
float64 beyond_tolerance_max   # [m] the largest distance beyond the segments' tolerance (G64 P) band
float64 tracking_rms           # [m] of |r - a|
float64 tracking_max           # [m]
float64[] tracking_rms_axis    # [m]
bool circle                    # the path is one full circle: the two figures below apply
float64 roundness              # [m] max - min radius about the programmed centre
float64 circular_deviation     # [m] ISO 230-4 G: about the least-squares centre
