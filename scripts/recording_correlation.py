#!/usr/bin/env python3
"""How the features of repeated furrow recordings go together across passes.

For each recordings directory (one truth's or field trial's passes), each pass of CONDITION
gives the window medians of depth, draft, vertical force and spring deflection (entry, w1, w2
of the base scenario's steady region) and the depth's and draft's robust sd; deviations are
taken about each directory's own mean, pooled over the directories, and their correlation
printed (docs/diagnosis.md#the-fifth-look-leave-one-out-the-null-on-independent-beds-and-the-adhesion-case).
An approximation of diagnosis/features.h (no batches, no noise model): for reading, not for
scoring. Python 3 standard library only; not part of the build.

    python3 scripts/recording_correlation.py uphill out/harness_v5/*/truth/recordings
"""
import csv
import glob
import math
import re
import statistics
import sys

STEADY = (250.0, 370.0)  # scenarios/diagnosis/furrow_coarse.yaml travel.steady_*_mm
ENTRY_MM = 60.0


def features(path):
    rows = list(csv.DictReader(line for line in open(path) if not line.startswith("#")))
    x = [float(r["travel_mm"]) for r in rows]
    lo, hi = STEADY
    mid = 0.5 * (lo + hi)
    out = {}
    for ch in ("depth_mm", "draft_N", "vertical_N", "spring_deflection_mm"):
        v = [float(r[ch]) for r in rows]
        for seg, (a, b) in (("entry", (lo - ENTRY_MM, lo)), ("w1", (lo, mid)), ("w2", (mid, hi))):
            out[ch.split("_")[0] + "." + seg] = statistics.median(
                [y for t, y in zip(x, v) if a <= t < b])
        if ch in ("depth_mm", "draft_N"):
            q = statistics.quantiles([y for t, y in zip(x, v) if lo <= t < hi], n=4)
            out[ch.split("_")[0] + ".fluct"] = (q[2] - q[0]) / 1.349
    return out


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    cond, dirs = sys.argv[1], sys.argv[2:]
    dev = []
    for d in dirs:
        f = [features(p) for p in sorted(glob.glob(f"{d}/{cond}_*.csv"))
             if re.fullmatch(re.escape(cond) + r"_\d+\.csv", p.rsplit("/", 1)[-1])]
        if len(f) < 2:
            continue
        mean = {k: statistics.mean(g[k] for g in f) for k in f[0]}
        dev += [{k: g[k] - mean[k] for k in g} for g in f]
    if not dev:
        sys.exit(f"no condition '{cond}' recorded twice in {dirs}")
    keys = list(dev[0])

    def corr(a, b):
        xa, xb = [r[a] for r in dev], [r[b] for r in dev]
        na, nb = math.sqrt(sum(t * t for t in xa)), math.sqrt(sum(t * t for t in xb))
        return sum(s * t for s, t in zip(xa, xb)) / (na * nb) if na > 0 and nb > 0 else 0.0

    print(f"{cond}: {len(dev)} passes from {len(dirs)} recording sets")
    print(" " * 18 + " ".join(f"{k[:7]:>7}" for k in keys))
    for a in keys:
        print(f"{a:<18}" + " ".join(f"{corr(a, b):7.2f}" for b in keys))


if __name__ == "__main__":
    main()
