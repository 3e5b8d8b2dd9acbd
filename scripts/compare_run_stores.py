#!/usr/bin/env python3
"""Which runs of two run stores are the same run (docs/diagnosis.md, the ninth look).

    python3 scripts/compare_run_stores.py OLD_STORE NEW_STORE

Pairs the runs of two stores (directories of run-<hash>/, as `furrowsim diagnose --runs` and
`synthesize` keep them) by their scenario and whole `--set` list (case.json `scenario_path`
and `set`), which leaves out what a store's hash adds: the scenario's resolved
configuration. So after a change to the scenario or the material set, it says which runs the
change left bitwise the same (series.csv, any # comment lines left out) and which it
changed, listing the changed ones' sets (what every changed run sets, then each one's own
entries), and the runs either store has alone. Python 3 standard library only; not part of
the build.
"""
import glob
import hashlib
import json
import os
import sys


def runs(store):
    """(scenario, --set list) -> run directory, for every finished run of the store."""
    out = {}
    for d in sorted(glob.glob(os.path.join(store, "run-*"))):
        case, series = os.path.join(d, "case.json"), os.path.join(d, "series.csv")
        if os.path.exists(case) and os.path.exists(series):
            with open(case) as f:
                c = json.load(f)
            key = (c.get("scenario_path", ""), tuple(c["set"]))
            if key in out:
                print(f"warning: {d} and {out[key]} are the same run", file=sys.stderr)
            out[key] = d
    return out


def series_digest(run_dir):
    h = hashlib.sha256()
    with open(os.path.join(run_dir, "series.csv"), "rb") as f:
        for line in f:
            if not line.startswith(b"#"):
                h.update(line)
    return h.hexdigest()


def main(old_store, new_store):
    old, new = runs(old_store), runs(new_store)
    both = [s for s in new if s in old]
    same = [s for s in both if series_digest(old[s]) == series_digest(new[s])]
    changed = [s for s in both if s not in same]
    print(f"{len(new)} runs in {new_store}, {len(old)} in {old_store}, {len(both)} with the same"
          f" scenario and --set list: {len(same)} bitwise the same series, {len(changed)} changed")
    if changed:
        common = set.intersection(*(set(k[1]) for k in changed))
        print("every changed run sets: " + " ".join(x for x in changed[0][1] if x in common))
        for k in changed:
            own = " ".join(x for x in k[1] if x not in common)
            print("  " + os.path.basename(new[k]) + ": " + own)
    for name, a, b in ((new_store, new, old), (old_store, old, new)):
        alone = [k for k in a if k not in b]
        if alone:
            print(f"{len(alone)} runs of {name} have no run of the same scenario and --set list"
                  " in the other store")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
