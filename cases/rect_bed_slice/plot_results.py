#!/usr/bin/python3
"""Plots of a cgdem study of this case (README.md): mean bed height h_p against l with its RMS, the
time-averaged axial voidage profiles, and h_p and the bed pressure drop against time.

    /usr/bin/python3 cases/rect_bed_slice/plot_results.py OUT_DIR RUN_DIR [RUN_DIR ...]

Each RUN_DIR is a variant folder of `cgdem study` (or any `cgdem run` output) holding summary.json and
probes.csv; the label is the folder name. Writes OUT_DIR/bed_height.png, voidage_profiles.png,
time_series.png.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from study_plots import plt, runs_from_arguments  # noqa: E402  (cases/study_plots.py)


def main():
    out, data = runs_from_arguments(__doc__)

    fig, ax = plt.subplots(figsize=(5, 3.5))
    for label, s, _ in data:
        ax.errorbar(s["scale_factor"], s["bed"]["mean_height_m"] * 1e3, yerr=s["bed"]["rms_height_m"] * 1e3,
                    fmt="o", capsize=4, label=label)
    ax.set_xlabel("coarse-graining level l")
    ax.set_ylabel("mean bed height h_p [mm] (bar: RMS)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "bed_height.png"), dpi=110)

    fig, ax = plt.subplots(figsize=(5, 3.5))
    for label, s, _ in data:
        profile = s["voidage_profile"]
        ax.plot(profile["voidage"], [z * 1e3 for z in profile["z_m"]], label=label)
    ax.set_xlabel("time-averaged voidage")
    ax.set_ylabel("height [mm]")
    ax.set_ylim(0, 400)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "voidage_profiles.png"), dpi=110)

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6, 5), sharex=True)
    for label, _, rows in data:
        t = [float(r["time_s"]) for r in rows]
        top.plot(t, [float(r["bed_height_m"]) * 1e3 for r in rows], lw=0.8, label=label)
        bottom.plot(t, [float(r["bed_pa"]) for r in rows], lw=0.8, label=label)
    top.set_ylabel("h_p [mm]")
    bottom.set_ylabel("bed pressure drop [Pa]")
    bottom.set_xlabel("time [s]")
    top.legend(fontsize=7, ncol=3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "time_series.png"), dpi=110)


if __name__ == "__main__":
    main()
