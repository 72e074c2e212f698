#!/usr/bin/env bash
# `just reproduce` as phases, each run whole or as N shards and one merge: the steps that the
# GitHub workflow (.github/workflows/reproduce.yml) and the Slurm scripts (tools/slurm/) run, and
# what a user runs by hand to spread the pipeline over sittings of one machine.
#
#   tools/shards.sh [--quick] phases                 the phases in order, with their stages
#   tools/shards.sh [--quick] whole PHASE            the phase's stages in one run (`reproduce --only`)
#   tools/shards.sh [--quick] outputs                what the next phase reads (results, figures, the
#                                                    COLMAP model), as paths to archive between machines
#   tools/shards.sh [--quick] run PHASE I N DIR      shard I of N of a shardable phase's cases; DIR
#                                                    (its own output root) then holds DIR/state/<stage>/:
#                                                    the checksummed per-case markers, with the commit
#                                                    and revision that computed them, and DIR/shard-times.tsv:
#                                                    each stage's wall time, machine and COLMAP model
#                                                    (upload or commit both)
#   tools/shards.sh [--quick] merge PHASE DIR...     the stages' tables and figures from the shards'
#                                                    markers (each stage's `--merge`): refused, with
#                                                    nothing written, unless every case is in exactly one
#                                                    DIR, at its current key and revision, computed by
#                                                    today's code; the markers are then copied into the
#                                                    output root's state, so a later `reproduce` resumes
#
# The phases run in order: each reads what the ones before it wrote (results/, and the COLMAP
# model under out/cache/warehouse-map/, named by results/warehouse/model.json). `simulate` and
# `map` hold the timed stages (timing, scaling, precision) and run whole on one machine; `plan`
# (rrt, trajopt), `localize` (plan_eval) and `analyse` (planning_analysis, predictive) shard.
# RRT* plans to a time budget: run its shards on machines of one kind, one shard per machine.
# With --quick everything goes under out/quick/ (the CI-sized pipeline), as `reproduce --quick`.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
bin="${CARGO_TARGET_DIR:-$repo/target}/release"

quick=()
root=out  # the output root's state and cache; results/ and figures/ are the repository's
if [ "${1:-}" = "--quick" ]; then
  quick=(--quick)
  root=out/quick
  shift
fi
results_root() { if [ ${#quick[@]} -gt 0 ]; then echo "$repo/out/quick/results"; else echo "$repo/results"; fi; }

# The phases and their stages, in the order of `reproduce` (experiments/src/pipeline/stages.rs).
phases=(simulate map plan localize analyse page)
stages_of() {
  case "$1" in
    simulate) echo "gp_fit accuracy timing scaling optimal_views smoothness visibility_models incremental" ;;
    map) echo "map_warehouse precision" ;;
    plan) echo "rrt trajopt" ;;
    localize) echo "plan_eval" ;;
    analyse) echo "planning_analysis predictive" ;;
    page) echo "results_page" ;;
    *) echo "tools/shards.sh: no phase '$1' (phases: ${phases[*]})" >&2; return 2 ;;
  esac
}
shardable() { case "$1" in plan | localize | analyse) return 0 ;; *) return 1 ;; esac; }
# A stage's binary and the arguments `reproduce` gives it besides the config (its default).
binary_of() { if [ "$1" = incremental ]; then echo incremental_replay; else echo "$1"; fi; }
workers_of() { case "$1" in plan_eval | predictive) echo 2 ;; *) echo 1 ;; esac; }

# The folders under the results root that a phase's cases write while they run (not only
# rows: the planners' run folders, with paths, poses and trees, which plan_eval and the figures read).
run_folders_of() { case "$1" in plan) echo "planning/rrt planning/trajopt" ;; *) echo "" ;; esac; }

