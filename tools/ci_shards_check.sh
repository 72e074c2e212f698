#!/usr/bin/env bash
# The batch-engine steps (tools/shards.sh run and merge: what .github/workflows/reproduce.yml and
# tools/slurm/ run) on the quick pipeline, against its whole run: the `plan` phase (rrt, trajopt)
# and the `localize` phase (plan_eval), each as 3 shards under their own roots plus a merge.
# Every merged table must equal the whole run's row for row in every column but the measured
# times (the quick RRT* stops at a number of iterations, so it plans the same trees), and every
# merged run.json must count all its cases as read from the 3 shards, none computed.
# Run after `reproduce --quick` (CI does); the merges leave the quick outputs as they were.
set -euo pipefail
cd "$(dirname "$0")/.."
py=.venv/bin/python
res=out/quick/results
work=out/quick/shards-check
rm -rf "$work"
mkdir -p "$work/whole"
# The tables each phase writes (quick layout), and its run.json files.
plan_tables=(planning/rrt/summary.csv planning/rrt/variants.csv planning/trajopt/summary.csv)
plan_runs=(planning/rrt/run.json planning/trajopt/run.json)
localize_tables=(planning/localization.csv planning/views.csv planning/failure_rates.csv)
localize_runs=(planning/run.json)
for t in "${plan_tables[@]}" "${localize_tables[@]}"; do
  mkdir -p "$work/whole/$(dirname "$t")"
  cp "$res/$t" "$work/whole/$t"
done
check() { # PHASE TABLES... -- RUNS...
  local phase=$1
  shift
  local tables=() runs=()
  while [ "$1" != -- ]; do tables+=("$1"); shift; done
  shift
  runs=("$@")
  for i in 1 2 3; do
    tools/shards.sh --quick run "$phase" "$i" 3 "$work/$phase-$i"
    # Each shard records its wall time per stage (tools/stage_times.py reads it).
    for s in $(tools/shards.sh phases | sed -n "s/^$phase ([a-z]*): //p"); do
      grep -q "^$s	$i/3	[0-9]" "$work/$phase-$i/shard-times.tsv" || {
        echo "ci_shards_check: $work/$phase-$i/shard-times.tsv has no time for $s"
        exit 1
      }
    done
  done
  tools/shards.sh --quick merge "$phase" "$work/$phase-1" "$work/$phase-2" "$work/$phase-3"
  "$py" - "$work/whole" "$res" "${tables[@]}" -- "${runs[@]}" <<'PY'
import csv, json, re, sys
whole, merged = sys.argv[1], sys.argv[2]
sep = sys.argv.index("--")
tables, runs = sys.argv[3:sep], sys.argv[sep + 1:]
timed = re.compile(r"(^|_)(time|seconds|secs)(_|$)|_s$|_ms$|_us$|duration|first_solution")
bad = []
for t in tables:
    rows = [list(csv.reader(open(f"{root}/{t}"))) for root in (whole, merged)]
    if rows[0][0] != rows[1][0]:
        bad.append(f"{t}: the header differs")
        continue
    keep = [i for i, c in enumerate(rows[0][0]) if not timed.search(c)]
    a, b = ([[r[i] for i in keep] for r in x[1:]] for x in rows)
    if a != b:
        diff = next(k for k in range(max(len(a), len(b))) if k >= len(a) or k >= len(b) or a[k] != b[k])
        bad.append(f"{t}: {len(a)} rows whole, {len(b)} merged; first difference at row {diff + 1}")
    else:
        print(f"{t}: {len(a)} rows, identical in the {len(keep)} of {len(rows[0][0])} columns that are not times")
for r in runs:
    info = json.load(open(f"{merged}/{r}"))
    if info["cases_computed"] != 0 or info["cases_resumed"] != info["cases"] or len(info.get("merged_from", [])) != 3:
        bad.append(f"{r}: {info['cases_computed']} computed, {info['cases_resumed']} of {info['cases']} read, merged from {info.get('merged_from')}")
    else:
        print(f"{r}: {info['cases']} cases, all read from the 3 shards")
if bad:
    print("\n".join(bad))
    sys.exit(1)
PY
}
check plan "${plan_tables[@]}" -- "${plan_runs[@]}"
check localize "${localize_tables[@]}" -- "${localize_runs[@]}"
echo "ci_shards_check: plan and localize as 3 shards + merge give the whole quick run's tables"
