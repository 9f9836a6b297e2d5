#!/bin/sh
# Submits a campaign to Slurm in N shards and a merge that waits for all of them:
#
#   host-sim/campaigns/slurm/submit.sh <campaign.toml> <output dir> <N> [sbatch options...]
#
# Prints the merge job's id (wait on it, e.g. `squeue -j <id>`). The merged table, summary
# and plots are in <output dir>/merged. HOST_SIM and LOG pass through to sweep.sbatch.
set -eu
campaign=$(realpath "${1:?campaign file}")
out=$(mkdir -p "${2:?output directory}" && cd "$2" && pwd)
shards=${3:?number of shards}
shift 3
here=$(dirname "$(realpath "$0")")
export CAMPAIGN="$campaign" OUT="$out" SHARDS="$shards"
array=$(sbatch --parsable --array=0-$((shards - 1)) --chdir="$out" --export=ALL "$@" "$here/sweep.sbatch")
array=${array%%;*}
sbatch --parsable --dependency=afterok:"$array" --chdir="$out" --export=ALL "$@" "$here/sweep.sbatch"
