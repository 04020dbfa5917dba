#!/usr/bin/env bash
# A heavecomp study as a Slurm job array of shards and a merge job that waits for them.
#
#   scripts/slurm/run-sharded.sbatch submit STUDY OUT N     (on the login node, from the repository)
#
# submits this file twice: as an array of N tasks in `shard` mode, task K running
#   heavecomp run STUDY --shard K/N --out OUT/parts
# with K from Slurm's SLURM_ARRAY_TASK_ID, and in `merge` mode with --dependency=afterok on the
# array, running
#   heavecomp merge OUT OUT/parts/part-1-of-N.json … OUT/parts/part-N-of-N.json
# which writes exactly the files `heavecomp run STUDY --out OUT` would. OUT must be on a file
# system every node sees. The binary is $HEAVECOMP (default: `heavecomp` on the PATH; build it with
# `cargo build --release`, it is target/release/heavecomp). Each shard uses the task's CPUs
# (RAYON_NUM_THREADS = SLURM_CPUS_PER_TASK); the results do not depend on the thread count.
# Edit the #SBATCH lines (or pass sbatch options in SBATCH_* variables) for your cluster.
#
#SBATCH --job-name=heavecomp
#SBATCH --cpus-per-task=2
#SBATCH --mem=2G
#SBATCH --time=02:00:00
#SBATCH --output=heavecomp-%A_%a.out
set -euo pipefail

usage() {
    echo "usage: $0 submit STUDY OUT N   (then, run by Slurm: shard STUDY OUT N | merge STUDY OUT N)" >&2
    exit 2
}
[ $# -eq 4 ] || usage
mode=$1 study=$2 out=$3 n=$4
case $n in '' | *[!0-9]* | 0) echo "N must be a whole number ≥ 1, not '$n'" >&2; exit 2 ;; esac
heavecomp=${HEAVECOMP:-heavecomp}

case $mode in
submit)
    mkdir -p "$out/parts"
    array=$(sbatch --parsable --array="1-$n" "$0" shard "$study" "$out" "$n")
    array=${array%%;*} # "jobid;cluster" on federated clusters
    merge=$(sbatch --parsable --dependency="afterok:$array" --job-name=heavecomp-merge "$0" merge "$study" "$out" "$n")
    echo "submitted: shards $array (array 1-$n), merge ${merge%%;*} after them; outputs in $out"
    ;;
shard)
    k=${SLURM_ARRAY_TASK_ID:?shard mode runs inside a Slurm job array (SLURM_ARRAY_TASK_ID)}
    export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-${RAYON_NUM_THREADS:-1}}
    exec "$heavecomp" run "$study" --shard "$k/$n" --out "$out/parts"
    ;;
merge)
    parts=()
    for k in $(seq 1 "$n"); do
        parts+=("$out/parts/part-$k-of-$n.json")
    done
    exec "$heavecomp" merge "$out" "${parts[@]}"
    ;;
*)
    usage
    ;;
esac
