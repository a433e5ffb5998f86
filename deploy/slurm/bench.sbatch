#!/usr/bin/env bash
# One shard of a benchmark per Slurm array task. Submit with deploy/slurm/submit.sh, or:
#   sbatch --array=0-99%50 deploy/slurm/bench.sbatch worlds/suites/barn.ron
# Each task runs every N-th episode from its index (N = the array's task count) and writes
# results/shard_<index>.jsonl; deploy/slurm/summarize.sbatch merges them. A task with no
# episodes (more tasks than episodes) writes nothing and succeeds. A preempted or failed task
# that Slurm requeues (--requeue; SLURM_RESTART_COUNT > 0) resumes its file instead of
# starting over (`nfnav bench --resume`); RESUME=1 does the same for a task submitted anew.
#SBATCH --job-name=nfnav-bench
#SBATCH --cpus-per-task=2
#SBATCH --time=02:00:00
#SBATCH --requeue
#SBATCH --open-mode=append
# In the directory it was submitted from, which exists (submit.sh sends logs to logs/).
#SBATCH --output=nfnav-bench_%A_%a.out
set -euo pipefail
: "${SLURM_ARRAY_TASK_ID:?run as a job array (sbatch --array=0-N)}"
: "${SLURM_ARRAY_TASK_COUNT:?run as a job array (sbatch --array=0-N)}"
nfnav=${NFNAV:-nfnav}
out=${RESULTS:-results}
mkdir -p "$out"
# Arguments: the suites and any navigator options of `nfnav bench` (default: the BARN suite).
[ "$#" -gt 0 ] || set -- worlds/suites/barn.ron
resume=()
if [ "${SLURM_RESTART_COUNT:-0}" -gt 0 ] || [ "${RESUME:-0}" = 1 ]; then
  resume=(--resume)
fi
exec "$nfnav" bench "$@" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" \
  --out "$out/shard_${SLURM_ARRAY_TASK_ID}.jsonl" ${resume[@]+"${resume[@]}"}
