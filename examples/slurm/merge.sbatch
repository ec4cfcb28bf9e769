#!/usr/bin/env bash
# The merge step after a cranesim job array: joins OUTDIR's shard files into
# OUTDIR/results.parquet (`cranesim merge` checks they are the complete,
# disjoint shards of one run). submit.sh runs it with
# --dependency=afterok:<array job>, so it starts only when every task succeeded.
#SBATCH --job-name=cranesim-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
#SBATCH --output=cranesim-merge-%j.log
set -euo pipefail
outdir=${1:?usage: merge.sbatch OUTDIR}
shopt -s nullglob
shards=("$outdir"/results.shard-*-of-*.parquet)
if [ ${#shards[@]} -eq 0 ]; then
    echo "merge.sbatch: no shard files in $outdir" >&2
    exit 1
fi
exec "${CRANESIM:-cranesim}" merge "$outdir/results.parquet" "${shards[@]}" --force
