/* The shared memory between pmfbc_motion's realtime HAL component (hal/pmfbc_bridge.comp, in the
 * user's servo thread) and the drive bridge's `hal` backend (src/drive/hal_drive.cpp). C and C++;
 * one SysV segment, created by the component (rtapi_shmem_new) under PMFBC_HAL_KEY.
 *
 * Each servo period k the component publishes every axis's feedback of period k under the
 * feedback sequence lock, and applies the newest command the bridge wrote (the one for cycle
 * k - 1 when the ROS side keeps up: one sample of transport delay). Both directions are sequence
 * locks: the writer makes the counter odd, writes, makes it even; a reader copies and retries (the
 * bridge) or skips this period (the component, which never waits). Plain C types only: the
 * component is built by halcompile. */
#ifndef PMFBC_MOTION_HAL_EXCHANGE_H
#define PMFBC_MOTION_HAL_EXCHANGE_H

#define PMFBC_HAL_KEY 0x504d4642 /* "PMFB" */
#define PMFBC_HAL_MAGIC 0x706d6662u
#define PMFBC_HAL_VERSION 2u
#define PMFBC_HAL_MAX_AXES 8

/* Why the component faulted (latched until the bridge resets it). */
#define PMFBC_HAL_OK 0
#define PMFBC_HAL_WATCHDOG 1    /* no new command for more than watchdog periods */
#define PMFBC_HAL_DRIVE_FAULT 2 /* an axis's drive-fault pin was raised */
#define PMFBC_HAL_BAD_COMMAND 3 /* a command that is not finite or beyond max-velocity */

struct pmfbc_hal_exchange {
  /* Set once by the component. */
  unsigned int magic;
  unsigned int version;
  unsigned int axes;
  unsigned int watchdog; /* the watchdog-periods parameter */
  double period; /* [s] of the servo thread, as the component measured its first calls */

  /* Written by the component every period, under feedback_seq. */
  unsigned long long feedback_seq;
  unsigned long long feedback_cycle; /* the servo period of this feedback */
  double position[PMFBC_HAL_MAX_AXES]; /* [m] */
  double velocity[PMFBC_HAL_MAX_AXES]; /* [m/s] */
  double applied[PMFBC_HAL_MAX_AXES];  /* [m/s] the velocity command put out last period */
  unsigned int drive_fault[PMFBC_HAL_MAX_AXES];
  unsigned int enabled; /* the enable pins are up */
  unsigned int fault_code; /* PMFBC_HAL_* */
  unsigned int fault_on_axis;
  unsigned int reset_seen; /* the last reset_count acted on */
  unsigned long long fault_cycle;
  unsigned long long late_count; /* periods without the command for the previous cycle */
  unsigned long long applied_cycle;    /* the cycle of the command applied (answered) */

  /* Written by the bridge, under command_seq. */
  unsigned long long command_seq;
  unsigned long long command_cycle; /* the feedback cycle this command was computed from */
  double command[PMFBC_HAL_MAX_AXES]; /* [m/s] */
  unsigned int command_enable;        /* 0: the bridge holds the axes (halted or faulted) */
  unsigned int reset_count;           /* incremented to clear a latched fault */
  unsigned int command_stopped; /* 1: the bridge has stopped (its last command, zero and disabled);
                                   the component holds the axes and its watchdog waits for the
                                   next bridge's first command */
};

#endif /* PMFBC_MOTION_HAL_EXCHANGE_H */
