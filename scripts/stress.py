#!/usr/bin/python3
"""Realtime stress: the simulated cell in realtime mode at 1 kHz, running the 5 m/min circle with
case (vi) over and over for SECONDS of wall time, while a CPU hog keeps one core busy.
Not part of `make test` (ten minutes by default).

usage: stress.py SECONDS OUT.md WAKE_FLOOR

Prints and writes to OUT.md the bridge's figures over the whole run: cycles, overruns (a command
not in at the start of the next period), missing commands, wake-up jitter p99 / p99.9 / max, the
pipeline latency p50 / p99.9 / max (feedback(k) published to every command(k) held), the faults
(the bridge is recovered after each and the run goes on) and every contour's report status. Exits 1
when the bridge faulted or a contour was not complete.

First, under the same hog for the same SECONDS, this machine's floor (WAKE_FLOOR, the program of
benchmark/wake_floor.cpp): a bare SCHED_FIFO thread that only wakes at the period, and the events
that would fault the bridge by its rule (more than overrun_hold = 3 consecutive wake-ups later than
a period). The target: the cell's overrun faults at most the floor's events + 10 %, and at least
95 % of the circles complete.
"""
import os
import platform
import signal
import subprocess
import sys
import time

import rospy
from pmfbc_motion.msg import BridgeStatus, ContourReport
from pmfbc_motion.srv import RunContour
from std_srvs.srv import Trigger


def start_hog(cores):
    """The load: a busy loop pinned to the last core (the bridge's thread may run on either)."""
    return subprocess.Popen(["taskset", "-c", str(cores - 1), "/usr/bin/python3", "-c",
                             "while True: pass"], start_new_session=True)


def floor(wake_floor, seconds, cores):
    """The floor's key=value line as a dict, run under its own hog."""
    hog = start_hog(cores)
    try:
        line = subprocess.run([wake_floor, "%g" % seconds], check=True, capture_output=True,
                              text=True).stdout.strip()
    finally:
        os.killpg(hog.pid, signal.SIGKILL)
        hog.wait()
    return dict(kv.split("=", 1) for kv in line.split())


def main():
    seconds, out, wake_floor = float(sys.argv[1]), sys.argv[2], sys.argv[3]
    cores = os.cpu_count() or 1
    print("stress: the machine's floor under the hog, %.0f s" % seconds)
    fl = floor(wake_floor, seconds, cores)
    print("stress: floor %s" % fl)
    master = subprocess.Popen(["roscore"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              start_new_session=True)
    time.sleep(3.0)
    launch = subprocess.Popen(["roslaunch", "pmfbc_motion", "cell.launch", "case:=vi",
                               "mode:=realtime"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              start_new_session=True)
    hog = start_hog(cores)
    ok = True
    try:
        rospy.init_node("stress", anonymous=True, disable_signals=True)
        reports, status = {}, {}
        rospy.Subscriber("/cell/report", ContourReport, lambda m: reports.__setitem__(m.contour_id, m))
        rospy.Subscriber("/cell/bridge_status", BridgeStatus, lambda m: status.__setitem__("s", m))
        rospy.wait_for_service("/cell/trajectory/run", timeout=60)
        run = rospy.ServiceProxy("/cell/trajectory/run", RunContour)
        while "s" not in status or status["s"].state != "running":
            time.sleep(0.1)
        recover = rospy.ServiceProxy("/cell/recover", Trigger)
        start, ids, faults = time.time(), [], []
        while time.time() - start < seconds:
            if status["s"].state != "running":
                faults.append("cycle %d: %s" % (status["s"].fault_cycle, status["s"].reason))
                print("stress: " + faults[-1])
                time.sleep(0.5)
                recover()
                time.sleep(0.5)
                continue
            r = run(contour="circle", feed=5.0 / 60.0, radius=0.03)
            if not r.success:
                time.sleep(0.2)
                continue
            ids.append(r.contour_id)
            while r.contour_id not in reports and status["s"].state == "running":
                time.sleep(0.05)
        wall = time.time() - start
        time.sleep(1.5)
        s = status["s"]
        incomplete = [i for i in ids if i not in reports or reports[i].status != "complete"]
        vi = [reports[i].contour_rms for i in ids if i in reports and reports[i].status == "complete"]
        lines = [
            "# Realtime stress (`scripts/stress %d`)" % seconds,
            "",
            "Machine: %s, %d cores, %s. The cell in realtime mode at 1 kHz (`cell.launch "
            "mode:=realtime case:=vi`), the 5 m/min circle over and over, one core kept busy by a "
            "CPU hog (`taskset -c %d`, a Python busy loop) for %.0f s of wall time." % (
                platform.platform(), cores, platform.processor() or platform.machine(), cores - 1,
                wall),
            "",
            "| cycles | overruns | missing commands | jitter p99 | p99.9 | max | latency p50 | "
            "p99.9 | max | faults | circles (complete) |",
            "|---|---|---|---|---|---|---|---|---|---|---|",
            "| %d | %d | %d | %.0f us | %.0f us | %.0f us | %.0f us | %.0f us | %.0f us | %d | %d (%d) |"
            % (s.cycle, s.overruns, s.missing_commands, s.jitter_p99 * 1e6, s.jitter_p999 * 1e6,
               s.jitter_max * 1e6, s.latency_p50 * 1e6, s.latency_p999 * 1e6, s.latency_max * 1e6,
               len(faults), len(ids), len(ids) - len(incomplete)),
            "",
            "The machine's floor under the same hog, measured first for as long "
            "(`benchmark/wake_floor`: a bare SCHED_FIFO 80 thread waking at 1 kHz, CPU latency %s): "
            "%s cycles, %s wake-ups later than a period, **%s events of more than 3 in a row** (what "
            "would fault the bridge); jitter p99 / p99.9 / max %s / %s / %s us." % (
                fl["cpu_latency"], fl["cycles"], fl["late"], fl["events"], fl["jitter_p99_us"],
                fl["jitter_p999_us"], fl["jitter_max_us"]),
            "",
            "Target: overrun faults <= the floor's events + 10 %% (%d <= %.1f: %s), circles complete "
            ">= 95 %% (%d of %d: %s)." % (
                len(faults), int(fl["events"]) * 1.1, "met" if len(faults) <= int(fl["events"]) * 1.1
                else "**not met**", len(ids) - len(incomplete), len(ids),
                "met" if ids and len(ids) - len(incomplete) >= 0.95 * len(ids) else "**not met**"),
            "",
            "Contour RMS of the complete circles: %s." % (
                "%.4f to %.4f mm" % (min(vi) * 1e3, max(vi) * 1e3) if vi else "none"),
            "",
            "Faults (each recovered with /cell/recover): %s" % (
                "none" if not faults else "; ".join(faults[:10]) + (" ..." if len(faults) > 10 else "")),
        ]
        text = "\n".join(lines) + "\n"
        print(text)
        with open(out, "w") as f:
            f.write(text)
        # A contour aborted by a fault is not complete; the run fails on any fault.
        ok = ok and not faults and not incomplete
    finally:
        for p in (hog, launch, master):
            os.killpg(p.pid, signal.SIGINT if p is not hog else signal.SIGKILL)
            p.wait()
    print("stress: " + ("PASS" if ok else "FAIL"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
