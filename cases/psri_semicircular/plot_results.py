#!/usr/bin/python3
"""Plots of the four-variant study of this case (README.md): the in-bed and total pressure drops against
time (from 0.05 s: the first gas steps after the insertion swing by tens of kPa), and the time-averaged
axial voidage profiles.

    /usr/bin/python3 cases/psri_semicircular/plot_results.py OUT_DIR RUN_DIR [RUN_DIR ...]

Each RUN_DIR is a `cgdem run` output (or a `cgdem study` variant folder) holding summary.json and
probes.csv; the label is the folder name. Writes OUT_DIR/pressure_time.png and voidage_profiles.png.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from study_plots import plt, runs_from_arguments  # noqa: E402  (cases/study_plots.py)


def main():
    out, data = runs_from_arguments(__doc__)

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6.5, 5.5), sharex=True)
    for label, _, rows in data:
        rows = [r for r in rows if float(r["time_s"]) >= 0.05]   # past the first steps' start-up pulse
        t = [float(r["time_s"]) for r in rows]
        top.plot(t, [float(r["total_pa"]) for r in rows], lw=0.6, label=label)
        bottom.plot(t, [float(r["in_bed_pa"]) for r in rows], lw=0.6, label=label)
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
