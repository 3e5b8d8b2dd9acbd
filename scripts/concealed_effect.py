#!/usr/bin/env python3
"""What a harness case's concealed effect does on the truth's own beds, against what the
diagnosis' signature of that mechanism says it does (docs/diagnosis.md, the tenth look).

The case's truth passes are paired with twins: the same generator (the same beds, the same
noise and nuisance draws) with the concealed setting removed. The difference, pass by pass,
is the effect on those beds. The diagnosis measured the mechanism's signature on its own
beds (11, 12, ...) at its probe; times (truth value - base value) it is the effect it
expects. Where the two disagree, no ranking can name the mechanism from these beds.

  python3 scripts/concealed_effect.py CASE [--out OUT] [--furrowsim BIN] [--diagnosis JSON]

CASE: a case of scenarios/diagnosis/case_CASE.yaml whose truth and diagnosis are in
OUT/CASE (default OUT=out/harness: `bash scripts/diagnosis_harness.sh CASE`). Writes the twin
to OUT/CASE/twin/ (resumable: the generator keeps its finished runs) and prints, per
feature, the effect (mean +- se and median of the six pass differences) beside the
signature's expectation, then the effect's amplitude along the signature (1: as expected)
and the cosine between the two (1/sigma^2-weighted). Features here are plain means of the
samples over the steady region and its travel windows (the diagnosis' own are batch means
over the same spans). Standard library only.
"""
import argparse
import csv
import json
import math
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CHANNELS = [("depth", "depth_mm"), ("draft", "draft_N"), ("vertical", "vertical_N"),
            ("spring_deflection", "spring_deflection_mm")]


def twin_generator(case_yaml, twin_yaml):
    """The case's generator without its concealed `set`, with an absolute scenario path."""
    lines = open(case_yaml, encoding="utf-8").read().splitlines()
    out, in_set, found = [], False, False
    for line in lines:
        if in_set:
            if re.match(r"^\s+- ", line):
                continue
            in_set = False
        if re.match(r"^set:\s*$", line):
            out.append("set: []")
            in_set = found = True
        elif re.match(r"^set:\s*\[", line):
            out.append("set: []")
            found = True
        elif line.startswith("truth:"):
            out.append("truth: {mechanism: none}")
        elif line.startswith("scenario:"):
            path = line.split(":", 1)[1].split("#")[0].strip()
            out.append("scenario: " + os.path.join(os.path.dirname(os.path.abspath(case_yaml)), path))
        else:
            out.append(line)
    if not found:
        sys.exit(f"{case_yaml}: no top-level 'set:' to remove")
    os.makedirs(os.path.dirname(twin_yaml), exist_ok=True)
    with open(twin_yaml, "w", encoding="utf-8") as f:
        f.write("# The twin of " + os.path.relpath(case_yaml, ROOT) +
                " (scripts/concealed_effect.py): its concealed setting removed\n")
        f.write("\n".join(out) + "\n")


def pass_features(path, start, end, windows):
    """Plain means of each channel over the steady region and each travel window."""
    rows = list(csv.reader(line for line in open(path, encoding="utf-8") if not line.startswith("#")))
    head, data = rows[0], [[float(v) for v in r] for r in rows[1:]]
    x = head.index("travel_mm")
    out = {}
    for name, col in CHANNELS:
        k = head.index(col)

        def mean(lo, hi):
            v = [r[k] for r in data if lo <= r[x] < hi]
            if not v:
                sys.exit(f"{path}: no samples of {col} in [{lo}, {hi}) mm")
            return sum(v) / len(v)

        out[name + ".steady"] = mean(start, end)
        for w in range(windows):
            span = (end - start) / windows
            out[f"{name}.w{w + 1}"] = mean(start + w * span, start + (w + 1) * span)
    return out


