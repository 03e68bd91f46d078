"""What the case plot scripts share (cases/*/plot_results.py): the output folders of `cgdem run` or of a
`cgdem study` variant, each read as (label, summary.json, probes.csv rows) with the folder name as label.
Matplotlib draws off-screen (Agg): the scripts write PNG files and need no display.
"""
import csv
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)


def load(run):
    with open(os.path.join(run, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(run, "probes.csv")) as f:
        rows = list(csv.DictReader(f))
    return summary, rows


def runs_from_arguments(usage):
    """OUT_DIR RUN_DIR [RUN_DIR ...] from the command line: the output folder (created) and the runs."""
    if len(sys.argv) < 3:
        sys.exit(usage)
    out, runs = sys.argv[1], sys.argv[2:]
    os.makedirs(out, exist_ok=True)
    return out, [(os.path.basename(os.path.normpath(r)), *load(r)) for r in runs]
