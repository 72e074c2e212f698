#!/usr/bin/env bash
# Submits the whole pipeline to Slurm, each phase after the one before (--dependency=afterok):
# the whole phases as one job, the shardable ones as an array of N shards and a merge.
#
#   bash tools/slurm/submit.sh [N]      N shards per shardable phase (default 4)
#   FIF_QUICK=1 bash tools/slurm/submit.sh 3     the CI-sized pipeline
#   FIF_SLURM_DRY=1 bash tools/slurm/submit.sh   print the sbatch calls, submit nothing
#
# Builds the binaries and the venv here first (on the login node), so the jobs only run them.
set -euo pipefail
cd "$(dirname "$0")/../.."
n=${1:-4}
case "$n" in '' | *[!0-9]* | 0) echo "submit.sh: N must be a positive number, not '$n'" >&2; exit 2 ;; esac
dry=${FIF_SLURM_DRY:-0}
if [ "$dry" != 1 ]; then
  bash tools/setup-venv.sh
  cargo build --release --locked --workspace --bins
fi
mkdir -p out/slurm
job=0
# Submits one job; its id in $id (a counter in a dry run).
submit() {
  if [ "$dry" = 1 ]; then
    job=$((job + 1))
    id=$job
    echo "[$id] sbatch $*"
  else
    id=$(sbatch --parsable --export=ALL "$@" | cut -d';' -f1)
  fi
}
after=()
while read -r phase how _; do
  case "$how" in
    "(shards):")
      submit "${after[@]}" --array="1-$n" tools/slurm/reproduce.sbatch run "$phase" "$n"
      submit --dependency="afterok:$id" tools/slurm/reproduce.sbatch merge "$phase" "$n"
      ;;
    *) submit "${after[@]}" tools/slurm/reproduce.sbatch whole "$phase" ;;
  esac
  after=(--dependency="afterok:$id")
done < <(tools/shards.sh phases)
echo "submitted; the last job is $id (squeue -u \"\$USER\"; logs in out/slurm/)"
