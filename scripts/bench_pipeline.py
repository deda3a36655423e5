#!/usr/bin/python3
"""Pipeline latency and lockstep throughput of the ROS stack (issue: performance).

usage: bench_pipeline.py CYCLES LOCKSTEP_RUNS OUT_MARKDOWN PIPELINE_CORE

Realtime rows hold the drive bridge's default CPU wake-up latency request (0 us: idle CPUs poll);
(c) and (a) with 2 axes are measured without it as well (cpu_dma_latency -1).

For 2 and 3 axes, (c) the core library called directly in one thread, paced the same way
(PIPELINE_CORE: benchmark/pipeline_core's binary, case vi), (a) the stack as shipped (every block a nodelet in one manager, dispatched
inline), (a') each axis's blocks fused into one nodelet (fused:=true), the same two on the manager's
worker threads (dispatch:=manager, 2 axes) and (b) the blocks as separate processes over TCPROS
(nodelet standalone): starts cell.launch in realtime mode for CYCLES cycles at 1 kHz and reads the
drive bridge's latched status at the end (pipeline latency from publishing feedback(k) to holding
every command(k), wake-up jitter, overruns). Then the whole cell in lockstep, LOCKSTEP_RUNS launches
of 30,000 cycles each with the blocks and fused, inline and on the manager's workers (cycles per
wall-clock second: mean and range, this machine's run-to-run spread being wide), and the paper's
experiment (6 cases x 4 contours, one launch each way): its wall time. Writes markdown.
"""
import os
import signal
import subprocess
import sys
import time

import rospy
from pmfbc_motion.msg import BridgeStatus

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# The rows without the CPU wake-up latency request (2 axes): their key in the tables' dicts.
HALTING = "halting"
HALTING_NAME = "no CPU latency request (cpu_dma_latency -1)"


def paper_experiment(args):
    """Wall time [s] of the paper's 24 runs in one launch (launch/paper_experiment.launch, as
    scripts/paper_experiment runs it) and the number of reports cell_run wrote (a CSV row each)."""
    csv = "/tmp/pmfbc_bench_experiment_%d.csv" % os.getpid()
    if os.path.exists(csv):
        os.remove(csv)
    start = time.time()
    subprocess.run(["roslaunch", "pmfbc_motion", "paper_experiment.launch", "csv:=" + csv] + args,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=600)
    seconds = time.time() - start
    reports = 0
    if os.path.exists(csv):
        with open(csv) as f:
            reports = max(0, len(f.read().splitlines()) - 1)  # less the header
        os.remove(csv)
    time.sleep(2.0)
    return seconds, reports


def core(binary, config, cycles, cpu_dma_latency=0):
    """(c): the row benchmark/pipeline_core prints, as a dict of floats (seconds)."""
    out = subprocess.run([binary, config, "vi", str(cycles), str(cpu_dma_latency)], check=True,
                         capture_output=True,
                         text=True, timeout=cycles / 1000.0 * 2 + 60).stdout
    return {k: float(v) for k, v in (kv.split("=") for kv in out.split())}


