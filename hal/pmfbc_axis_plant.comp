component pmfbc_axis_plant "a simulated axis in the servo thread: velocity loop V(z^-1) and integrator";
description """
A test machine inside HAL: one axis's velocity loop V(z^-1) = num / den (ascending powers of
z^-1, num-0 = 0, up to 8th order) followed by the integrator, one sample per call, in the units
pmfbc_motion uses (DESIGN.md, Conventions): the command in m/s times sample-time is the input
increment, the output the position increment per sample. Exactly the core's LinearAxis (no
friction, no encoder): what the HAL rostest compares with the core simulation sample for sample.
Disabled (enable low), the input is zero. Add its function before pmfbc_bridge's.
""";
pin in float velocity-cmd "[m/s]";
pin in bit enable;
pin out float position-fb "[m]";
pin out float velocity-fb "[m/s]";
param rw float num-#[9] "numerator of V, ascending powers of z^-1";
param rw float den-#[9] "denominator of V (den-0 = 1)";
param rw float sample-time = 0.001 "[s]";
variable double e[9];
variable double dy[9];
variable double position;
function update;
license "GPL";
author "pmfbc_motion";
;;
FUNCTION(update) {
  int i;
  double next = 0.0;
  /* e[0] is this call's input e(k); the increment of sample k + 1 from it and the history. */
  for (i = 8; i > 0; i--) e[i] = e[i - 1];
  e[0] = enable ? velocity_cmd * sample_time : 0.0;
  for (i = 1; i < 9; i++) next += num(i) * e[i - 1];
  for (i = 1; i < 9; i++) next -= den(i) * dy[i - 1];
  if (den(0) != 0.0) next /= den(0);
  for (i = 8; i > 0; i--) dy[i] = dy[i - 1];
  dy[0] = next;
  position += next;
  position_fb = position;
  velocity_fb = next / sample_time;
}
