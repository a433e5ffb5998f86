#!/usr/bin/env bash
# The summary of every shard's lines; refuses missing or overlapping shards.
#SBATCH --job-name=nfnav-summary
#SBATCH --time=00:10:00
#SBATCH --output=logs/%j-summary.out
set -euo pipefail
nfnav=${NFNAV:-nfnav}
out=${RESULTS:-results}
"$nfnav" bench summarize "$out"/shard_*.jsonl | tee "$out/summary.txt"