def median(v):
    s = sorted(v)
    n = len(s)
    return s[n // 2] if n % 2 else 0.5 * (s[n // 2 - 1] + s[n // 2])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("case")
    ap.add_argument("--out", default="out/harness")
    ap.add_argument("--furrowsim", default=os.path.join(ROOT, "build/app/furrowsim"))
    ap.add_argument("--diagnosis", help="diagnosis.json (default OUT/CASE/diagnosis/)")
    ap.add_argument("--jobs", default=str(os.cpu_count() or 1))
    a = ap.parse_args()
    case_yaml = os.path.join(ROOT, "scenarios/diagnosis", f"case_{a.case}.yaml")
    base = os.path.join(a.out, a.case)
    if not os.path.exists(case_yaml):
        sys.exit(f"no such case: {case_yaml}")
    truth_json = os.path.join(base, "truth/truth.json")
    if not os.path.exists(truth_json):
        sys.exit(f"{truth_json}: missing; run the case first "
                 f"(OUT={a.out} bash scripts/diagnosis_harness.sh {a.case})")
    truth = json.load(open(truth_json, encoding="utf-8"))
    if truth.get("mechanism", "none") == "none":
        sys.exit(f"case {a.case}: nothing is concealed, no effect to measure")
    diag_json = a.diagnosis or os.path.join(base, "diagnosis/diagnosis.json")
    if not os.path.exists(diag_json):
        sys.exit(f"{diag_json}: missing; diagnose the case first")
    diag = json.load(open(diag_json, encoding="utf-8"))
    mech = truth["mechanism"]
    m = [x for x in diag["mechanisms"] if x["id"] == mech]
    sig = [c for c in diag["ranking"]["candidates"] if c["mechanism"] == mech and "signature" in c]
    if not m or not sig:
        sys.exit(f"{mech}: not ranked in the diagnosis, so it has no signature")
    dtheta = truth["value"] - m[0]["base"]
    slope = {s["feature"]: (s["per_unit"], s["se"]) for s in sig[0]["signature"]}

    twin_yaml = os.path.join(base, "twin", "generator.yaml")
    twin_generator(case_yaml, twin_yaml)
    subprocess.run([a.furrowsim, "synthesize", twin_yaml, "--out", os.path.join(base, "twin"),
                    "--jobs", a.jobs], check=True, stdout=subprocess.DEVNULL)

    f = diag["features"]
    rec_t, rec_w = os.path.join(base, "truth/recordings"), os.path.join(base, "twin/recordings")
    diffs = {}
    for name in sorted(os.listdir(rec_t)):
        if not name.endswith(".csv") or name.endswith("_profile.csv"):
            continue
        if not os.path.exists(os.path.join(rec_w, name)):
            continue  # a pass lost in either (the overlap check): no pair
        cond = name.rsplit("_", 1)[0]
        ft = pass_features(os.path.join(rec_t, name), f["steady_start_mm"], f["steady_end_mm"], f["windows"])
        fw = pass_features(os.path.join(rec_w, name), f["steady_start_mm"], f["steady_end_mm"], f["windows"])
        for k in ft:
            diffs.setdefault(cond + "." + k, []).append(ft[k] - fw[k])

    print(f"{mech}: truth {truth['value']:.4g}, base {m[0]['base']:.4g}, probe {m[0]['probe']:.4g} "
          f"({m[0]['unit']}); expected = signature x {dtheta:.4g}")
    print(f"{'feature':38s} {'effect':>9s} {'se':>8s} {'t':>5s} {'median':>9s} | {'expected':>9s} {'se':>8s}")
    num = den = tt = ee = 0.0
    used = 0
    for k in sorted(diffs):
        v = diffs[k]
        n = len(v)
        mean = sum(v) / n
        se = math.sqrt(sum((x - mean) ** 2 for x in v) / ((n - 1) * n)) if n > 1 else float("nan")
        s, s_se = slope.get(k, (float("nan"), float("nan")))
        e, e_se = s * dtheta, abs(s_se * dtheta)
        t = mean / se if se > 0 else float("nan")
        print(f"{k:38s} {mean:9.2f} {se:8.2f} {t:5.1f} {median(v):9.2f} | {e:9.2f} {e_se:8.2f}")
        if se > 0 and not math.isnan(e):
            w = 1.0 / (se * se + e_se * e_se)
            num += w * mean * e
            den += w * e * e
            tt += w * mean * mean
            ee += w * e * e
            used += 1
    if den > 0 and tt > 0:
        print(f"amplitude along the signature {num / den:.2f} (1: as expected), "
              f"cosine {num / math.sqrt(tt * ee):.2f}, over {used} features")


if __name__ == "__main__":
    main()
