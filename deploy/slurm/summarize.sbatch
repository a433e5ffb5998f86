#!/usr/bin/env bash
# The summary of every shard's lines; refuses missing or overlapping shards (and says which
# shards are missing). Submitted by deploy/slurm/submit.sh to run after the array.
#SBATCH --job-name=nfnav-summary
#SBATCH --time=00:10:00
#SBATCH --output=nfnav-summary_%j.out
set -euo pipefail
nfnav=${NFNAV:-nfnav}
out=${RESULTS:-results}
shopt -s nullglob
files=("$out"/shard_*.jsonl)
[ "${#files[@]}" -gt 0 ] || { echo "summarize: no shard files in $out/" >&2; exit 1; }
"$nfnav" bench summarize "${files[@]}" | tee "$out/summary.txt"
