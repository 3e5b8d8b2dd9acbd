#!/usr/bin/env python3
"""What a harness case's concealed effect does on the truth's own beds, against what the
diagnosis' signature of that mechanism says it does (docs/diagnosis.md, the eleventh look).

The case's truth passes are paired with twins: the same generator (the same beds, the same
seeds of noise and nuisance) with the concealed setting removed. The difference, pass by
pass, is the effect on those beds. The generator draws every pass's noise from one stream,
so a pass lost in only one of the two shifts the later passes' draws: the script says how
many pairs start at the same travel (their noise cancels) and how many do not. The diagnosis
measured the mechanism's signature on its own beds (11, 12, ... per condition, bed_seeds.h) at its probe; times
(truth value - base value) it is the effect the ranking expects (the near probe's line; a
far level of `--probe-levels 2` is not used here).

  python3 scripts/concealed_effect.py CASE [--out OUT] [--furrowsim BIN] [--diagnosis JSON]

CASE: a case of scenarios/diagnosis/case_CASE.yaml whose truth and diagnosis are in
OUT/CASE (default OUT=out/harness: `bash scripts/diagnosis_harness.sh CASE`). Writes the
twin to OUT/CASE/twin/ (its generator.yaml and recordings; the generator keeps finished
runs, so a second call runs nothing) and prints, per scored feature, the effect (mean, its
error and t over the pairs, and their median) beside the expectation (and its error), then:
- the amplitude of the effect along the expectation (1: as expected), with its error;
- their cosine, each feature weighted by 1 / (effect error^2 + expectation error^2);
- p: the share of the 2^n sign flips of the n pass pairs (whole passes: every condition of
  that pass number) whose cosine reaches the observed one. Pure noise gives cosines of either
  sign; p small says the effect lies along the signature.
Features are the diagnosis' scored ones, computed by `furrowsim features` with the
diagnosis' own scenario and travel regions (no copy of the feature code here). Standard
library only.
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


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


def median(v):
    s = sorted(v)
    n = len(s)
    return s[n // 2] if n % 2 else 0.5 * (s[n // 2 - 1] + s[n // 2])


def first_travel(path):
    """The first travel_mm sample of a furrow recording (CSV): where its pass starts."""
    with open(path, encoding="utf-8") as f:
        rows = (line for line in f if not line.startswith("#"))
        head = next(rows).strip().split(",")
        return float(next(rows).split(",")[head.index("travel_mm")])


def pass_features(furrowsim, diag, recordings):
    """Per furrow recording file name: its features as the diagnosis computes them."""
    f = diag["features"]
    run = subprocess.run([furrowsim, "features", "--scenario", diag["scenario"], "--recordings",
                          recordings, "--entry-mm", repr(f["entry_mm"]), "--steady-end-mm",
                          repr(f["steady_end_mm"])] + sum((["--set", x] for x in diag["set"]), []),
                         capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"furrowsim features on {recordings} failed ({run.returncode}): {run.stderr.strip()}")
    out = run.stdout
    return {os.path.basename(r["source"]): {x["name"]: x["value"] for x in r["features"]}
            for r in json.loads(out)["recordings"] if r["kind"] == "furrow"}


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

    scored = {r["feature"] for r in diag["located"]["residuals"] if r["scored"]}
    rec_t, rec_w = os.path.join(base, "truth/recordings"), os.path.join(base, "twin/recordings")
    feat_t = pass_features(a.furrowsim, diag, rec_t)
    feat_w = pass_features(a.furrowsim, diag, rec_w)
    diffs = {}  # feature: {pass number: truth - twin}
    aligned = shifted = 0
    for name in sorted(feat_t):
        if name not in feat_w:
            continue  # a pass lost in either (the overlap check): no pair
        rep = name[:-4].rsplit("_", 1)[1]
        if abs(first_travel(os.path.join(rec_t, name)) - first_travel(os.path.join(rec_w, name))) < 1e-9:
            aligned += 1
        else:
            shifted += 1
        ft, fw = feat_t[name], feat_w[name]
        for k in ft:
            if k in scored and k in fw:
                diffs.setdefault(k, {})[int(rep)] = ft[k] - fw[k]

    print(f"{mech}: truth {truth['value']:.4g}, base {m[0]['base']:.4g}, probe {m[0]['probe']:.4g} "
          f"({m[0]['unit']}); expected = signature x {dtheta:.4g}")
    print(f"pairs: {aligned + shifted}, {aligned} with the same noise draws, {shifted} shifted "
          "by a pass lost in one of the two")
    print(f"{'feature':34s} {'effect':>9s} {'se':>8s} {'t':>5s} {'median':>9s} {'n':>2s} | "
          f"{'expected':>9s} {'se':>8s}")
    rows = []  # (weight, expected, {pass: effect}) per feature
    for k in sorted(diffs):
        v = list(diffs[k].values())
        n = len(v)
        mean = sum(v) / n
        se = math.sqrt(sum((x - mean) ** 2 for x in v) / ((n - 1) * n)) if n > 1 else float("nan")
        s_, s_se = slope.get(k, (float("nan"), float("nan")))
        e, e_se = s_ * dtheta, abs(s_se * dtheta)
        t = mean / se if se > 0 else float("nan")
        print(f"{k:34s} {mean:9.2f} {se:8.2f} {t:5.1f} {median(v):9.2f} {n:2d} | {e:9.2f} {e_se:8.2f}")
        if se > 0 and not math.isnan(e):
            rows.append((1.0 / (se * se + e_se * e_se), e, diffs[k]))

    def cosine(sign):
        num = tt = ee = 0.0
        for w, e, by_pass in rows:
            mean = sum(sign.get(p, 1) * d for p, d in by_pass.items()) / len(by_pass)
            num += w * mean * e
            tt += w * mean * mean
            ee += w * e * e
        return num / math.sqrt(tt * ee) if tt > 0 and ee > 0 else 0.0

    if rows:
        den = sum(w * e * e for w, e, _ in rows)
        amp = sum(w * e * (sum(d.values()) / len(d)) for w, e, d in rows) / den
        passes = sorted({p for _, _, d in rows for p in d})
        observed = cosine({})
        flips = [cosine({p: (-1 if (bits >> i) & 1 else 1) for i, p in enumerate(passes)})
                 for bits in range(2 ** len(passes))]
        p_value = sum(c >= observed - 1e-12 for c in flips) / len(flips)
        print(f"amplitude along the expectation {amp:.2f} +- {1 / math.sqrt(den):.2f} "
              f"(1: as expected), cosine {observed:.2f} (sign flips: p = {p_value:.3f} of "
              f"{len(flips)}), over {len(rows)} features")


if __name__ == "__main__":
    main()
