#!/bin/bash
# A design's climate as a Slurm job array: task I of N evaluates shard I/N of the profiles
# (blocks of 8 in the source's order, round robin) into one shared directory; afterwards
# `aerostat climate --merge "$AEROSTAT_CLIMATE_DIR"` gives the rows in order and the summary
# of them all (or read the parts with any Parquet reader).
#
#   AEROSTAT_CLIMATE_ARGS="--profiles /shared/era5-long.parquet --d-m 8 --l-m 3000 \
#     --min-altitude-m 2000 --max-stress-pa 90e6" sbatch --array=1-100 deploy/slurm/climate-shards.sbatch
#
# The array's size is the shard count (SLURM_ARRAY_TASK_COUNT); the task id is 1-based.
# AEROSTAT_CLIMATE_DIR (default data/climate under the submit directory) and the profiles
# must be on a file system every node sees. A part is written to a temporary file and
# renamed: a failed task leaves no partial part; resubmit just that task.
#SBATCH --job-name=aerostat-climate
#SBATCH --cpus-per-task=2
#SBATCH --mem=1G
#SBATCH --time=00:30:00
#SBATCH --output=aerostat-climate-%A_%a.out
set -euo pipefail
n=${SLURM_ARRAY_TASK_COUNT:?submit as an array job: sbatch --array=1-N}
i=${SLURM_ARRAY_TASK_ID:?submit as an array job: sbatch --array=1-N}
dir=${AEROSTAT_CLIMATE_DIR:-$SLURM_SUBMIT_DIR/data/climate}
mkdir -p "$dir"
export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
# shellcheck disable=SC2086 # the climate flags are meant to split into words
srun aerostat climate ${AEROSTAT_CLIMATE_ARGS:?set AEROSTAT_CLIMATE_ARGS (--profiles, --d-m, --l-m, requirements)} \
  --shard "$i/$n" -o "$dir/part-$i-of-$n.parquet"
