component pmfbc_bridge "pmfbc_motion's drive bridge endpoint in the servo thread";
description """
Hands every axis's feedback of each servo period to pmfbc_motion's drive bridge (backend hal)
through shared memory (include/pmfbc_motion/hal/exchange.h, key 0x504d4642) and applies the newest
velocity command the bridge wrote: the one computed from the previous period's feedback when the
ROS side keeps up (one sample of transport delay, in the config's transport_delay). It never
blocks, waits or allocates in the servo thread.

Safety lives here: with no new command for more than watchdog-periods periods (the ROS side
slow, frozen or crashed), a drive-fault pin up, or a command that is not finite or beyond
max-velocity, it zeroes every velocity command, drops every enable and raises fault (reason in
fault-reason: 1 watchdog, 2 drive fault, 3 bad command; fault-axis), latched until the bridge's
recover asks it to reset and the cause is gone. A bridge that stops in order (unloaded, shut down)
says so with its last command: every command zero and every enable low at once, bridge-stopped
up, no watchdog fault, until a bridge's next command. Load one instance, personality = the number of axes
(1 to 8), and add its function after the feedback is read and before the outputs are written.
""";
pin in float axis.#.position-fb[8 : personality] "[machine units, m] measured position";
pin in float axis.#.velocity-fb[8 : personality] "[m/s] measured velocity (used if velocity-fb-valid)";
pin in bit axis.#.drive-fault[8 : personality] "the drive (amplifier) reports a fault";
pin out float axis.#.velocity-cmd[8 : personality] "[m/s] velocity command to the drive";
pin out bit axis.#.enable[8 : personality] "enable of the drive";
pin out u32 cycle "servo periods since load";
pin out bit watchdog-ok "commands arrive in time";
pin out bit ros-connected "a command has come since load, and the bridge has not stopped";
pin out bit bridge-stopped "the bridge stopped in order: every command zero, every enable low";
pin out bit fault "latched fault: every command zero, every enable low";
pin out s32 fault-reason "0 ok, 1 watchdog, 2 drive fault, 3 bad command";
pin out s32 fault-axis "the axis of a drive fault or bad command";
pin out u32 late-commands "periods in which the command for the previous period was not there";
param rw u32 watchdog-periods = 10 "periods without a new command before the watchdog trips";
param rw float max-velocity = 1.0 "[m/s] a larger command faults";
param rw bit velocity-fb-valid = 0 "velocity-fb is connected; else the velocity is the position difference / sample-time";
param rw float sample-time = 0.001 "[s] of the controllers' model, for the velocity from positions";
option personality yes;
option extra_setup yes;
option extra_cleanup yes;
function update;
license "GPL";
author "pmfbc_motion";
;;
#include "rtapi_string.h"
#include "exchange.h"

static int shm_id = -1;
static int instances = 0;
static struct pmfbc_hal_exchange *x = 0;
static unsigned long long k = 0;             /* this period */
static unsigned long long last_command = 0;  /* cycle of the newest command taken */
static int have_command = 0;
static double held[PMFBC_HAL_MAX_AXES];
static double last_position[PMFBC_HAL_MAX_AXES];
static double put_out[PMFBC_HAL_MAX_AXES];
static unsigned int held_enable = 0;
static unsigned int stopped = 0;  /* the newest command was the bridge's stop */

static int finite_and_within(double v, double limit) {
  return v == v && v <= limit && v >= -limit;
}

