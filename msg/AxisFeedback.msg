# Measured state of one axis at cycle k (/cell/<axis>/feedback, from the drive bridge).
uint64 cycle
float64 position   # [m]
float64 velocity   # [m/s], the difference of the last two measured positions over the sample time
float64 applied_command  # [m/s] the velocity command the drive applied in cycle k - 1 (zero when
                         # halted, limited when saturated): what the DDOB's N_n·e must see
