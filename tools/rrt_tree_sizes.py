#!/usr/bin/env python3
"""How large RRT*'s trees grew in one set of runs against the same runs (condition, setting,
landmark set, map, seed) of another commit: the median ratio of their vertices per condition and
map. RRT* plans to a wall-time budget, so this is how a host (or load) changes what a plan
reaches; README.md quotes it.

    python3 tools/rrt_tree_sizes.py --base COMMIT SOURCE...

A SOURCE is an rrt `summary.csv` or a folder of rrt markers (`<root>/state/rrt/`, as a shard
writes them); the base is `results/planning/rrt/summary.csv` at COMMIT (`git show`). Standard
library only.
"""

import argparse
import csv
import io
import pathlib
import statistics
import subprocess
import sys
import tomllib

KEY = ("condition", "config", "landmarks", "map", "seed")


def rows_of(source):
    p = pathlib.Path(source)
    if p.is_dir():
        out = []
        for f in sorted(p.glob("*.toml")):
            text = f.read_text()
            # The first line is the marker's checksum comment; TOML skips it.
            out.extend(tomllib.loads(text).get("rows", []))
        return out
    with open(p, newline="") as f:
        return list(csv.DictReader(f))


def key(r):
    return tuple(str(r[k]) for k in KEY)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--base", required=True, help="the commit whose committed summary is the base")
    ap.add_argument("sources", nargs="+")
    a = ap.parse_args()
    text = subprocess.run(
        ["git", "show", f"{a.base}:results/planning/rrt/summary.csv"],
        capture_output=True, text=True, check=True,
    ).stdout
    base = {key(r): int(r["vertices"]) for r in csv.DictReader(io.StringIO(text))}
    ratios = {}
    unmatched = 0
    for s in a.sources:
        for r in rows_of(s):
            b = base.get(key(r))
            if b is None or b == 0:
                unmatched += 1
                continue
            ratios.setdefault((r["condition"], r["map"]), []).append(int(r["vertices"]) / b)
    if not ratios:
        sys.exit("rrt_tree_sizes: no run of the sources is in the base")
    print(f"vertices against {a.base} (median ratio per condition and map; runs)")
    print("| condition | map | runs | median | min | max |")
    print("|---|---|---|---|---|---|")
    for (c, m), v in sorted(ratios.items()):
        print(f"| {c} | {m} | {len(v)} | {statistics.median(v):.2f} | {min(v):.2f} | {max(v):.2f} |")
    every = [x for v in ratios.values() for x in v]
    print(f"| all | all | {len(every)} | {statistics.median(every):.2f} | {min(every):.2f} | {max(every):.2f} |")
    if unmatched:
        print(f"({unmatched} runs without a base run with vertices, left out)")


if __name__ == "__main__":
    main()
