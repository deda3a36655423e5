#!/usr/bin/python3
"""Measured against identified frequency responses.

usage: identify_plot.py PLANTS.yaml OUT.png [CONFIG.yaml]

PLANTS.yaml is what /cell/identify wrote (plants_file); the recorded data is PLANTS.yaml.csv beside
it (axis, sample, u, y per sample). Per axis: the empirical transfer function estimate (Welch
cross-spectrum over auto-spectrum of the recorded u and y), the identified model, and, with
CONFIG.yaml, the config's true plant (simulation) and nominal model. Magnitude and phase up to
Nyquist; writes OUT.png.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402


def welch(u, y, n=1024):
    """Cross- over auto-spectrum of u and y, Hann-windowed half-overlapping segments of n."""
    win = np.hanning(n)
    puu, puy = np.zeros(n // 2 + 1), np.zeros(n // 2 + 1, complex)
    for s in range(0, len(u) - n + 1, n // 2):
        fu, fy = np.fft.rfft(win * u[s:s + n]), np.fft.rfft(win * y[s:s + n])
        puu += np.abs(fu) ** 2
        puy += np.conj(fu) * fy
    return puy / puu


def response(num, den, w, ts):
    z = np.exp(-1j * w * ts)
    return np.polyval(num[::-1], z) / np.polyval(den[::-1], z)


def main():
    plants_file, out = sys.argv[1], sys.argv[2]
    plants = yaml.safe_load(open(plants_file))
    ts = float(plants["sample_time"])
    config = yaml.safe_load(open(sys.argv[3])) if len(sys.argv) > 3 else None
    data = {}
    for row in csv.DictReader(open(plants_file + ".csv")):
        data.setdefault(row["axis"], ([], []))
        data[row["axis"]][0].append(float(row["u"]))
        data[row["axis"]][1].append(float(row["y"]))
    axes = list(plants["axes"])
    fig, ax = plt.subplots(2, len(axes), figsize=(6 * len(axes), 7), squeeze=False)
    for c, name in enumerate(axes):
        u, y = (np.array(v) for v in data[name])
        n = 1024
        w = 2 * np.pi * np.fft.rfftfreq(n, ts)[1:]
        measured = welch(u - u.mean(), y - y.mean(), n)[1:]
        curves = [("measured (Welch)", measured, "."),
                  ("identified", response(plants["axes"][name]["num"], plants["axes"][name]["den"],
                                          w, ts), "-")]
        if config and name in config.get("axes", {}):
            for key, label in (("plant", "true plant"), ("nominal", "nominal model")):
                m = config["axes"][name][key]
                curves.append((label, response(m["num"], m["den"], w, ts), "--"))
        for label, h, style in curves:
            ax[0][c].semilogx(w, 20 * np.log10(np.abs(h)), style, label=label, markersize=3)
            ax[1][c].semilogx(w, np.degrees(np.unwrap(np.angle(h))), style, label=label,
                              markersize=3)
        ax[0][c].set_title("axis %s: V(z^-1)" % name)
        ax[0][c].set_ylabel("magnitude [dB]")
        ax[1][c].set_ylabel("phase [deg]")
        ax[1][c].set_xlabel("w [rad/s]")
        for a in ax[:, c]:
            a.grid(True, which="both", alpha=0.3)
            a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    print("identify_plot: wrote " + out)


if __name__ == "__main__":
    main()
