#!/usr/bin/env bash
# `mpirun -n 2 ep sweep` gives the same sweep as the threaded `ep sweep`: every run's best
# design is byte-identical and its evaluation on unseen seeds agrees in every non-timing field.
set -euo pipefail
ep=${1:?usage: mpi_sweep_test.sh EP_PROGRAM}
command -v jq > /dev/null || { echo "mpi_sweep_test.sh needs jq"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sweep=(--experiment A --protocol reduced --seeds 1 --iterations 2 --episode.control_steps 40
       --train.validation_episodes 1)

"$ep" sweep --out "$work/threads" --threads 2 "${sweep[@]}" > "$work/threads.txt"
# Root is refused by Open MPI unless allowed; CI runs as root.
OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 \
  mpirun --oversubscribe -n 2 "$ep" sweep --out "$work/mpi" --threads 1 "${sweep[@]}" > "$work/mpi.txt"

grep -q "sweep done: 6 runs" "$work/mpi.txt" || { echo "the MPI sweep did not finish:"; cat "$work/mpi.txt"; exit 1; }
for run in "$work"/threads/runs/*/; do
  name=$(basename "$run")
  cmp "$run/best_design.json" "$work/mpi/runs/$name/best_design.json"
  diff <(jq -S 'del(.training_wall_s)' "$run/evaluation.json") \
       <(jq -S 'del(.training_wall_s)' "$work/mpi/runs/$name/evaluation.json")
done
echo "mpirun -n 2 and 2 threads ran identical sweeps"
