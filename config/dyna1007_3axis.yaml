# DYNA 1007 CNC machining center with its Z axis: X and Y as in Yeh & Hsu (2004); the paper gives
# no Z model, so Z here is a plausible 5th-order velocity loop of the same kind (not measured),
# and its nominal model is its balanced truncation to 3rd order with the DC gain kept
# (pmfbc_design --plants ... --reduce 3 --match-dc --print-plants).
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
  z:
    plant:
      num: [0.0, -0.0031, 0.0398, 0.1102, 0.0701]
      den: [1.0, -0.1712, -0.3521, -0.1534, -0.1103, 0.0662]
    nominal:
      num: [0.0, -0.0026866695345266756, 0.04042741261071576, 0.08419439594185589]
      den: [1.0, -0.8816442567646101, 0.16000177759224016, -0.12147138804496578]

# How the nominal (design) models are obtained: "given" takes axes.<axis>.nominal (the paper's
# printed eq. 7-8); {method: balanced_truncation, order: 3} reduces axes.<axis>.plant instead.
nominal_model: {method: given}

# The paper's six controller cases for three axes. PMFBC's loop gain is alpha·prod_j B_j^u(1)
# per sample; with Z's unacceptable zeros in the product (B_z^u(1) = -45.4) alpha becomes
# -4.85e-7 for the same loop gain (0.0645) as the paper's two-axis 2.2e-5.
cases:
  i:
    description: mismatched proportional gains (0.707 damping per axis)
    feedback: proportional
    model: plant
    gains: {x: 0.07, y: 0.1, z: 0.08}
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
    alpha: [-4.85e-7]
  iv:
    description: PMFBC on the reduced-order models
    feedback: pmfbc
    model: nominal
    alpha: [-4.85e-7]
  v:
    description: PMFBC + DDOB (5th-order Butterworth at 500 rad/s)
    feedback: pmfbc
    model: nominal
    alpha: [-4.85e-7]
    ddob: {order: 5, cutoff: 500.0}
  vi:
    description: PMFBC + DDOB + optimal ZPETC
    feedback: pmfbc
    model: nominal
    alpha: [-4.85e-7]
    ddob: {order: 5, cutoff: 500.0}
    zpetc: {terms: 1, band: 500.0}   # optimal ZPETC: one symmetric term fitted over [0, 500] rad/s
  # The conventional baseline to compare with (not in the paper), as printed by
  # pmfbc_design --config config/dyna1007_3axis.yaml --tune-pid --max-sensitivity 2
  pid_ff:
    description: LinuxCNC pid with velocity and acceleration feedforward, tuned for the fast circle at Ms <= 2
    feedback: pid_ff
    model: plant
    pid:
      x: {p: 146.807, i: 2601.37, ff1: 1.15586, ff2: 0.0104054}  # Ms 2.000, RMS tracking 1.521 um simulated
      y: {p: 121.175, i: 3854.95, ff1: 1.13961, ff2: 0.00850216}  # Ms 2.000, RMS tracking 2.202 um simulated
      z: {p: 177.296, i: 2681.55, ff1: 1.28611, ff2: 0.0107269}  # Ms 1.996, RMS tracking 1.339 um simulated

# The simulated machine (drive bridge, simulated backend). Velocities in m/s, positions in m.
simulation:
  # Friction as an input disturbance, w the last position increment:
  # f = sign(w) (Fc + (Fs - Fc) exp(-(w/ws)^2)) + viscous w; stuck at rest while |u| <= Fs.
  friction: {coulomb: 0.8e-3, stiction: 1.2e-3, stribeck: 1.0e-3, viscous: 0.0, enabled: true}
  encoder_resolution: 1.0e-6   # [m]
  noise: 0.0                   # [m] standard deviation of the position measurement
  seed: 1
  # Per axis: friction, encoder_resolution, noise, seed, initial_position, load_steps
  # ([{cycle, value [m/s]}]), freeze_encoder_at and drive_fault_at (cycles), for tests.
  axes: {}

# What every design must meet on the plants (see dyna1007.yaml).
design_limits: {min_modulus_margin: 0.3}

# Drive bridge limits, the travel and the limited-command rule (see dyna1007.yaml).
limits:
  default: {max_velocity: 0.15, max_acceleration: 20.0, ferror: 0.005, min_ferror: 0.001,
            min_position: -0.5, max_position: 0.5, max_limited: 100, limited_window: 1000}

# Trajectory generator (see dyna1007.yaml); the invented Z axis is slower.
trajectory:
  acceleration: 1.0   # [m/s^2]
  jerk: 20.0          # [m/s^3]
  rapid_feed: 0.1     # [m/s]
  max_override: 1.5
  path_mode: exact_stop   # a program's until it sets one (dyna1007.yaml)
  path_tolerance: 1.0e-5  # [m] G64's P and Q where a program gives none: 0.01 mm
  axes:
    default: {max_velocity: 0.12, max_acceleration: 2.0, max_jerk: 200.0}
    z: {max_velocity: 0.08, max_acceleration: 1.0, max_jerk: 100.0}
