# ZPETC block internals at cycle k (/cell/<axis>/zpetc/state).
uint64 cycle
uint32 design_id           # the design in force
bool enabled               # false: pass-through, r_f(k) = r(k)
uint32 preview             # samples of preview the design uses
uint32 max_preview         # samples the trajectory generator runs ahead
float64 reference          # r(k) [m]
float64 reference_filtered # r_f(k) [m]
