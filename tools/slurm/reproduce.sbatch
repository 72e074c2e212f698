#!/usr/bin/env bash
# One step of the pipeline as a Slurm job (tools/slurm/submit.sh submits them all, in order):
#
#   sbatch tools/slurm/reproduce.sbatch whole PHASE                 a phase that runs whole
#   sbatch --array=1-N tools/slurm/reproduce.sbatch run PHASE N     shard $SLURM_ARRAY_TASK_ID of N
#   sbatch tools/slurm/reproduce.sbatch merge PHASE N               the N shards' merge
#
# The steps are those of tools/shards.sh, on the shared file system of the repository's clone:
# shard i of PHASE writes out/shards/PHASE/shard-i/ (its markers and run folders), the merge
# reads every out/shards/PHASE/shard-*/. FIF_QUICK=1 runs the CI-sized pipeline. Each job needs
# the binaries built (submit.sh builds them) and the venv of tools/setup-venv.sh.
#SBATCH --job-name=fif-reproduce
#SBATCH --cpus-per-task=2
#SBATCH --mem=16G
#SBATCH --time=06:00:00
#SBATCH --output=out/slurm/%x-%A_%a.log
set -euo pipefail
# Slurm runs a copy of this script from its spool: the clone is the folder sbatch was called in.
cd "${SLURM_SUBMIT_DIR:-$(dirname "$0")/../..}"
quick=()
[ "${FIF_QUICK:-0}" = 1 ] && quick=(--quick)
step=${1:?step: whole, run or merge}
phase=${2:?phase (tools/shards.sh phases)}
shards="out/shards/$phase"
case "$step" in
  whole) tools/shards.sh "${quick[@]}" whole "$phase" ;;
  run)
    n=${3:?the number of shards}
    i=${SLURM_ARRAY_TASK_ID:?run is an array job: sbatch --array=1-N}
    rm -rf "$shards/shard-$i"
    tools/shards.sh "${quick[@]}" run "$phase" "$i" "$n" "$shards/shard-$i"
    ;;
  merge)
    n=${3:?the number of shards}
    dirs=()
    for i in $(seq 1 "$n"); do dirs+=("$shards/shard-$i"); done
    tools/shards.sh "${quick[@]}" merge "$phase" "${dirs[@]}"
    ;;
  *) echo "reproduce.sbatch: no step '$step' (whole, run, merge)" >&2; exit 2 ;;
esac