def us(seconds):
    """Microseconds for the table: two decimals below 1 us ((c)'s exact percentiles), one below
    10 us (also the bridge's 0.1 us bins)."""
    if seconds < 1e-6:
        return "%.2f us" % (seconds * 1e6)
    return "%.1f us" % (seconds * 1e6) if seconds < 1e-5 else "%.0f us" % (seconds * 1e6)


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
    cycles, lockstep_runs, out, binary = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3], sys.argv[4]
    limits = {}
    for axes, config in ((2, "dyna1007.yaml"), (3, "dyna1007_3axis.yaml")):
        limits[axes] = core(binary, "%s/config/%s" % (ROOT, config), cycles)
        print("%d axes, (c) the core alone: %s" % (axes, limits[axes]), flush=True)
    # The same without the bridge's CPU wake-up latency request: idle CPUs halt between cycles.
    limits[HALTING] = core(binary, "%s/config/dyna1007.yaml" % ROOT, cycles, -1)
    print("2 axes, (c) the core alone, %s: %s" % (HALTING_NAME, limits[HALTING]), flush=True)
    # One master for this script's node and every launch (roslaunch uses a running one).
    master = subprocess.Popen(["roscore"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              start_new_session=True)
    time.sleep(3.0)
    rospy.init_node("bench_pipeline", anonymous=True, disable_signals=True)
    rows = []
    three = ["z:=true", "config:=%s/config/dyna1007_3axis.yaml" % ROOT]
    try:
        manager = ["dispatch:=manager"]
        for axes, extra in ((2, []), (3, three)):
            variants = [("(a) nodelets, one manager, inline", []),
                        ("(a') fused chain nodelets, one manager, inline", ["fused:=true"])]
            if axes == 2:
                variants += [("(a) nodelets, one manager, inline, " + HALTING_NAME,
                              ["cpu_dma_latency:=-1"]),
                             ("(a) nodelets, the manager's workers", manager),
                             ("(a') fused, the manager's workers", ["fused:=true"] + manager)]
            # A plain ROS stack's nodes: callbacks on their own spinner threads, not the poll thread.
            variants += [("(b) separate processes, TCPROS", ["standalone:=true"] + manager)]
            for name, variant in variants:
                status = run(["mode:=realtime"] + extra + variant, cycles,
                             timeout=cycles / 1000.0 * 3 + 120)
                rows.append((HALTING if "cpu_dma_latency:=-1" in variant else axes, name,
                             status))
                print("%d axes, %s: %s" % (axes, name, summary(status)), flush=True)
        lock = {}
        for name, variant in (("blocks, inline", []), ("fused, inline", ["fused:=true"]),
                              ("blocks, the manager's workers", manager),
                              ("fused, the manager's workers", ["fused:=true"] + manager)):
            lock[name] = [run(["mode:=lockstep"] + variant, 30000, timeout=300)
                          for _ in range(lockstep_runs)]
            print("lockstep %s: %s cycles/s" % (
                name, ", ".join("%.0f" % s.cycle_rate for s in lock[name] if s)), flush=True)
        experiment = {}
        for name, variant in (("blocks, inline", []), ("fused, inline", ["fused:=true"])):
            experiment[name] = paper_experiment(variant)
            print("paper experiment, %s: %.0f s, %d reports" % ((name,) + experiment[name]),
                  flush=True)
    finally:
        os.killpg(master.pid, signal.SIGINT)
        master.wait()
    with open(out, "w") as f:
        f.write("| axes | blocks | cycles | latency p50 | p99 | p99.9 | max | overruns | "
                "wake-up jitter p99.9 |\n|---|---|---|---|---|---|---|---|---|\n")
        for key, c in limits.items():
            name = "(c) the core library called directly, one thread"
            if key == HALTING:
                name += ", " + HALTING_NAME
            f.write("| %d | %s | %d | %s | %s | %s | %s | - | %.0f us |\n" % (
                axes_of(key), name, c["cycles"], us(c["p50"]), us(c["p99"]), us(c["p999"]),
                us(c["max"]), c["jitter_p999"] * 1e6))
        for key, name, s in rows:
            axes = axes_of(key)
            if not s:
                f.write("| %d | %s | no status |\n" % (axes, name))
                continue
            f.write("| %d | %s | %d | %s | %s | %s | %s | %d | %.0f us |\n" % (
                axes, name, s.latency_cycles, us(s.latency_p50), us(s.latency_p99),
                us(s.latency_p999), us(s.latency_max), s.overruns, s.jitter_p999 * 1e6))
        f.write("\nThe bridge's percentiles are the upper edges of its bins (0.1 us below "
                "100 us, 1 us above); (c)'s are exact. "
                "Every row holds the bridge's default CPU wake-up latency request of 0 us (idle "
                "CPUs poll; cpu_latency_request.hpp) but those marked otherwise. p50 as a multiple "
                "of (c)'s with the same request (target: (a) within 20 times):\n\n"
                "| axes | blocks | p50 / (c) p50 |\n|---|---|---|\n")
        for key, name, s in rows:
            if s:
                f.write("| %d | %s | %.1f |\n" % (axes_of(key), name,
                                                   s.latency_p50 / limits[key]["p50"]))
        f.write("\n## Lockstep throughput, the whole cell (2 axes, idle), 30000 cycles per run\n\n"
                "| controllers | runs | mean | min | max | latency p50 (mean) |\n"
                "|---|---|---|---|---|---|\n")
        for name, runs in lock.items():
            rates = [s.cycle_rate for s in runs if s]
            if not rates:
                f.write("| %s | 0 | no status |\n" % name)
                continue
            p50 = sum(s.latency_p50 for s in runs if s) / len(rates)
            f.write("| %s | %d | **%.0f cycles/s** | %.0f | %.0f | %.0f us |\n" % (
                name, len(rates), sum(rates) / len(rates), min(rates), max(rates), p50 * 1e6))
        f.write("\n## The paper's experiment (6 cases x 4 contours, one lockstep launch)\n\n"
                "| controllers | wall time | reports |\n|---|---|---|\n")
        for name, (seconds, reports) in experiment.items():
            f.write("| %s | **%.0f s** | %d of 24 |\n" % (name, seconds, reports))


def axes_of(key):
    return 2 if key == HALTING else key


def summary(s):
    if not s:
        return "no status"
    return "latency p50 %.1f us, p99.9 %.0f us, max %.0f us, overruns %d (%d cycles)" % (
        s.latency_p50 * 1e6, s.latency_p999 * 1e6, s.latency_max * 1e6, s.overruns,
        s.latency_cycles)


if __name__ == "__main__":
    main()
