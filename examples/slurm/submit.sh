#!/usr/bin/env bash
# Submits a scenario as a Slurm job array of N shards and the merge as a
# dependent job (afterok: only when every shard succeeded).
#   examples/slurm/submit.sh SCENARIO N OUTDIR [run options]
# e.g. examples/slurm/submit.sh knuckle-sea-states 16 /scratch/seas --cycles 10000
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
scenario=${1:?usage: submit.sh SCENARIO N OUTDIR [run options]}
n=${2:?usage: submit.sh SCENARIO N OUTDIR [run options]}
outdir=${3:?usage: submit.sh SCENARIO N OUTDIR [run options]}
shift 3
case $n in
    ''|*[!0-9]*|0) echo "submit.sh: N = '$n' must be a positive integer" >&2; exit 2 ;;
esac
array=$(sbatch --parsable --array=0-$((n - 1)) "$here/cranesim-array.sbatch" "$scenario" "$outdir" "$@")
array=${array%%;*}
merge=$(sbatch --parsable --dependency=afterok:"$array" "$here/merge.sbatch" "$outdir")
merge=${merge%%;*}
echo "array job $array ($n shards), merge job $merge -> $outdir/results.parquet"
