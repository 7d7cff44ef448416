#!/usr/bin/env bash
# Build the design database as N shards in parallel on this machine, into one directory: the
# local equivalent of the Slurm array (deploy/slurm) and the Kubernetes Indexed Job
# (deploy/kubernetes). Any reader takes the directory as one database.
#
#   deploy/local/build-shards.sh N DIR [aerostat build flags…]
#   e.g. deploy/local/build-shards.sh 4 data/shards --d-step-m 0.005 --length-samples 201
#
# AEROSTAT (default: target/release/aerostat, else `aerostat` on PATH) is the binary;
# each shard process gets --threads AEROSTAT_THREADS (default 1).
set -euo pipefail
n=${1:?usage: build-shards.sh N DIR [build flags…]}
dir=${2:?usage: build-shards.sh N DIR [build flags…]}
shift 2
bin=${AEROSTAT:-}
if [ -z "$bin" ]; then
  if [ -x target/release/aerostat ]; then bin=target/release/aerostat; else bin=aerostat; fi
fi
mkdir -p "$dir"
pids=()
for i in $(seq 1 "$n"); do
  "$bin" build "$@" --shard "$i/$n" --threads "${AEROSTAT_THREADS:-1}" \
    -o "$dir/shard-$i-of-$n.parquet" &
  pids+=($!)
done
status=0
for p in "${pids[@]}"; do wait "$p" || status=1; done
exit $status
