#!/usr/bin/env bash
# The RRT* budget study (issue 24; the analysis plan's [budget]): the paper-like *bottom* setting,
# No Info / PC-det / GP-det, 5 seeds, both landmark sets, planned at 15, 60 and 180 s
# (experiments/config/budget/rrt_<s>s.toml: the main rrt.toml cut to that setting and those maps,
# with the budget changed). Each budget runs under its own output root (out/budget/b<s>/, with the
# committed landmark sets copied in and one field cache shared), one budget after the other, two
# plans at a time; its tables are then copied to results/planning/budget/<s>s/ and the results
# page shows them. Wall time on the 2-core machine: about 4 + 15 + 45 min. Run it on an otherwise
# idle machine: the budget is time, so load changes what a plan reaches.
#
#     bash tools/budget_study.sh [15 60 180]
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -gt 0 ]; then budgets=("$@"); else budgets=(15 60 180); fi
cargo build --release --locked -p fif-experiments --bin rrt --bin results_page
mkdir -p out/budget/cache
for b in "${budgets[@]}"; do
  root="out/budget/b$b"
  mkdir -p "$root/results/warehouse/paper-like"
  cp results/warehouse/paper-like/r2-a20.csv results/warehouse/paper-like/r1-a30.csv \
    "$root/results/warehouse/paper-like/"
  ln -sfn ../cache "$root/cache"
  start=$(date +%s)
  target/release/rrt --config "experiments/config/budget/rrt_${b}s.toml" --out "$root"
  echo "budget $b s: $(( $(date +%s) - start )) s"
  dest="results/planning/budget/${b}s"
  mkdir -p "$dest"
  for f in summary.csv summary.parquet variants.csv run.json cases.csv cases.parquet case_rows.parquet; do
    [ -f "$root/results/planning/rrt/$f" ] && cp "$root/results/planning/rrt/$f" "$dest/"
  done
done
target/release/results_page
