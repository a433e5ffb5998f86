#!/bin/sh
# The summary of every pod's lines; refuses missing or overlapping shards.
set -eu
nfnav=${NFNAV:-nfnav}
out=${RESULTS:-/results}
"$nfnav" bench summarize "$out"/shard_*.jsonl | tee "$out/summary.txt"
