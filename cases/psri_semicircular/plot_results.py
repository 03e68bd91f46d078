#!/usr/bin/python3
"""Plots of the four-variant study of this case (README.md): the in-bed and total pressure drops against
time (from 0.05 s: the first gas steps after the insertion swing by tens of kPa), and the time-averaged
axial voidage profiles.

    /usr/bin/python3 cases/psri_semicircular/plot_results.py OUT_DIR RUN_DIR [RUN_DIR ...]

Each RUN_DIR is a `cgdem run` output (or a `cgdem study` variant folder) holding summary.json and
probes.csv; the label is the folder name. Writes OUT_DIR/pressure_time.png and voidage_profiles.png.
"""
import csv
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def load(run):
    with open(os.path.join(run, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(run, "probes.csv")) as f:
        rows = list(csv.DictReader(f))
    return summary, rows


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out, runs = sys.argv[1], sys.argv[2:]
    os.makedirs(out, exist_ok=True)
    data = [(os.path.basename(os.path.normpath(r)), *load(r)) for r in runs]

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6.5, 5.5), sharex=True)
    for label, _, rows in data:
        rows = [r for r in rows if float(r["time_s"]) >= 0.05]   # past the first steps' start-up pulse
        t = [float(r["time_s"]) for r in rows]
        top.plot(t, [float(r["total"]) for r in rows], lw=0.6, label=label)
        bottom.plot(t, [float(r["in_bed"]) for r in rows], lw=0.6, label=label)
    top.set_ylabel("total drop h0 - top [Pa]")
    bottom.set_ylabel("in-bed drop h0 - h0.9144 [Pa]")
    bottom.set_xlabel("time [s]")
    top.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "pressure_time.png"), dpi=110)

    fig, ax = plt.subplots(figsize=(5, 4))
    for label, s, _ in data:
        profile = s["voidage_profile"]
        ax.plot(profile["voidage"], profile["z_m"], label=label)
    ax.set_xlabel("time-averaged voidage")
    ax.set_ylabel("height [m]")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "voidage_profiles.png"), dpi=110)


if __name__ == "__main__":
    main()
