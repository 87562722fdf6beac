#!/usr/bin/env bash
# `mpirun -n 2 ep train` gives the same run as the threaded `ep train` with the same seed:
# the best design file is byte-identical and the logs agree in every non-timing field.
set -euo pipefail
ep=${1:?usage: mpi_train_test.sh EP_PROGRAM}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run=(--episode.control_steps 150 --iterations 6 --train.episodes_per_candidate 2 --seed 11)

"$ep" train --out "$work/threads" --threads 2 "${run[@]}" > "$work/threads.txt"
# Root is refused by Open MPI unless allowed; CI runs as root.
OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 \
  mpirun --oversubscribe -n 2 "$ep" train --out "$work/mpi" --threads 1 "${run[@]}" > "$work/mpi.txt"

grep -q "2 processes x 1 threads" "$work/mpi.txt" || { echo "mpirun did not give 2 processes:"; cat "$work/mpi.txt"; exit 1; }
cmp "$work/threads/best_design.json" "$work/mpi/best_design.json"
strip='del(.wall_s, .optimizer_s, .evaluation_s, .validation_s)'
if command -v jq > /dev/null; then
  diff <(jq -c "$strip" "$work/threads/log.jsonl") <(jq -c "$strip" "$work/mpi/log.jsonl")
else
  diff <(sed -E 's/"(wall_s|optimizer_s|evaluation_s|validation_s)":[^,}]*,?//g' "$work/threads/log.jsonl") \
       <(sed -E 's/"(wall_s|optimizer_s|evaluation_s|validation_s)":[^,}]*,?//g' "$work/mpi/log.jsonl")
fi
echo "mpirun -n 2 and 2 threads trained identical designs"
