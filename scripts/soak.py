#!/usr/bin/python3
"""Soak: the simulated cell in lockstep running the 5 m/min circle with case (vi) over and over.
Not part of `make test` (minutes of wall time).

usage: soak.py CYCLES

Runs circles until the bridge has passed CYCLES cycles, then checks and prints: every contour's
report complete with exactly one sample per cycle; the reports do not drift between repetitions
(the mean of the last 20 within 5 % or 0.1 um of the first 20's; the spread of single ones is shown); no cycle lost or reordered in any block (/diagnostics:
missed, out of order, invalid; cycles done against the bridge); the nodelet manager's resident
memory growth after the first 10 repetitions. Exits 1 when a check fails.
"""
import os
import signal
import statistics
import subprocess
import sys
import time

import rospy
from diagnostic_msgs.msg import DiagnosticArray
from pmfbc_motion.msg import BridgeStatus, ContourReport
from pmfbc_motion.srv import RunContour


def rss_kb(pid):
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return 0


def main():
    cycles = int(sys.argv[1])
    master = subprocess.Popen(["roscore"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              start_new_session=True)
    time.sleep(3.0)
    launch = subprocess.Popen(["roslaunch", "pmfbc_motion", "cell.launch", "case:=vi"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              start_new_session=True)
    ok = True
    try:
        rospy.init_node("soak", anonymous=True, disable_signals=True)
        reports, status, diagnostics = {}, {}, {}
        rospy.Subscriber("/cell/report", ContourReport, lambda m: reports.__setitem__(m.contour_id, m))
        rospy.Subscriber("/cell/bridge_status", BridgeStatus, lambda m: status.__setitem__("s", m))
        rospy.Subscriber("/diagnostics", DiagnosticArray,
                         lambda m: [diagnostics.__setitem__(s.name, s) for s in m.status])
        rospy.wait_for_service("/cell/trajectory/run", timeout=60)
        run = rospy.ServiceProxy("/cell/trajectory/run", RunContour)
        while "s" not in status or status["s"].state != "running":
            time.sleep(0.1)
        manager = int(subprocess.check_output(["pgrep", "-f", "__name:=manager"]).split()[0])
        runs, rss_start, start = [], None, time.time()
        while status["s"].cycle < cycles:
            r = run(contour="circle", feed=5.0 / 60.0, radius=0.03)
            if not r.success:
                print("soak: refused: " + r.message)
                ok = False
                break
            planned = r.end_cycle - r.start_cycle + 1 + 300
            while r.contour_id not in reports:
                time.sleep(0.01)
            rep = reports[r.contour_id]
            runs.append((rep, planned))
            if len(runs) == 10:
                rss_start = rss_kb(manager)
        wall = time.time() - start
        rss_end = rss_kb(manager)
        time.sleep(2.5)  # the last diagnostics (1 Hz)
        s = status["s"]
        bad = [(rep.contour_id, rep.status, rep.samples, planned) for rep, planned in runs
               if rep.status != "complete" or rep.samples != planned]
        rms = [rep.contour_rms for rep, _ in runs[1:]]  # the first starts from power-on rest
        trk = [rep.tracking_rms for rep, _ in runs[1:]]
        dev = lambda v: max(abs(x - statistics.median(v)) for x in v) / statistics.median(v)
        print("soak: %d cycles in %.0f s wall (%.0f cycles/s), %d circles" % (
            s.cycle, wall, s.cycle / wall, len(runs)))
        print("soak: incomplete or miscounted reports: %s" % (bad or "none"))
        # Drift: the mean of the last 20 repetitions against the first 20 (case vi's contour error
        # is ~1 um, the size of the encoder step: single repetitions scatter by ~15 %).
        drift = lambda v: abs(statistics.mean(v[-20:]) - statistics.mean(v[:20]))
        print("soak: contour RMS %.4f mm (median), spread %.1f %%, drift %.5f mm; tracking RMS %.4f "
              "mm, spread %.1f %%, drift %.5f mm" % (
                  statistics.median(rms) * 1e3, dev(rms) * 100, drift(rms) * 1e3,
                  statistics.median(trk) * 1e3, dev(trk) * 100, drift(trk) * 1e3))
        print("soak: bridge %s, missing commands %d" % (s.state, s.missing_commands))
        lost = 0
        for name, d in sorted(diagnostics.items()):
            v = {kv.key: kv.value for kv in d.values}
            if "missed" in v:
                n = int(v["missed"]) + int(v["out of order"]) + int(v["invalid"])
                lost += n
                print("soak: %-40s cycles done %s, missed %s, out of order %s, invalid %s, stale %s"
                      % (name, v["cycles done"], v["missed"], v["out of order"], v["invalid"],
                         v["stale"]))
        growth = (rss_end - rss_start) if rss_start else 0
        print("soak: nodelet manager RSS %d kB after 10 circles, %d kB at the end: growth %d kB" % (
            rss_start or 0, rss_end, growth))
        ok = ok and not bad and lost == 0 and s.state == "running" and s.missing_commands == 0 \
            and growth < 1024 and drift(rms) < max(0.05 * statistics.median(rms), 1e-7) \
            and drift(trk) < max(0.05 * statistics.median(trk), 1e-7)
    finally:
        for p in (launch, master):
            os.killpg(p.pid, signal.SIGINT)
            p.wait()
    print("soak: " + ("PASS" if ok else "FAIL"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
