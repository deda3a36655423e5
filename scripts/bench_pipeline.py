#!/usr/bin/python3
"""Pipeline latency and lockstep throughput of the ROS stack.

usage: bench_pipeline.py CYCLES LOCKSTEP_RUNS OUT_MARKDOWN PIPELINE_CORE [REPEATS (1)]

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

The rows the targets are judged on, (c) and (a) with 2 and 3 axes, run REPEATS times each,
interleaved ((c), (a) with 2 axes, then with 3, REPEATS times over), CYCLES cycles each
run: such a row gives the median of its runs' percentiles, and the ratio (a) / (c) the median's
and each repeat's against the (c) run just before it. The other rows run once.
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


# The rows the targets are judged on, repeated (REPEATS launches each, interleaved with (c) of the
# same axes): one launch's p50 moves by a quarter or more from the next one's on this VM.
REPEATED = [("(a) nodelets, one manager, inline", [])]
FUSED = "(a') fused chain nodelets, one manager, inline"
CORE = "(c) the core library called directly, one thread"
CONFIGS = {2: "dyna1007.yaml", 3: "dyna1007_3axis.yaml"}


def figures(s):
    """A run's figures (seconds) from a BridgeStatus or pipeline_core's dict; None without one."""
    if not s:
        return None
    if isinstance(s, dict):
        axis = []
        while "axis%d_p50" % len(axis) in s:
            axis.append(s["axis%d_p50" % len(axis)])
        return {"cycles": int(s["cycles"]), "p50": s["p50"], "p99": s["p99"], "p999": s["p999"],
                "max": s["max"], "overruns": None, "jitter_p999": s["jitter_p999"],
                "axis_p50": axis}
    return {"cycles": s.latency_cycles, "p50": s.latency_p50, "p99": s.latency_p99,
            "p999": s.latency_p999, "max": s.latency_max, "overruns": s.overruns,
            "jitter_p999": s.jitter_p999, "axis_p50": list(getattr(s, "axis_latency_p50", []))}


def median(values):
    """The middle value (the lower of the two middle ones for an even count)."""
    v = sorted(values)
    return v[(len(v) - 1) // 2]


def pooled(runs):
    """One row from several runs: the median of each percentile and of the jitter, the largest
    max, the overruns summed; None when no run gave figures."""
    got = [r for r in (figures(s) for s in runs) if r]
    if not got:
        return None
    row = {k: median([r[k] for r in got]) for k in ("p50", "p99", "p999", "jitter_p999")}
    row["max"] = max(r["max"] for r in got)
    row["overruns"] = None if got[0]["overruns"] is None else sum(r["overruns"] for r in got)
    row["cycles"] = " + ".join("%d" % r["cycles"] for r in got) if len(got) > 1 else got[0]["cycles"]
    # Each axis's p50 (feedback(k) to that axis's command(k)), the median over the runs.
    n = len(got[0]["axis_p50"])
    row["axis_p50"] = ([median([r["axis_p50"][i] for r in got]) for i in range(n)]
                       if n and all(len(r["axis_p50"]) == n for r in got) else [])
    row["runs"] = got
    return row


def main():
    cycles, lockstep_runs, out, binary = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3], sys.argv[4]
    repeats = int(sys.argv[5]) if len(sys.argv) > 5 else 1
    # One master for this script's node and every launch (roslaunch uses a running one).
    master = subprocess.Popen(["roscore"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              start_new_session=True)
    time.sleep(3.0)
    rospy.init_node("bench_pipeline", anonymous=True, disable_signals=True)
    limits = {2: [], 3: []}  # (c), per repeat
    repeated = {}  # (axes, name) -> the statuses of its launches, in repeat order
    rows = []  # the rows run once: (key, name, status)
    three = ["z:=true", "config:=%s/config/dyna1007_3axis.yaml" % ROOT]
    extra = {2: [], 3: three}
    timeout = cycles / 1000.0 * 3 + 120
    try:
        for rep in range(repeats):
            for axes in (2, 3):
                c = core(binary, "%s/config/%s" % (ROOT, CONFIGS[axes]), cycles)
                limits[axes].append(c)
                print("repeat %d, %d axes, (c) the core alone: %s" % (rep + 1, axes, c), flush=True)
                for name, variant in REPEATED:
                    status = run(["mode:=realtime"] + extra[axes] + variant, cycles, timeout)
                    repeated.setdefault((axes, name), []).append(status)
                    print("repeat %d, %d axes, %s: %s" % (rep + 1, axes, name, summary(status)),
                          flush=True)
        # The same without the bridge's CPU wake-up latency request: idle CPUs halt between cycles.
        limits[HALTING] = [core(binary, "%s/config/%s" % (ROOT, CONFIGS[2]), cycles, -1)]
        print("2 axes, (c) the core alone, %s: %s" % (HALTING_NAME, limits[HALTING][0]), flush=True)
        manager = ["dispatch:=manager"]
        once = [(axes, FUSED, ["fused:=true"]) for axes in (2, 3)]
        once += [(HALTING, "(a) nodelets, one manager, inline, " + HALTING_NAME,
                 ["cpu_dma_latency:=-1"]),
                (2, "(a) nodelets, the manager's workers", manager),
                (2, "(a') fused, the manager's workers", ["fused:=true"] + manager)]
        # A plain ROS stack's nodes: callbacks on their own spinner threads, not the poll thread.
        once += [(axes, "(b) separate processes, TCPROS", ["standalone:=true"] + manager)
                 for axes in (2, 3)]
        for key, name, variant in once:
            status = run(["mode:=realtime"] + extra[axes_of(key)] + variant, cycles, timeout)
            rows.append((key, name, status))
            print("%d axes, %s: %s" % (axes_of(key), name, summary(status)), flush=True)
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
    # (key, name, the runs' statuses): (c)'s runs and the repeated rows' in repeat order.
    table = [(key, CORE + (", " + HALTING_NAME if key == HALTING else ""), runs)
             for key, runs in limits.items()]
    for axes in (2, 3):
        table += [(axes, name, repeated[(axes, name)]) for name, _ in REPEATED]
    table += [(key, name, [s]) for key, name, s in rows]
    table.sort(key=lambda t: 2 if t[0] == HALTING else t[0])  # 2 axes, then 3 (stable)
    table = [(key, name, runs, pooled(runs)) for key, name, runs in table]  # + the row's figures
    core_rows = {key: pooled(runs) for key, runs in limits.items()}
    with open(out, "w") as f:
        f.write("Rows of %d runs (the core alone and the stack as shipped, interleaved: (c), (a) "
                "with 2 axes, then with 3, %d times) give the median of each run's percentiles and "
                "jitter, the largest max and the overruns summed; each run's p50 and p99.9 are in "
                "the last column. The column after the p50 splits it by axis: from feedback(k) to "
                "each axis's command(k), in the axes' order (they compute in turn, so each "
                "includes those before it; the median of the runs).\n\n" % (repeats, repeats))
        f.write("| axes | blocks | cycles | latency p50 | to each axis's command, p50 | p99 | p99.9 | "
                "max | overruns | wake-up jitter p99.9 | each run's p50 / p99.9 |\n"
                "|---|---|---|---|---|---|---|---|---|---|---|\n")
        for key, name, runs, r in table:
            if not r:
                f.write("| %d | %s | no status |\n" % (axes_of(key), name))
                continue
            each = "; ".join("%s / %s" % (us(x["p50"]), us(x["p999"])) for x in r["runs"])
            by_axis = " / ".join(us(v) for v in r["axis_p50"]) or "-"
            f.write("| %d | %s | %s | %s | %s | %s | %s | %s | %s | %.0f us | %s |\n" % (
                axes_of(key), name, r["cycles"], us(r["p50"]), by_axis, us(r["p99"]), us(r["p999"]),
                us(r["max"]), "-" if r["overruns"] is None else r["overruns"],
                r["jitter_p999"] * 1e6, each if len(r["runs"]) > 1 else "-"))
        f.write("\nThe bridge's percentiles are the upper edges of its bins (0.1 us below "
                "100 us, 1 us above); (c)'s are exact. "
                "Every row holds the bridge's default CPU wake-up latency request of 0 us (idle "
                "CPUs poll; cpu_latency_request.hpp) but those marked otherwise. p50 as a multiple "
                "of (c)'s with the same request (target: (a) within 20 times): the medians', and "
                "for the repeated rows each repeat's against the (c) run just before it:\n\n"
                "| axes | blocks | p50 / (c) p50 | each repeat's |\n|---|---|---|---|\n")
        for key, name, runs, r in table:
            c = core_rows[key]
            if not r or name.startswith(CORE) or not c:
                continue
            each = "-"
            if len(runs) > 1:
                each = " / ".join(ratio(a, b) for a, b in zip(runs, limits[key]))
            f.write("| %d | %s | %.1f | %s |\n" % (axes_of(key), name, r["p50"] / c["p50"], each))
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


def ratio(a, c):
    """One repeat's (a) p50 / (c) p50, or "-" where a run gave no figures."""
    a, c = figures(a), figures(c)
    return "%.1f" % (a["p50"] / c["p50"]) if a and c else "-"


def axes_of(key):
    return 2 if key == HALTING else key


def summary(s):
    if not s:
        return "no status"
    by_axis = " / ".join("%.1f" % (v * 1e6) for v in getattr(s, "axis_latency_p50", []))
    return "latency p50 %.1f us (by axis %s), p99.9 %.0f us, max %.0f us, overruns %d (%d cycles)" % (
        s.latency_p50 * 1e6, by_axis or "-", s.latency_p999 * 1e6, s.latency_max * 1e6, s.overruns,
        s.latency_cycles)


if __name__ == "__main__":
    main()
