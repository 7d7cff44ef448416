#!/bin/bash
# The design database as a Slurm job array: task I of N builds shard I/N (interleaved blocks
# of 8 diameters, so every task gets a similar mix of small and large balloons) into one
# shared directory, which every aerostat reader then takes as one database.
#
#   sbatch --array=1-100 deploy/slurm/build-shards.sbatch
#   AEROSTAT_BUILD_ARGS="--d-step-m 0.001 --length-samples 201" sbatch --array=1-100 …
#
# The array's size is the shard count (SLURM_ARRAY_TASK_COUNT); the task id is 1-based as in
# --array=1-N. AEROSTAT_DB_DIR (default data/shards under the submit directory) must be on a
# file system every node sees. Each shard is written to a temporary file and renamed, so a
# failed or pre-empted task leaves no partial shard: resubmit just that task
# (sbatch --array=I …). Afterwards: aerostat query --db "$AEROSTAT_DB_DIR" …
#SBATCH --job-name=aerostat-db
#SBATCH --cpus-per-task=2
#SBATCH --mem=2G
#SBATCH --time=00:30:00
#SBATCH --output=aerostat-db-%A_%a.out
set -euo pipefail
n=${SLURM_ARRAY_TASK_COUNT:?submit as an array job: sbatch --array=1-N}
i=${SLURM_ARRAY_TASK_ID:?submit as an array job: sbatch --array=1-N}
dir=${AEROSTAT_DB_DIR:-$SLURM_SUBMIT_DIR/data/shards}
mkdir -p "$dir"
# shellcheck disable=SC2086 # the build flags are meant to split into words
srun aerostat build ${AEROSTAT_BUILD_ARGS:-} --shard "$i/$n" \
  --threads "${SLURM_CPUS_PER_TASK:-1}" -o "$dir/shard-$i-of-$n.parquet"
