# DDOB block internals at cycle k (/cell/<axis>/ddob/state).
uint64 cycle
uint32 design_id
bool enabled                  # false: pass-through, e(k) = u(k)
float64 control               # u(k) [m/s]
float64 command               # e(k) [m/s]
float64 disturbance_estimate  # Q (D_n v - N_n e) [m/s]
