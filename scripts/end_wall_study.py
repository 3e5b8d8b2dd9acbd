#!/usr/bin/env python3
"""How the soil bin's end wall shows in furrow runs (docs/diagnosis.md, the eighth look).

    python3 scripts/end_wall_study.py spikes RUN_DIR...
        every run whose draft peaks at 3 kN or more: the peak, its tip travel, the end wall's
        x reaction there over the draft; and the end wall's share of the draft over the
        steady region, the median over the runs at each 10 mm of travel.
    python3 scripts/end_wall_study.py bins OUT
        the runs of bench/bin_length.sh in OUT (OUT/<variant>_L<mm>_s<seed>/): per bin length
        the base's steady draft and depth (mean and sd of the runs' summary.json) and, per
        10 mm of travel, its end wall share, draft and depth; and per
        variant the paired effect (variant − base, same bed) on the window medians (entry,
        w1, w2) of depth, draft, vertical force and spring, read every 2 mm of tip travel as
        diagnosis/features.h does, as mean / t over the beds.

The steady region is furrow_coarse.yaml's, 250–370 mm; STEADY_MM=280:470 sets another (the
main job's). Reads series.csv and summary.json; Python 3 standard library only; not part of
the build.
An approximation of the diagnosis' features (no batches, no noise model): for reading.
"""
import collections
import csv
import glob
import json
import math
import os
import re
import statistics
import sys

# m of tip travel: scenarios/diagnosis/furrow_coarse.yaml's travel.steady_*_mm, or STEADY_MM=A:B
STEADY = tuple(float(v) * 1e-3 for v in os.environ.get("STEADY_MM", "250:370").split(":"))
ENTRY = (STEADY[0] - 0.050, STEADY[0])  # the diagnosis' entry segment on that base
SPIKE_N = 3000.0


def series(run_dir):
    path = os.path.join(run_dir, "series.csv")
    if not os.path.exists(path):
        return None
    rows = list(csv.DictReader(line for line in open(path) if not line.startswith("#")))
    return rows or None


def print_share(run_dirs):
    """Per 10 mm of steady travel: the end wall's x reaction over the draft (median over the
    runs), and the draft and depth (mean over the runs)."""
    share, draft, depth = (collections.defaultdict(list) for _ in range(3))
    for d in run_dirs:
        for r in series(d) or []:
            x = float(r["tip_x_m"])
            f = float(r["draft_N"])
            if not STEADY[0] <= x <= STEADY[1]:
                continue
            b = int(x * 100) * 10
            draft[b].append(f)
            depth[b].append(float(r["depth_m"]) * 1e3)
            if f > 0.0:
                share[b].append(float(r["wall_xmax_fx_N"]) / f)
    print("  end wall x reaction / draft (median over runs): " +
          ", ".join(f"{b} mm {statistics.median(share[b]):.2f}" for b in sorted(share)))
    print("  draft N (mean): " +
          ", ".join(f"{b} mm {statistics.mean(draft[b]):.0f}" for b in sorted(draft)))
    print("  depth mm (mean): " +
          ", ".join(f"{b} mm {statistics.mean(depth[b]):.1f}" for b in sorted(depth)))


def spikes(run_dirs):
    found = []
    for d in run_dirs:
        rows = series(d)
        if rows is None:
            continue
        peak = max(rows, key=lambda r: abs(float(r["draft_N"])))
        p = float(peak["draft_N"])
        if p >= SPIKE_N:
            found.append((d, p, float(peak["tip_x_m"]) * 1e3, float(peak["wall_xmax_fx_N"]) / p))
    print(f"{len(run_dirs)} runs; {len(found)} with a draft peak of {SPIKE_N:.0f} N or more")
    for d, p, x, ratio in sorted(found, key=lambda f: f[1]):
        print(f"  {p:9.0f} N at {x:5.0f} mm, end wall / draft {ratio:4.2f}  {d}")
    print_share(run_dirs)


def window_features(run_dir):
    rows = series(run_dir)
    if rows is None or float(rows[-1]["tip_x_m"]) < STEADY[1] - 0.001:
        return None
    grid, g = [], ENTRY[0]  # the first row at or past each 2 mm of tip travel
    for r in rows:
        while float(r["tip_x_m"]) >= g - 1e-12:
            grid.append((g, r))
            g += 0.002
    mid = 0.5 * (STEADY[0] + STEADY[1])
    segments = {"entry": ENTRY, "w1": (STEADY[0], mid), "w2": (mid, STEADY[1])}
    channels = {"depth": ("depth_m", 1e3), "draft": ("draft_N", 1.0),
                "vertical": ("vertical_N", 1.0), "spring": ("spring_compression_m", 1e3)}
    out = {}
    for ch, (col, scale) in channels.items():
        for seg, (a, b) in segments.items():
            v = [float(r[col]) * scale for x, r in grid if a <= x < b + 1e-9]
            out[f"{ch}.{seg}"] = statistics.median(v)
    return out


def bins(out):
    runs = collections.defaultdict(dict)  # (variant, length) -> seed -> dir
    for d in glob.glob(os.path.join(out, "*_L*_s*")):
        m = re.fullmatch(r"(.+)_L(\d+)_s(\d+)", os.path.basename(d))
        if m and os.path.isdir(d):
            runs[(m[1], int(m[2]))][int(m[3])] = d
    lengths = sorted({L for _, L in runs})
    print("base, steady region (summary.json): runs, draft mean (sd) N, depth mean (sd) mm")
    for L in lengths:
        s = [json.load(open(os.path.join(d, "summary.json")))
             for d in runs.get(("base", L), {}).values()
             if os.path.exists(os.path.join(d, "summary.json"))]
        if len(s) < 2:
            continue
        dr = [x["draft_mean_N"] for x in s]
        de = [x["depth_mean_mm"] for x in s]
        print(f"  {L} mm: {len(s)} runs, draft {statistics.mean(dr):.0f} ({statistics.stdev(dr):.0f}),"
              f" depth {statistics.mean(de):.1f} ({statistics.stdev(de):.1f})")
        print_share([d for d in runs[("base", L)].values()
                     if os.path.exists(os.path.join(d, "summary.json"))])  # finished runs
    for variant in sorted({v for v, _ in runs if v != "base"}):
        for L in lengths:
            base, var = runs.get(("base", L), {}), runs.get((variant, L), {})
            fb = {s: window_features(base[s]) for s in base}
            fv = {s: window_features(var[s]) for s in var}
            seeds = sorted(s for s in fb if fb[s] and fv.get(s))
            if len(seeds) < 2:
                continue
            cells = []
            for k in fb[seeds[0]]:
                dd = [fv[s][k] - fb[s][k] for s in seeds]
                mu, se = statistics.mean(dd), statistics.stdev(dd) / math.sqrt(len(dd))
                cells.append(f"{k} {mu:+.1f}/{mu / se if se > 0 else 0.0:+.1f}")
            print(f"{variant} at {L} mm, {len(seeds)} beds (mean/t): " + "  ".join(cells))


if __name__ == "__main__":
    if len(sys.argv) >= 3 and sys.argv[1] == "spikes":
        spikes(sys.argv[2:])
    elif len(sys.argv) == 3 and sys.argv[1] == "bins":
        bins(sys.argv[2])
    else:
        sys.exit(__doc__)
