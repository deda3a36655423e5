# Measured state of one axis at cycle k (/cell/<axis>/feedback, from the drive bridge).
uint64 cycle
float64 position   # [m]
float64 velocity   # [m/s], the difference of the last two measured positions over the sample time
