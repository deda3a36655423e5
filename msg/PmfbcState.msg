# Feedback block internals at cycle k (/cell/<axis>/pmfbc/state).
uint64 cycle
uint32 design_id
float64 reference_filtered # r_f(k) [m]
float64 position           # a(k) [m]
float64 error              # r_f(k) - a(k) [m]
float64 control            # u(k) [m/s]
