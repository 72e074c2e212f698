#!/usr/bin/env python3
"""Compare two runs' result tables (the refactor proof of issue 11: "the quick pipeline's
summary.csv files are identical before and after the change").

usage: compare_tables.py BEFORE_DIR AFTER_DIR [FILE ...]

Both folders hold results laid out as results/ (<experiment>/summary.csv, planning/...). FILEs
(relative paths) default to every CSV in BEFORE_DIR. A file is compared byte for byte unless it
is listed in TIMED, whose wall-clock columns are dropped on both sides first, or in ROWS, where
only the rows a filter keeps are compared. Exit status 1 when anything differs or is missing.
"""
import csv
import sys
from pathlib import Path

# Wall-clock columns (never reproducible); every other column must match exactly.
TIMED = {
    "timing/summary.csv": {"median_us", "p10_us", "p90_us", "build_s"},
    "planning/trajopt/summary.csv": {"time_s", "time_per_iteration_ms", "time_per_evaluation_ms"},
    "planning/trajopt/traj_aver_iter_times.csv": {"mean_time_s", "mean_time_per_iteration_ms"},
    "planning/rrt/summary.csv": {"time_s", "first_solution_s", "info_query_us"},
    "iterations.csv": {"elapsed_s"},
    "growth.csv": {"elapsed_s"},
    "tree.csv": {"added_s"},
}
# Tables mixing deterministic and time-budgeted runs: compare the rows the filter keeps.
ROWS = {
    "planning/localization.csv": lambda row: row["planner"] == "trajopt",
}


def table(path, drop, keep_row):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    head = rows[0]
    cols = [i for i, h in enumerate(head) if h not in drop]
    out = [[head[i] for i in cols]]
    for r in rows[1:]:
        if keep_row is None or keep_row(dict(zip(head, r))):
            out.append([r[i] for i in cols])
    return out


def compare(before, after, rel):
    a, b = before / rel, after / rel
    if not (a.exists() and b.exists()):
        return False, f"missing (before {a.exists()}, after {b.exists()})"
    drop = TIMED.get(rel, TIMED.get(Path(rel).name, set()))
    keep_row = ROWS.get(rel)
    if not drop and keep_row is None:
        return a.read_bytes() == b.read_bytes(), "byte-identical"
    same = table(a, drop, keep_row) == table(b, drop, keep_row)
    how = []
    if drop:
        how.append(f"without the timed columns {sorted(drop)}")
    if keep_row is not None:
        how.append("on the deterministic rows")
    return same, "identical " + ", ".join(how)


def main(argv):
    before, after = Path(argv[0]), Path(argv[1])
    files = argv[2:] or sorted(str(p.relative_to(before)) for p in before.rglob("*.csv"))
    bad = 0
    for rel in files:
        same, how = compare(before, after, rel)
        print(("SAME   " if same else "DIFFER ") + rel + f" ({'' if same else 'not '}{how})")
        bad += not same
    print(f"{len(files)} files compared, {bad} differ")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
