#!/usr/bin/env python3
"""scripts/accuracy's two steps.

  accuracy_table.py machine CONFIG SCENARIO   the config with its simulated machine changed
  accuracy_table.py table DIR CASE...         results/accuracy.md from DIR's runs and designs
"""
import csv
import os
import platform
import sys

import yaml

SCENARIOS = [
    ("nominal", "the nominal machine"),
    ("gain_0.8", "plant gain x 0.8"),
    ("gain_1.2", "plant gain x 1.2"),
    ("friction_x2", "friction x 2"),
]
CONTOURS = [("circle", 5000), ("line", 5000), ("circle", 600), ("line", 600)]


def machine(config, scenario):
    with open(config) as f:
        c = yaml.safe_load(f)
    sim = c.setdefault("simulation", {})
    if scenario.startswith("gain_"):
        sim["plant_gain"] = float(scenario[len("gain_"):])
    elif scenario == "friction_x2":
        fr = sim["friction"]
        for k in ("coulomb", "stiction"):
            fr[k] = 2.0 * float(fr[k])
    elif scenario != "nominal":
        sys.exit("accuracy_table.py: unknown scenario " + scenario)
    yaml.safe_dump(c, sys.stdout, sort_keys=False)


def um(v):
    return "%.2f" % (float(v) * 1e3)


def table(work, cases):
    rows = {}
    for scenario, _ in SCENARIOS:
        with open(os.path.join(work, scenario + ".csv")) as f:
            for r in csv.DictReader(f):
                rows[(scenario, r["case"], r["contour"], int(r["feed_mm_min"]))] = r
    out = ["# Accuracy against the conventional baseline, at the robustness a shop keeps", ""]
    out.append(
        "`bash scripts/accuracy` on %d cores (%s): the ROS cell in lockstep on "
        "`config/dyna1007.yaml`'s simulated DYNA 1007 (friction with stiction, 1 um encoder). "
        "*pid_ff*: LinuxCNC's pid with velocity and acceleration feedforward, tuned by "
        "`pmfbc_design --tune-pid` at Ms <= 2; *vi*: the paper's PMFBC + DDOB + optimal ZPETC; "
        "*vii*: PMFBC + DDOB + optimal ZPETC at Ms <= 2 with the friction feedforward (the "
        "simulated machine's friction model); *pid_ff_friction*: the baseline with the same "
        "friction feedforward. "
        "The designs are made on the config's plants and kept; the perturbed rows change only "
        "the simulated machine. RMS contour / RMS tracking [um], roundness [um] on the circles."
        % (os.cpu_count(), platform.machine()))
    out.append("")
    head = "| machine | contour | " + " | ".join(
        "%s contour | %s tracking | %s roundness" % (c, c, c) for c in cases) + " |"
    out.append(head)
    out.append("|---|---|" + "---|---|---|" * len(cases))
    for scenario, label in SCENARIOS:
        for contour, feed in CONTOURS:
            cells = []
            for c in cases:
                r = rows[(scenario, c, contour, feed)]
                rd = um(r["roundness_mm"]) if contour == "circle" else ""
                cells += [um(r["contour_rms_mm"]), um(r["tracking_rms_mm"]), rd]
            out.append("| %s | %s %d mm/min | %s |" % (label, contour, feed, " | ".join(cells)))
    out += ["", "Margins on the true plants (`pmfbc_design --config config/dyna1007.yaml --case C`):",
            "", "| case | axis | Ms | gain margin [dB] | phase margin [deg] |", "|---|---|---|---|---|"]
    for c in cases:
        with open(os.path.join(work, "design_" + c + ".yaml")) as f:
            d = yaml.safe_load(f)
        for axis, a in d["axes"].items():
            m = a["margins"]
            out.append("| %s | %s | %.2f | %.1f | %.1f |" % (
                c, axis, 1.0 / m["modulus"], m["gain_db"], m["phase_deg"]))
    print("\n".join(out))


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "machine":
        machine(sys.argv[2], sys.argv[3])
    elif len(sys.argv) >= 4 and sys.argv[1] == "table":
        table(sys.argv[2], sys.argv[3:])
    else:
        sys.exit(__doc__)
