#!/usr/bin/env bash
# Missions per second of the sweep runner on 2 MPI ranks against 1 rank, on this machine (issue
# 19's figure: at least 1.8x on 2 cores), and the same for ipomdpc sweep's points.
#   bench/sweep/ranks.sh [BUILD_DIR]     (default build; needs MPI, found by CMake)
# (a) victim_search_experiment --sweep over 6 cells of simulator choices, 30 runs per cell and
#     condition: 6 x 3 operators x 2 conditions x 30 = 1,080 missions, one job each;
# (b) ipomdpc sweep over 24 points of victim_search.ipomdp with 40,000 simulated runs each.
# Each under `mpirun -np 1` and `-np 2` (one worker thread per rank), the better of REPEATS runs
# (default 3); the two results files are compared byte for byte.
set -euo pipefail
build=${1:-build}
repeats=${REPEATS:-3}
src=$(cd "$(dirname "$0")/../.." && pwd)
export OMPI_MCA_btl_vader_single_copy_mechanism=none
mpi=(mpirun --oversubscribe)
[ "$(id -u)" -eq 0 ] && mpi+=(--allow-run-as-root)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

now() { date +%s.%N; }
# best_of NP OUT CMD...: the shortest wall clock of `repeats` runs, each from an empty folder.
best_of() {
  local np=$1 out=$2
  shift 2
  local best=""
  for _ in $(seq 1 "$repeats"); do
    rm -rf "$out"
    local t0 t1
    t0=$(now)
    "${mpi[@]}" -np "$np" "$@" >/dev/null 2>"$work/stderr.txt" || { cat "$work/stderr.txt" >&2; exit 1; }
    t1=$(now)
    best=$(awk -v a="$best" -v b="$(echo "$t1 - $t0" | bc -l)" 'BEGIN { print (a == "" || b < a) ? b : a }')
  done
  echo "$best"
}

report() {  # NAME JOBS UNIT T1 T2
  awk -v name="$1" -v n="$2" -v unit="$3" -v t1="$4" -v t2="$5" 'BEGIN {
    printf "%-34s %6d %-8s 1 rank %7.2f s (%7.1f/s)   2 ranks %7.2f s (%7.1f/s)   ratio %.2fx\n",
           name, n, unit, t1, n / t1, t2, n / t2, t1 / t2 }'
}

echo "bench/sweep/ranks.sh: $(nproc) cores, best of $repeats runs, $(mpirun --version | head -1)"
exp=$build/victim_search_experiment
if [ -x "$exp" ] && "$exp" --help | grep -q -- "--sweep "; then
  args=(--sweep camera_range=4,5,6 --sweep frontier=largest,nearest --runs 30 --threads 1 --no-plots -q)
  t1=$(best_of 1 "$work/e1" "$exp" "${args[@]}" --out "$work/e1")
  cp "$work/e1/sweep_cells.csv" "$work/e1.csv"
  t2=$(best_of 2 "$work/e2" "$exp" "${args[@]}" --out "$work/e2")
  cmp -s "$work/e1.csv" "$work/e2/sweep_cells.csv" || { echo "ranks.sh: the 2-rank sweep_cells.csv differs" >&2; exit 1; }
  report "victim_search_experiment --sweep" 1080 missions "$t1" "$t2"
else
  echo "ranks.sh: $exp has no --sweep: skipped (a)"
fi
args=(sweep "$src/models/victim_search.ipomdp" -D persist=0.5:0.9:8 -D victim_reward=5,10,20 --runs 40000 -j 1 -q --no-plots)
t1=$(best_of 1 "$work/s1" "$build/ipomdpc" "${args[@]}" --out "$work/s1")
cp "$work/s1/sweep.csv" "$work/s1.csv"
t2=$(best_of 2 "$work/s2" "$build/ipomdpc" "${args[@]}" --out "$work/s2")
cmp -s "$work/s1.csv" "$work/s2/sweep.csv" || { echo "ranks.sh: the 2-rank sweep.csv differs" >&2; exit 1; }
report "ipomdpc sweep (simulation-heavy)" 24 points "$t1" "$t2"
