#!/usr/bin/env bash
# Submits a benchmark as a job array of SHARDS tasks (at most PARALLEL at once) and its summary
# as a job that runs once every task has succeeded:
#   SHARDS=100 PARALLEL=50 deploy/slurm/submit.sh worlds/suites/barn.ron --seeds 10
# The arguments are `nfnav bench`'s (suites and navigator options). The array never has more
# tasks than the benchmark has episodes. Logs go to logs/, records and the summary to results/
# (RESULTS) of the directory it is called from, where the jobs run.
# WAIT=1 waits for the summary job, polling its state, and exits 0 only if it completed; when a
# shard failed it says which, with the end of its log (WAIT_TIMEOUT seconds at most, 0: no bound).
# CPUS_PER_TASK overrides bench.sbatch's cores per task; NFNAV names the binary.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
nfnav=${NFNAV:-nfnav}
shards=${SHARDS:-100}
parallel=${PARALLEL:-50}
results=${RESULTS:-results}
[ "$shards" -ge 1 ] 2>/dev/null || { echo "submit: SHARDS must be a whole number >= 1" >&2; exit 2; }

# Checks the suites before anything is queued, and caps the array at the episode count.
plan=$("$nfnav" bench "$@" --dry-run)
episodes=${plan%% *}
if [ "$shards" -gt "$episodes" ]; then
  echo "submit: $episodes episodes: $episodes shards instead of $shards"
  shards=$episodes
fi
# Another run's shard files would be merged into this one's summary.
if [ "${RESUME:-0}" != 1 ] && compgen -G "$results/shard_*.jsonl" >/dev/null; then
  echo "submit: $results/ holds shard files of an earlier run: move them, or RESUME=1 to continue it" >&2
  exit 2
fi
mkdir -p logs "$results"
cpus=()
[ -z "${CPUS_PER_TASK:-}" ] || cpus=(--cpus-per-task="$CPUS_PER_TASK")
export NFNAV=$nfnav RESULTS=$results
array=$(sbatch --parsable --array="0-$((shards - 1))%${parallel}" ${cpus[@]+"${cpus[@]}"} \
  --output='logs/%x_%A_%a.out' "$here/bench.sbatch" "$@")
array=${array%%;*}
summary=$(sbatch --parsable --dependency="afterok:${array}" --output='logs/%x_%j.out' "$here/summarize.sbatch")
summary=${summary%%;*}
echo "submit: array job $array ($shards shards), summary job $summary (runs after every shard succeeded)"
[ "${WAIT:-0}" = 1 ] || exit 0

field() { sed -n "s/.*[[:space:]]$1=\([^[:space:]]*\).*/\1/p"; }
# Each shard that failed: its index, state and exit code, and its log's last lines.
report_shards() {
  scontrol show job "$array" -o 2>/dev/null | while read -r task; do
    local id state code
    id=$(field ArrayTaskId <<<" $task")
    state=$(field JobState <<<" $task")
    code=$(field ExitCode <<<" $task")
    case $state in
      FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY | PREEMPTED | DEADLINE | BOOT_FAIL | \
        SPECIAL_EXIT | REVOKED | REQUEUE_HOLD)
        echo "submit: shard $id/$shards $state (exit code $code); its log, logs/nfnav-bench_${array}_$id.out:"
        tail -n 5 "logs/nfnav-bench_${array}_$id.out" 2>/dev/null | sed 's/^/  /' || echo "  (no log)"
        ;;
    esac
  done
}
started=$SECONDS
while :; do
  line=$(scontrol show job "$summary" -o 2>/dev/null || true)
  state=$(field JobState <<<" $line")
  reason=$(field Reason <<<" $line")
  case $state in
    COMPLETED)
      echo "submit: summary job $summary COMPLETED: $results/summary.txt"
      exit 0
      ;;
    FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY | PREEMPTED | DEADLINE | BOOT_FAIL | \
      SPECIAL_EXIT | REVOKED | REQUEUE_HOLD)
      echo "submit: summary job $summary $state"
      report_shards
      exit 1
      ;;
    PENDING)
      # A cluster without DependencyParameters=kill_invalid_depend keeps it pending for ever.
      if [ "$reason" = DependencyNeverSatisfied ]; then
        scancel "$summary"
        echo "submit: summary job $summary can never run (a shard failed): cancelled"
        report_shards
        exit 1
      fi
      ;;
    "")
      # A controller too busy to answer once is not a lost job; five seconds of silence is.
      unknown=$((${unknown:-0} + 1))
      if [ "$unknown" -ge 5 ]; then
        echo "submit: summary job $summary is unknown to the controller (purged, or the cluster is down)" >&2
        exit 1
      fi
      ;;
  esac
  [ -z "$state" ] || unknown=0
  if [ "${WAIT_TIMEOUT:-0}" -gt 0 ] && [ $((SECONDS - started)) -ge "$WAIT_TIMEOUT" ]; then
    echo "submit: summary job $summary still $state after ${WAIT_TIMEOUT} s; left queued" >&2
    exit 3
  fi
  sleep 1
done
