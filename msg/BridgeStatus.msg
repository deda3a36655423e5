# The drive bridge (/cell/bridge_status, latched; on every change of state and at status_rate).
uint64 cycle
string mode                       # lockstep, realtime or hal (the HAL servo thread is the clock)
string state                      # running, halted or faulted
string reason                     # why halted or faulted ("" when running)
uint64 fault_cycle
uint64 missing_commands           # cycles a command did not arrive in time
uint64 overruns                   # realtime: cycles whose commands missed the deadline
uint64 velocity_saturated
uint64 acceleration_limited
float64 max_following_error       # [m] over the run
float64 period_mean               # [s] realtime: measured cycle period
float64 jitter_p99                # [s] realtime: wake-up lateness
float64 jitter_p999
float64 jitter_max
float64 latency_p50               # [s] pipeline latency: feedback(k) published -> every command(k)
float64 latency_p99               #     held (0.1 us bins below 100 us; after the first startup_grace cycles)
float64 latency_p999
float64 latency_max
uint64 latency_cycles             # cycles counted in the latency figures
float64[] axis_latency_p50        # [s] per axis (~axes order): feedback(k) published -> that axis's
                                  #     command(k); the axes compute in turn, each after those before
float64 cycle_rate                # cycles per wall-clock second since cycle 0 (lockstep: throughput)
