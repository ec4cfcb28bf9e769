#!/usr/bin/env bash
# One task of a cranesim job array: task K of N runs the K-th shard of the
# scenario (`cranesim run --shard auto` reads SLURM_ARRAY_TASK_ID, _MIN,
# _COUNT and _STEP) and writes OUTDIR/results.shard-K-of-N.parquet.
# A re-queued task resumes its own parts. Submit with submit.sh, or:
#   sbatch --array=0-7 cranesim-array.sbatch SCENARIO OUTDIR [run options]
#SBATCH --job-name=cranesim
#SBATCH --cpus-per-task=2
#SBATCH --time=02:00:00
#SBATCH --requeue
# Append, so a re-queued task's log keeps the attempt it resumes.
#SBATCH --open-mode=append
#SBATCH --output=cranesim-%A_%a.log
set -euo pipefail
scenario=${1:?usage: cranesim-array.sbatch SCENARIO OUTDIR [run options]}
outdir=${2:?usage: cranesim-array.sbatch SCENARIO OUTDIR [run options]}
shift 2
mkdir -p "$outdir"
exec "${CRANESIM:-cranesim}" run "$scenario" --shard auto --jobs "${SLURM_CPUS_PER_TASK:-1}" \
    --out "$outdir/results.parquet" --quiet "$@"
