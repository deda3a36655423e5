# A velocity command of one axis for cycle k: PMFBC's output u(k) on /cell/<axis>/control, DDOB's
# drive command e(k) on /cell/<axis>/command.
uint64 cycle
float64 velocity   # [m/s] (the paper's per-sample increment divided by the sample time)
