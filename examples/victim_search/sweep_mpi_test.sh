#!/usr/bin/env bash
# victim_search_experiment --sweep and --sweep-cost: 2 MPI ranks write the same bytes as one
# process, and a single process killed with SIGKILL resumes from its journal to the same bytes.
# Usage: sweep_mpi_test.sh EXPERIMENT MPIEXEC WORK_DIR
set -euo pipefail
experiment=$1 mpiexec=$2 work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work"
fail() { echo "victim_search sweep_mpi_test: FAIL: $*" >&2; exit 1; }
export OMPI_MCA_btl_vader_single_copy_mechanism=none  # containers may refuse CMA (ptrace scope)
mpi=(env "ASAN_OPTIONS=${ASAN_OPTIONS:-}:detect_leaks=0" "$mpiexec" -np 2)
[ "$(id -u)" -eq 0 ] && mpi+=(--allow-run-as-root)
mpi+=(--oversubscribe)
# 8 cells x 3 operators x 2 conditions x 3 runs = 144 missions of 90 s (about 0.02 s each).
sweep=(--sweep camera_range=4,6 --sweep frontier=largest,nearest --sweep block=0.5,1 --runs 3 --mission-time 90
       --no-plots -q --threads 1)
"$experiment" "${sweep[@]}" --out single >/dev/null
"${mpi[@]}" "$experiment" "${sweep[@]}" --out ranks >/dev/null
for f in sweep_cells.csv sweep_summary.txt map_intermediate.dat; do
  cmp single/$f ranks/$f || fail "--sweep: 2 ranks and 1 process differ in $f"
done
cost=(--sweep-cost --runs 2 --mission-time 60 --no-plots -q --threads 1)
"$experiment" "${cost[@]}" --out cost_single >/dev/null
"${mpi[@]}" "$experiment" "${cost[@]}" --out cost_ranks >/dev/null
for f in table.txt runs.csv sweep.csv; do
  cmp cost_single/$f cost_ranks/$f || fail "--sweep-cost: 2 ranks and 1 process differ in $f"
done

# A single process killed with SIGKILL after some missions, then the same command again.
"$experiment" "${sweep[@]}" --out killed >/dev/null &
pid=$!
for _ in $(seq 1 400); do
  [ -f killed/sweep_journal.jsonl ] && [ "$(wc -l <killed/sweep_journal.jsonl)" -gt 20 ] && break
  kill -0 $pid 2>/dev/null || break
  sleep 0.02
done
kill -9 $pid 2>/dev/null || true
wait $pid 2>/dev/null || true
[ ! -f killed/sweep_cells.csv ] || fail "the run finished before it was killed"
"$experiment" "${sweep[@]}" --out killed >/dev/null
cmp single/sweep_cells.csv killed/sweep_cells.csv || fail "the resumed sweep differs"
echo "victim_search sweep_mpi_test: ok"