# Makes DST a results root that links every file and folder of this pipeline's results root,
# except the folders named (paths relative to the root, at most two deep), which are made empty
# and real, so that a shard writes its run folders there and reads the rest.
link_results() {
  local dst=$1 src e c top
  shift
  src=$(results_root)
  mkdir -p "$dst"
  for e in "$src"/*; do
    [ -e "$e" ] || continue
    top=$(basename "$e")
    if printf '%s\n' "$@" | grep -q "^$top/"; then
      mkdir -p "$dst/$top"
      for c in "$e"/*; do
        [ -e "$c" ] || continue
        printf '%s\n' "$@" | grep -qx "$top/$(basename "$c")" || ln -sfn "$c" "$dst/$top/$(basename "$c")"
      done
    else
      ln -sfn "$e" "$dst/$top"
    fi
  done
  for f in "$@"; do mkdir -p "$dst/$f"; done
}

# A shard's wall times (DIR/shard-times.tsv, committed with its state).
times=shard-times.tsv
# The machine, told apart by its clock (hosts of one kind differ).
host_line() {
  local model mhz
  model=$(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | sed 's/.*: //' || true)
  mhz=$(grep -m1 'cpu MHz' /proc/cpuinfo 2>/dev/null | sed 's/.*: //' || true)
  echo "${model:-unknown} ${mhz:+at ${mhz%.*} MHz}, $(nproc) CPUs"
}
# The first 12 hex digits of the sha256 of each condition's COLMAP model points (or '-').
model_fingerprint() {
  local f out=()
  for f in "$root"/cache/warehouse-map/*/sparse/points3D.bin; do
    [ -e "$f" ] || continue
    out+=("$(basename "$(dirname "$(dirname "$f")")")=$(sha256sum "$f" | cut -c1-12)")
  done
  if [ ${#out[@]} -eq 0 ]; then echo -; else (IFS=' '; echo "${out[*]}"); fi
}

need_phase() { stages_of "$1" >/dev/null; }
need_shardable() {
  need_phase "$1"
  shardable "$1" || {
    echo "tools/shards.sh: phase '$1' runs whole (its stages are timed or cannot split): use 'whole $1'" >&2
    exit 2
  }
}

cmd="${1:-}"
[ $# -gt 0 ] && shift
case "$cmd" in
  phases)
    for p in "${phases[@]}"; do
      if shardable "$p"; then how=shards; else how=whole; fi
      echo "$p ($how): $(stages_of "$p")"
    done
    ;;
  outputs)
    if [ ${#quick[@]} -gt 0 ]; then echo "out/quick"; else echo "results figures out/cache/warehouse-map"; fi
    ;;
  whole)
    [ $# -eq 1 ] || { echo "usage: tools/shards.sh [--quick] whole PHASE" >&2; exit 2; }
    need_phase "$1"
    only=$(stages_of "$1" | tr ' ' ',')
    "$bin/reproduce" "${quick[@]}" --only "$only" --state "$root/reproduce"
    ;;
  run)
    [ $# -eq 4 ] || { echo "usage: tools/shards.sh [--quick] run PHASE I N DIR" >&2; exit 2; }
    phase=$1 i=$2 n=$3 dir=$4
    need_shardable "$phase"
    [ ! -e "$dir/results" ] || { echo "tools/shards.sh: $dir/results exists (a shard left by a killed run?): remove it" >&2; exit 2; }
    # The shard's own root reads the pipeline's inputs (the results of the phases before) and
    # shares the caches (fields, registrations) through links; its markers, and the run folders
    # its cases write, are its own.
    mkdir -p "$dir/state" "$dir/figures" "$root/cache"
    read -ra folders <<< "$(run_folders_of "$phase")"
    link_results "$dir/results" "${folders[@]}"
    ln -sfn "$repo/$root/cache" "$dir/cache"
    host=$(host_line)
    commit=$(git rev-parse --short HEAD)
    # The shard's wall time per stage, with its machine and the COLMAP model it read (the model
    # is rebuilt per sitting and is not committed): what tools/stage_times.py reads. A stage
    # stopped by a failure or by TERM / INT (the end of a sitting) records its time too and
    # leaves its finished cases' markers: run the same command again (any sitting, the same
    # code) and it resumes them, its time then the sum of its parts.
    record() { # STAGE STATUS
      [ -e "$dir/$times" ] || printf 'stage\tshard\tseconds\tstarted_utc\tcommit\thost\tmodel\tstatus\n' > "$dir/$times"
      printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$1" "$i/$n" "$(( $(date +%s) - start ))" \
        "$(date -u -d "@$start" +%Y-%m-%dT%H:%M:%SZ)" "$commit" "$host" "$(model_fingerprint)" "$2" >> "$dir/$times"
    }
    # Only the shard's own files travel: the links are this machine's.
    tidy() {
      find "$dir" -type l -delete
      find "$dir" -depth -type d -empty -delete
      mkdir -p "$dir/state"
    }
    for s in $(stages_of "$phase"); do
      start=$(date +%s)
      rc=0
      trap 'record "$s" "stopped (signal)"; tidy; exit 143' TERM INT
      "$bin/$(binary_of "$s")" "${quick[@]}" --shard "$i/$n" --workers "$(workers_of "$s")" --out "$dir" || rc=$?
      trap - TERM INT
      if [ "$rc" -ne 0 ]; then
        record "$s" "stopped (exit $rc)"
        tidy
        exit "$rc"
      fi
      record "$s" "done"
      echo "shard $i/$n of $s: $(( $(date +%s) - start )) s"
    done
    tidy
    ;;
  merge)
    [ $# -ge 2 ] || { echo "usage: tools/shards.sh [--quick] merge PHASE DIR..." >&2; exit 2; }
    phase=$1
    shift
    need_shardable "$phase"
    for d in "$@"; do [ -d "$d/state" ] || { echo "tools/shards.sh: $d holds no shard (no $d/state)" >&2; exit 2; }; done
    # The run folders the shards' cases wrote, into the results (the figures read them).
    for f in $(run_folders_of "$phase"); do
      for d in "$@"; do
        if [ -d "$d/results/$f" ]; then mkdir -p "$(results_root)/$f" && cp -R "$d/results/$f/." "$(results_root)/$f/"; fi
      done
    done
    for s in $(stages_of "$phase"); do
      args=()
      for d in "$@"; do args+=(--merge "$d"); done
      "$bin/$(binary_of "$s")" "${quick[@]}" "${args[@]}"
      # The markers into the output root's state, so that a later `reproduce` resumes them.
      mkdir -p "$root/state/$s"
      for d in "$@"; do
        if [ -d "$d/state/$s" ]; then cp -R "$d/state/$s/." "$root/state/$s/"; fi
      done
    done
    ;;
  *)
    sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'
    [ -z "$cmd" ] || [ "$cmd" = help ] || exit 2
    ;;
esac
