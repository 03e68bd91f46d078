#!/usr/bin/env python3
"""Side-by-side speed of two builds of one benchmark: runs BEFORE and AFTER alternately (this machine is
shared and noisy; alternating puts both under the same load), collects every figure a line of the bench's
output matches, and prints the medians and the ratio after/before per figure.

  tests/bench/compare_binaries.py --runs 5 --before OLD/bench_dem_bed --after NEW/bench_dem_bed -- --threads-max 2

Figures: bench_dem_bed's "N thread(s): X parcel-steps/s" (higher is better) and bench_coupled_bed's
"<mode> X ms per gas step" lines, keyed by the scene and thread count above them (lower is better).
"""
import argparse
import re
import statistics
import subprocess
import sys

PATTERNS = [
    # (regex, key builder, higher is better)
    (re.compile(r"^(\d+) thread\(s\): ([0-9.eE+-]+) parcel-steps/s"), lambda m, ctx: (f"dem {m.group(1)} thread(s) parcel-steps/s", float(m.group(2))), True),
    (re.compile(r"^\s+(concurrent|sequential)\s+([0-9.]+) ms per gas step"), lambda m, ctx: (f"{ctx['scene']} {ctx['threads']} thread(s) {m.group(1)} ms/step", float(m.group(2))), False),
]
SCENE = re.compile(r"^(\w+): \d+ cells, \d+ parcels")
THREADS = re.compile(r"^(\d+) thread\(s\), \d+ gas steps per mode")


def figures(output):
    ctx = {"scene": "?", "threads": "?"}
    found = {}
    for line in output.splitlines():
        if m := SCENE.match(line):
            ctx["scene"] = m.group(1)
        if m := THREADS.match(line):
            ctx["threads"] = m.group(1)
        for pattern, build, higher in PATTERNS:
            if m := pattern.match(line):
                key, value = build(m, ctx)
                found[key] = (value, higher)
    return found


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--before", required=True)
    parser.add_argument("--after", required=True)
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--samples", action="store_true", help="print every run's figure too")
    parser.add_argument("args", nargs="*")
    a = parser.parse_args()
    samples = {"before": {}, "after": {}}
    better = {}
    for run in range(a.runs):
        for label, binary in (("before", a.before), ("after", a.after)):
            out = subprocess.run([binary] + a.args, capture_output=True, text=True, check=True).stdout
            for key, (value, higher) in figures(out).items():
                samples[label].setdefault(key, []).append(value)
                better[key] = higher
            print(f"run {run + 1} {label} done", file=sys.stderr, flush=True)
    print(f"{'figure':<52} {'before':>12} {'after':>12} {'after/before':>13}  (medians of {a.runs}, alternated)")
    for key in sorted(better):
        b, f = samples["before"].get(key, []), samples["after"].get(key, [])
        if not b or not f:
            continue
        mb, mf = statistics.median(b), statistics.median(f)
        ratio = mf / mb
        # Speed-up > 1 means the after build is faster, whatever the figure's direction.
        speedup = ratio if better[key] else 1.0 / ratio
        print(f"{key:<52} {mb:>12.4g} {mf:>12.4g} {ratio:>13.4f}  (after {100 * (speedup - 1):+.1f} % speed)")
        if a.samples:
            print(f"    before: {' '.join(f'{v:.4g}' for v in b)}\n    after:  {' '.join(f'{v:.4g}' for v in f)}")


if __name__ == "__main__":
    main()
