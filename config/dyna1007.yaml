# DYNA 1007 CNC machining center, X and Y axes as in Yeh & Hsu (2004).
# Models are per sample (DESIGN.md, Conventions): V maps a velocity command expressed as a position
# increment per sample to the measured position increment per sample; P = V / (1 - z^-1).
# Polynomials in ascending powers of z^-1.
sample_time: 0.001               # [s], 1 kHz position loop
unacceptable_zero_radius: 0.8    # zeros with |z| >= this are never cancelled, range (0, 1]

axes:
  x:
    plant:   # true velocity loop, eq. (5); what the simulated machine runs
      num: [0.0, -0.0056, 0.0421, 0.1213, 0.0922]
      den: [1.0, -0.1087, -0.3286, -0.1708, -0.1256, 0.0228]
    nominal: # reduced 3rd-order model as printed, eq. (7)
      num: [0.0, -0.00437948, 0.04225802, 0.09618655]
      den: [1.0, -0.88944678, 0.23980063, -0.19529895]
  y:
    plant:   # eq. (6)
      num: [0.0, -0.0015, 0.0445, 0.1251, 0.0586]
      den: [1.0, -0.236, -0.3909, -0.1736, -0.1012, 0.1616]
    nominal: # eq. (8)
      num: [0.0, -0.00141126, 0.04402946, 0.09340968]
      den: [1.0, -0.83356582, -0.04295967, 0.03239339]

# How the nominal (design) models are obtained: "given" takes axes.<axis>.nominal (the paper's
# printed eq. 7-8); {method: balanced_truncation, order: 3} reduces axes.<axis>.plant instead.
nominal_model: {method: given}

# The paper's six controller cases.
cases:
  i:
    description: mismatched proportional gains (0.707 damping per axis)
    feedback: proportional
    model: plant
    gains: {x: 0.07, y: 0.1}
  ii:
    description: matched DC gain
    feedback: matched_dc_gain
    model: plant
    reference_axis: x
    reference_gain: 0.07
  iii:
    description: PMFBC on the full-order plants
    feedback: pmfbc
    model: plant
    alpha: [2.2e-5]
  iv:
    description: PMFBC on the reduced-order models
    feedback: pmfbc
    model: nominal
    alpha: [2.2e-5]
  v:
    description: PMFBC + DDOB (5th-order Butterworth at 500 rad/s)
    feedback: pmfbc
    model: nominal
    alpha: [2.2e-5]
    ddob: {order: 5, cutoff: 500.0}
  vi:
    description: PMFBC + DDOB + optimal ZPETC
    feedback: pmfbc
    model: nominal
    alpha: [2.2e-5]
    ddob: {order: 5, cutoff: 500.0}
    zpetc: {terms: 1, band: 500.0}   # optimal ZPETC: one symmetric term fitted over [0, 500] rad/s
  # Beyond the paper, at the robustness a shop keeps (Ms 1.92 / 1.89 on the true plants): a slower
  # loop and observer than (vi), and the friction feedforward (design/friction_ff.hpp) with the
  # simulated machine's friction (a real machine's is to be identified).
  vii:
    description: PMFBC (alpha 4e-5) + DDOB (150 rad/s) + optimal ZPETC + friction feedforward
    feedback: pmfbc
    model: nominal
    alpha: [4.0e-5]
    ddob: {order: 5, cutoff: 150.0}
    zpetc: {terms: 1, band: 500.0}
    friction_ff: {coulomb: 0.8e-3, stiction: 1.2e-3, stribeck: 1.0e-3, viscous: 0.0, band: 1.0e-5}
  # The conventional baseline to compare with (not in the paper), as printed by
  # pmfbc_design --config config/dyna1007.yaml --tune-pid --max-sensitivity 2
  pid_ff:
    description: LinuxCNC pid with velocity and acceleration feedforward, tuned for the fast circle at Ms <= 2
    feedback: pid_ff
    model: plant
    pid:
      x: {p: 146.807, i: 2601.37, ff1: 1.15586, ff2: 0.0104054}  # Ms 2.000, RMS tracking 1.521 um simulated
      y: {p: 121.175, i: 3854.95, ff1: 1.13961, ff2: 0.00850216}  # Ms 2.000, RMS tracking 2.202 um simulated
  # The baseline with the same friction feedforward: what the friction model alone is worth.
  pid_ff_friction:
    description: pid_ff + friction feedforward
    feedback: pid_ff
    model: plant
    pid:
      x: {p: 146.807, i: 2601.37, ff1: 1.15586, ff2: 0.0104054}
      y: {p: 121.175, i: 3854.95, ff1: 1.13961, ff2: 0.00850216}
    friction_ff: {coulomb: 0.8e-3, stiction: 1.2e-3, stribeck: 1.0e-3, viscous: 0.0, band: 1.0e-5}

# The simulated machine (drive bridge, simulated backend). Velocities in m/s, positions in m.
simulation:
  # Friction as an input disturbance, w the last position increment:
  # f = sign(w) (Fc + (Fs - Fc) exp(-(w/ws)^2)) + viscous w; stuck at rest while |u| <= Fs.
  friction: {coulomb: 0.8e-3, stiction: 1.2e-3, stribeck: 1.0e-3, viscous: 0.0, enabled: true}
  encoder_resolution: 1.0e-6   # [m]
  noise: 0.0                   # [m] standard deviation of the position measurement
  seed: 1
  plant_gain: 1.0              # the true loops' gain in the simulation only (robustness trials:
                               # the designs and their checks keep the plants above)
  # Per axis: friction, encoder_resolution, noise, seed, plant_gain, initial_position, load_steps
  # ([{cycle, value [m/s]}]), freeze_encoder_at and drive_fault_at (cycles), for tests.
  axes: {}

# What every design must meet on the plants, checked by the cell designer and by every controller
# block before it runs a design it is sent: a stable loop and a modulus margin min |1 + L| of at
# least this (peak sensitivity at most its inverse; the paper's cases reach 0.365).
design_limits: {min_modulus_margin: 0.3}

# Drive bridge limits: velocity commands saturate at max_velocity and change by at most
# max_acceleration; the following error may reach min_ferror at rest and ferror at max_velocity;
# an axis outside [min_position, max_position] (the soft travel limits) faults the cell, and no
# path may leave them; a command limited in more than max_limited of limited_window cycles (an
# unstable or oscillating loop) faults it.
limits:
  default: {max_velocity: 0.15, max_acceleration: 20.0, ferror: 0.005, min_ferror: 0.001,
            min_position: -0.5, max_position: 0.5, max_limited: 100, limited_window: 1000}

# Trajectory generator: the tangential feed's acceleration and jerk (DESIGN.md), the planner's
# per-axis limits (below the bridge's: the planner never asks for what the bridge would clip), the
# rapid feed of G0 and the largest feed override (1.5 = 150 %).
trajectory:
  acceleration: 1.0   # [m/s^2]
  jerk: 20.0          # [m/s^3]
  rapid_feed: 0.1     # [m/s]
  max_override: 1.5
  path_mode: exact_stop  # a program's until it sets one: exact_stop (G61.1), exact_path (G61), continuous (G64)
  path_tolerance: 0.0    # [m] G64's P and Q where a program gives none (0: G64 without P blends nothing)
  axes:
    default: {max_velocity: 0.12, max_acceleration: 2.0}
