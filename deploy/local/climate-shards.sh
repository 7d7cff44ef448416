#!/usr/bin/env bash
# A design's climate over a large set of profiles as N shards in parallel on this machine,
# then merged: the local equivalent of the Slurm array (deploy/slurm/climate-shards.sbatch)
# and the Kubernetes Indexed Job (deploy/kubernetes/climate-shards.yaml). Each shard reads
# the whole source and evaluates its blocks of profiles; the parts are Parquet files that
# `aerostat climate --merge DIR` (or any Parquet reader) combines.
#
#   deploy/local/climate-shards.sh N DIR [aerostat climate flags…]
#   e.g. deploy/local/climate-shards.sh 4 data/climate --profiles USM00072357-data.txt \
#          --d-m 8 --l-m 3000 --min-altitude-m 2000
#
# AEROSTAT (default: target/release/aerostat, else `aerostat` on PATH) is the binary; each
# process uses AEROSTAT_THREADS threads (default 1). Prints the merged summary.
set -euo pipefail
n=${1:?usage: climate-shards.sh N DIR [climate flags…]}
dir=${2:?usage: climate-shards.sh N DIR [climate flags…]}
shift 2
bin=${AEROSTAT:-}
if [ -z "$bin" ]; then
  if [ -x target/release/aerostat ]; then bin=target/release/aerostat; else bin=aerostat; fi
fi
mkdir -p "$dir"
pids=()
for i in $(seq 1 "$n"); do
  RAYON_NUM_THREADS=${AEROSTAT_THREADS:-1} "$bin" climate "$@" --shard "$i/$n" \
    -o "$dir/part-$i-of-$n.parquet" > /dev/null &
  pids+=($!)
done
status=0
for p in "${pids[@]}"; do wait "$p" || status=1; done
[ $status -eq 0 ] || exit $status
"$bin" climate --merge "$dir"
