#!/usr/bin/env python3
"""The pipeline's stage times, as measured, and what they give for 1, 4 and 16 shards.

Reads only committed files (the standard library, no build):
- each harness stage's `run.json` (its wall `duration_s`, the machine, the commits of its cases,
  adopted and stale counts) and `cases.csv` (every case's seconds, in case order);
- each shard folder's `shard-times.tsv` (`tools/shards.sh run` writes it: a stage's wall time in
  that shard, its machine and the COLMAP model it read; a shard stopped at the end of a sitting
  and resumed in another has a row per part, and its time is their sum).

A stage that ran whole has its run's wall time. A sharded stage (its `run.json` is a merge) has
the sum of its shards' wall times: the stage run on one machine, shard after shard. For N shards
the stage's wall is that time times the largest shard's share of the case seconds under the
harness's split (case k goes to shard k mod N, `experiments/src/harness/shard.rs`), so a
projection uses the measured seconds of the cases each shard would get, not an even split. It
leaves out each machine's set-up (the build, the venv and, for `localize`, the COLMAP model),
which the table states separately.

  python3 tools/stage_times.py                  the table, on stdout
  python3 tools/stage_times.py --write FILE     the table into FILE (results/stage_times.md)
  python3 tools/stage_times.py --check FILE     exit 1 unless FILE holds the table (README.md)
"""

import csv
import glob
import json
import os
import subprocess
import sys

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
SHARDS = (1, 4, 16)
BEGIN = "<!-- stage_times.py: begin -->"
END = "<!-- stage_times.py: end -->"


def phases():
    """[(phase, shardable, [stage, ...])] from `tools/shards.sh phases` (one list of phases)."""
    out = subprocess.run(
        ["bash", os.path.join(ROOT, "tools", "shards.sh"), "phases"],
        check=True, capture_output=True, text=True,
    ).stdout
    res = []
    for line in out.splitlines():
        head, stages = line.split(":", 1)
        name, how = head.split(" ", 1)
        res.append((name, how == "(shards)", stages.split()))
    return res


def runs():
    """experiment -> (its folder, run.json) for the pipeline's runs (not the budget study's)."""
    found = {}
    for f in sorted(glob.glob(os.path.join(ROOT, "results", "**", "run.json"), recursive=True)):
        rel = os.path.relpath(f, ROOT)
        if rel.startswith(os.path.join("results", "planning", "budget")):
            continue
        with open(f) as fh:
            d = json.load(fh)
        found[d["experiment"]] = (os.path.dirname(f), d)
    return found


def case_seconds(folder):
    f = os.path.join(folder, "cases.csv")
    if not os.path.exists(f):
        return None
    with open(f, newline="") as fh:
        return [float(r["seconds"]) for r in csv.DictReader(fh)]


def shard_times():
    """stage -> [row of a shard-times.tsv] over every shard folder under shards/."""
    by = {}
    for f in sorted(glob.glob(os.path.join(ROOT, "shards", "*", "shard-times.tsv"))):
        with open(f, newline="") as fh:
            for r in csv.DictReader(fh, delimiter="\t"):
                r["folder"] = os.path.relpath(os.path.dirname(f), ROOT)
                by.setdefault(r["stage"], []).append(r)
    return by


def largest_share(seconds, n):
    total = sum(seconds)
    if total <= 0:
        return 1.0 / n
    parts = [0.0] * n
    for k, s in enumerate(seconds):
        parts[k % n] += s
    return max(parts) / total


def fmt_s(s):
    if s is None:
        return "-"
    if s < 120:
        return f"{s:.1f} s"
    if s < 7200:
        return f"{s / 60:.1f} min"
    return f"{s / 3600:.2f} h"


def short(commits):
    return ", ".join(sorted(c[:7] for c in commits)) or "-"


def table():
    found = runs()
    shards = shard_times()
    rows = []
    totals = {n: 0.0 for n in SHARDS}
    missing = []
    not_current = []
    for phase, shardable, stages in phases():
        for s in stages:
            if s not in found:
                missing.append(s)
                rows.append(f"| {phase} | {s} | - | not a harness stage (no run.json) | - | - | - |")
                continue
            folder, d = found[s]
            cases = d.get("cases")
            adopted = d.get("cases_adopted") or 0
            stale = d.get("cases_stale") or 0
            if adopted or stale or not d.get("commits"):
                not_current.append(s)
            sec = case_seconds(folder)
            mine = shards.get(s, [])
            if d.get("merged_from") and mine:
                wall = sum(float(r["seconds"]) for r in mine)
                folders = sorted({r["folder"] for r in mine})
                stopped = sorted({r["folder"] for r in mine if r.get("status", "done") != "done"})
                how = f"{len(folders)} shards in turn ({', '.join(folders)})"
                if stopped:
                    how += f"; stopped and resumed: {', '.join(stopped)}"
                hosts = sorted({r["host"] for r in mine})
                models = sorted({r["model"] for r in mine if r["model"] != "-"})
                merge = float(d.get("duration_s") or 0.0)
            else:
                wall = float(d.get("duration_s") or 0.0)
                how = "whole"
                hosts = [d.get("machine", "?")]
                models = []
                merge = 0.0
            proj = []
            for n in SHARDS:
                if shardable and sec:
                    t = wall * largest_share(sec, n) + merge
                else:
                    t = wall + merge
                totals[n] += t
                proj.append(fmt_s(t))
            note = "; ".join(hosts)
            if models:
                note += "; models " + " / ".join(models)
            rows.append(
                f"| {phase} | {s} | {cases} | {fmt_s(wall)} ({how}) | "
                f"{short(d.get('commits') or {})} | {note} | {' / '.join(proj)} |"
            )
    head = (
        "| phase | stage | cases | measured wall | commits | machine | 1 / 4 / 16 shards |\n"
        "|---|---|---|---|---|---|---|"
    )
    total = " / ".join(fmt_s(totals[n]) for n in SHARDS)
    lines = [head, *rows, f"| **total** | | | | | | **{total}** |"]
    notes = []
    if missing:
        notes.append(f"Without a run record (not timed here): {', '.join(missing)}.")
    if not_current:
        notes.append(
            "Not (yet) computed whole by current code (adopted or stale cases, or no commits "
            f"recorded): {', '.join(not_current)}."
        )
    notes.append(
        "A sharded stage's time is its shards' wall times summed (one machine, shard after "
        "shard) plus the merge; for N shards, that time times the largest shard's share of the "
        "case seconds (case k in shard k mod N) plus the merge, phases one after another. "
        "Each machine's set-up is extra: the build, the venv and, before `localize`, the "
        "`map` phase's COLMAP model."
    )
    return "\n".join(lines) + "\n\n" + "\n".join(notes) + "\n"


def main(argv):
    text = table()
    if len(argv) == 1:
        sys.stdout.write(text)
        return 0
    if len(argv) == 3 and argv[1] == "--write":
        tmp = argv[2] + ".tmp"
        with open(tmp, "w") as fh:
            fh.write("# Stage times (`python3 tools/stage_times.py`)\n\n" + text)
        os.replace(tmp, argv[2])
        return 0
    if len(argv) == 3 and argv[1] == "--check":
        with open(argv[2]) as fh:
            doc = fh.read()
        if BEGIN not in doc or END not in doc:
            print(f"{argv[2]}: no {BEGIN} ... {END} block", file=sys.stderr)
            return 1
        got = doc.split(BEGIN, 1)[1].split(END, 1)[0].strip()
        if got != text.strip():
            print(f"{argv[2]}: the stage-time table differs from `python3 tools/stage_times.py`",
                  file=sys.stderr)
            return 1
        return 0
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
