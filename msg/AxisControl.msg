# PMFBC's output of one axis for cycle k on /cell/<axis>/control: u(k), with the feedback of cycle k
# it was computed from, which the DDOB needs beside it (so the DDOB joins nothing: one hop fewer
# per axis and cycle than its own subscription to the feedback).
uint64 cycle
float64 velocity           # u(k) [m/s] (the paper's per-sample increment divided by the sample time)
float64 feedback_velocity  # v(k) [m/s]: feedback(k).velocity
float64 applied_command    # [m/s] feedback(k).applied_command: e(k - 1) as the drive applied it
float64 friction_velocity  # [m/s] the part of velocity that is the friction feedforward
