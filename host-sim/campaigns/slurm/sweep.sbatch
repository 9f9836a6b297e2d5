#!/bin/sh
# A host-sim campaign on a Slurm cluster: one array task per shard, then one merge job.
# Submit both with submit.sh (or by hand, as it does):
#
#   sbatch --array=0-$((N-1)) --export=ALL,CAMPAIGN=c.toml,OUT=dir,SHARDS=N sweep.sbatch
#   sbatch --dependency=afterok:<array job id> --export=ALL,CAMPAIGN=c.toml,OUT=dir,SHARDS=N sweep.sbatch
#
# An array task (SLURM_ARRAY_TASK_ID set) runs shard $SLURM_ARRAY_TASK_ID of $SHARDS into
# $OUT/shard-<i>, on the CPUs Slurm gave it; the job without a task id merges
# $OUT/shard-0 .. $OUT/shard-<N-1> into $OUT/merged (the table one process would have
# written, byte for byte). HOST_SIM names the binary (default: host-sim on PATH), LOG the
# per-run files (none | summary | full; default summary).
#SBATCH --job-name=host-sim-sweep
#SBATCH --cpus-per-task=1
#SBATCH --output=host-sim-sweep-%A_%a.out
set -eu
: "${CAMPAIGN:?CAMPAIGN=<campaign file>}" "${OUT:?OUT=<output directory>}" "${SHARDS:?SHARDS=<N>}"
HOST_SIM=${HOST_SIM:-host-sim}
if [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
    exec "$HOST_SIM" sweep "$CAMPAIGN" --shard "$SLURM_ARRAY_TASK_ID/$SHARDS" \
        --out "$OUT/shard-$SLURM_ARRAY_TASK_ID" --log "${LOG:-summary}" \
        --jobs "${SLURM_CPUS_PER_TASK:-1}" --no-plots --quiet
fi
i=0
set --
while [ "$i" -lt "$SHARDS" ]; do
    set -- "$@" "$OUT/shard-$i"
    i=$((i + 1))
done
exec "$HOST_SIM" sweep merge --out "$OUT/merged" "$@"
