#!/usr/bin/python3
"""The paper's tables and figures from scripts/paper_experiment's records.

usage: paper_figures.py RECORDS_DIR RESULTS_DIR

RECORDS_DIR holds runs.csv (cell_run's rows), contour_<id>.csv (the monitor's per-cycle records)
and bode_<case>.csv (pmfbc_design --bode). Writes into RESULTS_DIR: paper_tables.csv,
paper_tables.md (beside the paper's Tables 1-4) and fig_*.png.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

CASES = ["i", "ii", "iii", "iv", "v", "vi"]
CASE_LABEL = {"i": "(i) mismatched", "ii": "(ii) matched DC gain", "iii": "(iii) PMFBC, full order",
              "iv": "(iv) PMFBC", "v": "(v) PMFBC+DDOB", "vi": "(vi) PMFBC+DDOB+ZPETC"}
# Yeh & Hsu 2004, Tables 1-4 (mm); case (iii) was not run on the machine.
PAPER = {
    ("circle", 5000): {"contour_rms_mm": [0.131848, 0.024243, None, 0.024672, 0.014465, 0.004116],
                       "tracking_rms_mm": [1.02469, 1.20283, None, 1.110041, 1.174985, 0.005239],
                       "roundness_mm": [0.412357, 0.098839, None, 0.091662, 0.035097, 0.031962]},
    ("circle", 600): {"contour_rms_mm": [0.031189, 0.032109, None, 0.029129, 0.001581, 0.0016],
                      "tracking_rms_mm": [0.1724, 0.204648, None, 0.188983, 0.152142, 0.001869],
                      "roundness_mm": [0.109846, 0.143246, None, 0.132729, 0.018544, 0.019013]},
    ("line", 5000): {"contour_rms_mm": [0.145338, 0.009627, None, 0.002725, 0.002107, 0.001998],
                     "tracking_rms_mm": [0.824483, 0.963995, None, 0.887487, 0.93199, 0.005302]},
    ("line", 600): {"contour_rms_mm": [0.024047, 0.009576, None, 0.006900, 0.001073, 0.001068],
                    "tracking_rms_mm": [0.165731, 0.196732, None, 0.181819, 0.146752, 0.001694]},
}
TABLES = [(1, "circle", 5000), (2, "circle", 600), (3, "line", 5000), (4, "line", 600)]
COLUMNS = ["case", "contour", "feed_mm_min", "contour_rms_mm", "contour_max_mm", "tracking_rms_mm",
           "roundness_mm"]
MEASURES = [("contour_rms_mm", "Contouring error (RMS, mm)"),
            ("contour_max_mm", "Contouring error (max, mm)"),
            ("tracking_rms_mm", "Tracking error (RMS, mm)"), ("roundness_mm", "Roundness (mm)"),
            ("circular_deviation_mm", "Circular deviation, ISO 230-4 (mm)")]


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(row for row in f if not row.startswith("#")))


def fmt(x):
    return "—" if x is None else ("%.4g" % x)


def write_tables(runs, out):
    with open(os.path.join(out, "paper_tables.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(COLUMNS)
        for r in runs:
            w.writerow([r[c] for c in COLUMNS])
    by = {(r["case"], r["contour"], int(float(r["feed_mm_min"]))): r for r in runs}
    lines = ["# The paper's experiment on the simulated cell",
             "",
             "Written by `scripts/paper_experiment` (cases (i)-(vi) on the four contours through the "
             "ROS stack, lockstep). Each cell: **simulation** / paper (Yeh & Hsu 2004, Tables 1-4; "
             "case (iii) was not run on the machine). Lengths in mm.",
             ""]
    for number, contour, feed in TABLES:
        lines.append("## Table %d: %s, %g m/min" % (number, "30 mm circle" if contour == "circle"
                                                    else "100 mm line at 45 deg", feed / 1000.0))
        lines.append("")
        lines.append("| | " + " | ".join(CASE_LABEL[c] for c in CASES) + " |")
        lines.append("|---" * (len(CASES) + 1) + "|")
        for key, label in MEASURES:
            if contour == "line" and key in ("roundness_mm", "circular_deviation_mm"):
                continue
            paper = PAPER[(contour, feed)].get(key, [None] * 6)
            cells = []
            for i, c in enumerate(CASES):
                sim = float(by[(c, contour, feed)][key])
                cells.append("**%s** / %s" % (fmt(sim), fmt(paper[i])))
            lines.append("| %s | %s |" % (label, " | ".join(cells)))
        lines.append("")
    with open(os.path.join(out, "paper_tables.md"), "w") as f:
        f.write("\n".join(lines))
    return by


def bode_figures(records, out):
    bode = {c: np.genfromtxt(os.path.join(records, "bode_%s.csv" % c), delimiter=",", names=True)
            for c in CASES}
    w = bode["iv"]["w_rad_s"]
    # Fig. 5: the true plants and their reduced models.
    fig, ax = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for axis, style in (("x", "-"), ("y", "--")):
        b = bode["iv"]
        ax[0].semilogx(w, b[axis + "_plant_mag_db"], "k" + style, label=axis + " plant (eq. 5-6)")
        ax[0].semilogx(w, b[axis + "_nominal_mag_db"], "r" + style, label=axis + " model (eq. 7-8)")
        ax[1].semilogx(w, b[axis + "_plant_phase_deg"], "k" + style)
        ax[1].semilogx(w, b[axis + "_nominal_phase_deg"], "r" + style)
    ax[0].set_ylabel("magnitude [dB]")
    ax[1].set_ylabel("phase [deg]")
    ax[1].set_xlabel("frequency [rad/s]")
    ax[0].legend(fontsize=8)
    ax[0].set_title("Velocity loops and their reduced models (Fig. 5)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig_plants.png"), dpi=110)
    plt.close(fig)
    # Figs. 2-4, 6: the closed loops of both axes on the true plants, per case.
    fig, ax = plt.subplots(1, 3, figsize=(12, 4), sharey=True)
    for a, c in zip(ax, ["i", "ii", "iv"]):
        b = bode[c]
        a.semilogx(w, b["x_T_true_plant_mag_db"], "b-", label="T_x")
        a.semilogx(w, b["y_T_true_plant_mag_db"], "r--", label="T_y")
        a.set_title(CASE_LABEL[c])
        a.set_xlabel("frequency [rad/s]")
        a.grid(True, which="both", alpha=0.3)
    ax[0].set_ylabel("|T| [dB] on the true plants")
    ax[0].legend()
    fig.suptitle("Closed loops of X and Y (Figs. 2-4, 6): matched by PMFBC")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig_closed_loops.png"), dpi=110)
    plt.close(fig)
    # Fig. 9 (Q N of the DDOB) and Fig. 11 (F T with the optimal ZPETC).
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    for axis, style in (("x", "b-"), ("y", "r--")):
        ax[0].semilogx(w, bode["v"][axis + "_QN_mag_db"], style, label=axis)
        ax[1].semilogx(w, bode["vi"][axis + "_FT_mag_db"], style, label=axis + " optimal ZPETC")
    ax[0].set_title("DDOB: |Q N_n| (Fig. 9)")
    ax[1].set_title("ZPETC: |F T| (Fig. 11)")
    ax[1].set_ylim(-6, 3)
    for a in ax:
        a.set_xlabel("frequency [rad/s]")
        a.set_ylabel("magnitude [dB]")
        a.grid(True, which="both", alpha=0.3)
        a.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig_ddob_zpetc.png"), dpi=110)
    plt.close(fig)


def contour_figures(records, by, out):
    def record(row):
        return np.genfromtxt(os.path.join(records, "contour_%s.csv" % row["contour_id"]),
                             delimiter=",", names=True, skip_header=1)
    shown = ["i", "ii", "iv", "v", "vi"]
    # Figs. 12-15: the actual circles with the radial error magnified.
    fig, ax = plt.subplots(2, len(shown), figsize=(3.2 * len(shown), 6.6),
                           subplot_kw={"projection": "polar"})
    for row_i, feed in enumerate((5000, 600)):
        for a, c in zip(ax[row_i], shown):
            d = record(by[(c, "circle", feed)])
            x0 = d["r_x"][0] - 0.03  # the centre: the start is at 0 deg, 30 mm out
            y0 = d["r_y"][0]
            theta = np.arctan2(d["a_y"] - y0, d["a_x"] - x0)
            radial = np.hypot(d["a_x"] - x0, d["a_y"] - y0) - 0.03
            a.plot(theta, radial * 1e3, "b-", lw=0.6)
            a.set_rlim(-0.5 if feed == 5000 else -0.15, 0.5 if feed == 5000 else 0.15)
            a.set_title("%s\n%g m/min" % (CASE_LABEL[c], feed / 1000.0), fontsize=8)
            a.tick_params(labelsize=6)
    fig.suptitle("Radial error of the actual circle [mm] (0 = on the programmed circle; Figs. 12-15)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig_circles.png"), dpi=110)
    plt.close(fig)
    # Fig. 16: the contour error along the line.
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    for a, feed in zip(ax, (5000, 600)):
        for c, style in (("ii", "r--"), ("iv", "b-"), ("vi", "g-.")):
            d = record(by[(c, "line", feed)])
            t = (d["cycle"] - d["cycle"][0]) * 1e-3
            a.plot(t, d["contour_error"] * 1e3, style, lw=0.8, label=CASE_LABEL[c])
        a.set_title("100 mm line, %g m/min (Fig. 16)" % (feed / 1000.0))
        a.set_xlabel("time [s]")
        a.set_ylabel("contour error [mm]")
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig_lines.png"), dpi=110)
    plt.close(fig)
    # Figs. 17-18: errors normalised to the matched DC-gain design (case ii).
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    labels = ["circle 5", "circle 0.6", "line 5", "line 0.6"]
    keys = [("circle", 5000), ("circle", 600), ("line", 5000), ("line", 600)]
    for a, measure, title in ((ax[0], "contour_rms_mm", "contouring error (Fig. 17)"),
                              (ax[1], "tracking_rms_mm", "tracking error (Fig. 18)")):
        width = 0.25
        for j, c in enumerate(["iv", "v", "vi"]):
            values = [float(by[(c, k, f)][measure]) / float(by[("ii", k, f)][measure])
                      for k, f in keys]
            a.bar(np.arange(4) + (j - 1) * width, values, width, label=CASE_LABEL[c])
        a.set_xticks(np.arange(4))
        a.set_xticklabels(labels)
        a.set_yscale("log")
        a.set_ylabel("RMS / RMS of case (ii)")
        a.set_title("Normalised " + title)
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig_normalized.png"), dpi=110)
    plt.close(fig)


def main():
    records, out = sys.argv[1], sys.argv[2]
    runs = read_csv(os.path.join(records, "runs.csv"))
    for r in runs:
        for k in r:
            if k not in ("case", "contour") and not math.isfinite(float(r[k])):
                raise SystemExit("paper_figures: non-finite %s in %s" % (k, r))
    by = write_tables(runs, out)
    bode_figures(records, out)
    contour_figures(records, by, out)
    print("paper_figures: wrote paper_tables.csv, paper_tables.md and fig_*.png to " + out)


if __name__ == "__main__":
    main()
