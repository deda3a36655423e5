# A reference position of one axis for one cycle. On /cell/<axis>/reference the trajectory generator
# publishes cycle k + max_preview when the bridge's cycle k arrives; on
# /cell/<axis>/reference_filtered ZPETC publishes r_f(k).
uint64 cycle
float64 position   # [m]
