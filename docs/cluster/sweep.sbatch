#!/bin/bash
# A K × B_t gain study of trial B as a Slurm job array: each array task
# computes one shard (a contiguous block of rows) of the sweep, and
#   cat shards/shard-*.csv > sweep.csv
# afterwards is the whole sweep, byte for byte (shard 1 holds the header).
# Submit from the directory that should receive shards/:  sbatch sweep.sbatch
# FORCETRACK names the binary when it is not on PATH; SWEEP_DIR the output
# directory (default shards).
#SBATCH --job-name=forcetrack-sweep
#SBATCH --array=1-8
#SBATCH --cpus-per-task=2
#SBATCH --time=00:10:00
#SBATCH --output=%x-%A_%a.log
set -euo pipefail

forcetrack=${FORCETRACK:-forcetrack}
out=${SWEEP_DIR:-shards}
mkdir -p "$out"
# Zero-padded, so that the shell's sorted glob concatenates in shard order.
shard=$(printf '%03d' "$SLURM_ARRAY_TASK_ID")

"$forcetrack" sweep --x k=5:100:64 --y bt=0.5:10:64 \
  --threads "${SLURM_CPUS_PER_TASK:-1}" \
  --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" \
  --output "$out/shard-$shard.csv"