FUNCTION(update) {
  unsigned int n = personality, i, fault_now = fault_reason;
  unsigned long long s1, s2, cycle_in;
  double cmd[PMFBC_HAL_MAX_AXES];
  unsigned int enable_in, reset_in, stopped_in;
  if (!x) return;
  if (k == 1) x->period = period * 1e-9;
  x->watchdog = watchdog_periods;

  /* The newest command, if the bridge is not writing it just now (then: next period). */
  s1 = __atomic_load_n(&x->command_seq, __ATOMIC_ACQUIRE);
  if (s1 != 0 && !(s1 & 1)) {
    cycle_in = x->command_cycle;
    for (i = 0; i < n; i++) cmd[i] = x->command[i];
    enable_in = x->command_enable;
    stopped_in = x->command_stopped;
    __atomic_thread_fence(__ATOMIC_ACQUIRE);
    s2 = __atomic_load_n(&x->command_seq, __ATOMIC_RELAXED);
    if (s1 == s2 && (!have_command || cycle_in > last_command) && cycle_in < k) {
      last_command = cycle_in;
      have_command = 1;
      held_enable = stopped_in ? 0 : enable_in;
      stopped = stopped_in;
      for (i = 0; i < n; i++) {
        if (!finite_and_within(cmd[i], max_velocity) && fault_now == PMFBC_HAL_OK) {
          fault_now = PMFBC_HAL_BAD_COMMAND;
          fault_axis = i;
          x->fault_cycle = k;
        }
        held[i] = stopped_in ? 0.0 : cmd[i];
      }
    }
  }
  if (have_command && last_command + 1 != k) x->late_count++;

  /* A reset from the bridge's recover: cleared when the cause is gone. */
  reset_in = __atomic_load_n(&x->reset_count, __ATOMIC_ACQUIRE);
  if (reset_in != x->reset_seen) {
    int pins_ok = 1;
    for (i = 0; i < n; i++)
      if (axis_drive_fault(i)) pins_ok = 0;
    if (pins_ok && have_command && k - last_command <= watchdog_periods) fault_now = PMFBC_HAL_OK;
    __atomic_store_n(&x->reset_seen, reset_in, __ATOMIC_RELEASE);
  }
  if (have_command && !stopped && k - last_command > watchdog_periods &&
      fault_now == PMFBC_HAL_OK) {
    fault_now = PMFBC_HAL_WATCHDOG;
    x->fault_cycle = k;
  }
  for (i = 0; i < n; i++)
    if (axis_drive_fault(i) && fault_now == PMFBC_HAL_OK) {
      fault_now = PMFBC_HAL_DRIVE_FAULT;
      fault_axis = i;
      x->fault_cycle = k;
    }

  /* Outputs: the held command, or zero and disabled. */
  {
    int on = have_command && !stopped && held_enable && fault_now == PMFBC_HAL_OK;
    for (i = 0; i < n; i++) {
      put_out[i] = on ? held[i] : 0.0;
      axis_velocity_cmd(i) = put_out[i];
      axis_enable(i) = on;
    }
    x->enabled = on;
  }
  fault_reason = fault_now;
  fault = fault_now != PMFBC_HAL_OK;
  watchdog_ok = !have_command || stopped || k - last_command <= watchdog_periods;
  ros_connected = have_command && !stopped;
  bridge_stopped = stopped;
  late_commands = (unsigned int)x->late_count;
  cycle = (unsigned int)k;

  /* This period's feedback, under the sequence lock. */
  s1 = x->feedback_seq;
  __atomic_store_n(&x->feedback_seq, s1 + 1, __ATOMIC_RELAXED);
  __atomic_thread_fence(__ATOMIC_RELEASE);
  x->feedback_cycle = k;
  for (i = 0; i < n; i++) {
    double p = axis_position_fb(i);
    x->position[i] = p;
    x->velocity[i] = velocity_fb_valid ? axis_velocity_fb(i)
                     : k == 0           ? 0.0
                                        : (p - last_position[i]) / sample_time;
    last_position[i] = p;
    x->applied[i] = put_out[i];
    x->drive_fault[i] = axis_drive_fault(i);
  }
  x->fault_code = fault_now;
  x->fault_on_axis = fault_axis;
  x->applied_cycle = last_command;
  __atomic_store_n(&x->feedback_seq, s1 + 2, __ATOMIC_RELEASE);
  k++;
}

EXTRA_SETUP() {
  void *p;
  int r;
  if (instances++ > 0) {
    rtapi_print_msg(RTAPI_MSG_ERR, "pmfbc_bridge: only one instance (one shared memory key)\n");
    return -EBUSY;
  }
  if (personality < 1 || personality > PMFBC_HAL_MAX_AXES) {
    rtapi_print_msg(RTAPI_MSG_ERR, "pmfbc_bridge: personality (axes) must be 1 to %d, got %d\n",
                    PMFBC_HAL_MAX_AXES, (int)personality);
    return -EINVAL;
  }
  shm_id = rtapi_shmem_new(PMFBC_HAL_KEY, comp_id, sizeof(struct pmfbc_hal_exchange));
  if (shm_id < 0) return shm_id;
  r = rtapi_shmem_getptr(shm_id, &p);
  if (r < 0) return r;
  x = p;
  memset(x, 0, sizeof(*x));
  x->version = PMFBC_HAL_VERSION;
  x->axes = personality;
  x->watchdog = 10;
  __atomic_store_n(&x->magic, PMFBC_HAL_MAGIC, __ATOMIC_RELEASE);
  return 0;
}

EXTRA_CLEANUP() {
  if (x) x->magic = 0;
  if (shm_id >= 0) rtapi_shmem_delete(shm_id, comp_id);
}
