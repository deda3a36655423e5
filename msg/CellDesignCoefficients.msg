# Every axis's controller coefficients (/cell/design, latched). All blocks adopt a design together at
# the start of switch_cycle, so the axes are never mismatched mid-run.
uint32 design_id          # increases with every accepted design
string case_name          # i .. vi, or the case with its reconfigured parameters
string description
uint64 switch_cycle
float64 sample_time       # [s]
bool matched              # every axis has the same closed loop by construction
uint32 max_preview        # samples the trajectory generator runs ahead
uint32 blend_cycles       # the blocks blend from the old design to this one over these cycles
AxisCoefficients[] axes
