#!/usr/bin/python3
"""Pipeline latency and lockstep throughput of the ROS stack (issue: performance).

usage: bench_pipeline.py CYCLES OUT_MARKDOWN

For 2 and 3 axes, (a) the stack as shipped (every block a nodelet in one manager) and (b) the same
blocks as separate processes over TCPROS (nodelet standalone): starts cell.launch in realtime mode
for CYCLES cycles at 1 kHz and reads the drive bridge's latched status at the end (pipeline latency
from publishing feedback(k) to holding every command(k), wake-up jitter, overruns). Then the whole
cell in lockstep for 30,000 cycles: cycles per wall-clock second. Writes a markdown table.
"""
import os
import signal
import subprocess
import sys
import time

import rospy
from pmfbc_motion.msg import BridgeStatus

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(args, cycles, timeout):
    env = dict(os.environ)
    launch = subprocess.Popen(["roslaunch", "pmfbc_motion", "cell.launch", "cycles:=%d" % cycles]
                              + args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              env=env, start_new_session=True)
    status = {}
    try:
        end = time.time() + timeout
        while time.time() < end and not rospy.core.is_shutdown():
            try:
                msg = rospy.wait_for_message("/cell/bridge_status", BridgeStatus, timeout=2.0)
            except (rospy.ROSException, rospy.ROSInterruptException):
                continue
            status = msg
            if msg.cycle >= cycles - 150:  # the last status (10 Hz) before the bridge stops
                break
            time.sleep(0.5)
    finally:
        os.killpg(launch.pid, signal.SIGINT)
        try:
            launch.wait(timeout=30)
        except subprocess.TimeoutExpired:
            os.killpg(launch.pid, signal.SIGKILL)
            launch.wait()
        time.sleep(2.0)
    return status


def main():
    cycles, out = int(sys.argv[1]), sys.argv[2]
    # One master for this script's node and every launch (roslaunch uses a running one).
    master = subprocess.Popen(["roscore"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              start_new_session=True)
    time.sleep(3.0)
    rospy.init_node("bench_pipeline", anonymous=True, disable_signals=True)
    rows = []
    three = ["z:=true", "config:=%s/config/dyna1007_3axis.yaml" % ROOT]
    try:
        for axes, extra in ((2, []), (3, three)):
            for name, standalone in (("(a) nodelets, one manager", []),
                                     ("(b) separate processes, TCPROS", ["standalone:=true"])):
                status = run(["mode:=realtime"] + extra + standalone, cycles,
                             timeout=cycles / 1000.0 * 3 + 120)
                rows.append((axes, name, status))
                print("%d axes, %s: %s" % (axes, name, summary(status)), flush=True)
        lock = run(["mode:=lockstep"], 30000, timeout=300)
    finally:
        os.killpg(master.pid, signal.SIGINT)
        master.wait()
    with open(out, "w") as f:
        f.write("| axes | blocks | cycles | latency p50 | p99 | p99.9 | max | overruns | "
                "wake-up jitter p99.9 |\n|---|---|---|---|---|---|---|---|---|\n")
        for axes, name, s in rows:
            if not s:
                f.write("| %d | %s | no status |\n" % (axes, name))
                continue
            f.write("| %d | %s | %d | %.0f us | %.0f us | %.0f us | %.0f us | %d | %.0f us |\n" % (
                axes, name, s.latency_cycles, s.latency_p50 * 1e6, s.latency_p99 * 1e6,
                s.latency_p999 * 1e6, s.latency_max * 1e6, s.overruns, s.jitter_p999 * 1e6))
        if lock:
            f.write("\nLockstep, the whole cell (2 axes, idle), %d cycles: **%.0f cycles/s** "
                    "(latency p50 %.0f us, p99.9 %.0f us).\n" % (
                        lock.cycle, lock.cycle_rate, lock.latency_p50 * 1e6,
                        lock.latency_p999 * 1e6))
    print("lockstep: %.0f cycles/s" % (lock.cycle_rate if lock else 0.0))


def summary(s):
    if not s:
        return "no status"
    return "latency p50 %.0f us, p99.9 %.0f us, max %.0f us, overruns %d (%d cycles)" % (
        s.latency_p50 * 1e6, s.latency_p999 * 1e6, s.latency_max * 1e6, s.overruns,
        s.latency_cycles)


if __name__ == "__main__":
    main()
