#!/usr/bin/env bash
# Submits a benchmark as a job array of SHARDS tasks (at most PARALLEL at once) and its summary
# as a job that runs once every task has succeeded:
#   SHARDS=100 PARALLEL=50 deploy/slurm/submit.sh benches/suites/barn.ron --seeds 10
set -euo pipefail
here=$(dirname "$0")
shards=${SHARDS:-100}
parallel=${PARALLEL:-50}
mkdir -p logs
array=$(sbatch --parsable --array="0-$((shards - 1))%${parallel}" "$here/bench.sbatch" "$@")
sbatch --dependency="afterok:${array}" "$here/summarize.sbatch"
