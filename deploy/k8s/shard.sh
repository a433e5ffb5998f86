#!/bin/sh
# The command of one pod of the Indexed Job: its shard of the benchmark, written to the shared
# results volume. SHARDS must equal the Job's `completions`.
set -eu
: "${JOB_COMPLETION_INDEX:?run in an Indexed Job}"
: "${SHARDS:?set SHARDS to the completions of the Job}"
nfnav=${NFNAV:-nfnav}
out=${RESULTS:-/results}
mkdir -p "$out"
[ "$#" -gt 0 ] || set -- worlds/suites/barn.ron
file="$out/shard_${JOB_COMPLETION_INDEX}.jsonl"
# A pod retried for its index (backoffLimitPerIndex) finds its predecessor's file and
# continues it; RESUME=0 starts every pod afresh.
if [ -f "$file" ] && [ "${RESUME:-1}" = 1 ]; then
  set -- "$@" --resume
fi
exec "$nfnav" bench "$@" \
  --jobs "${JOBS:-1}" \
  --shard "${JOB_COMPLETION_INDEX}/${SHARDS}" \
  --out "$file"
