#!/usr/bin/env bash
# The same sweep on one process and on 2 MPI ranks gives the same bytes, and a run killed halfway
# (kill -9 of a single process; of the ranks and mpirun) resumes from its journal
# to the same bytes without running the finished points again.
# Usage: sweep_mpi_test.sh IPOMDPC MPIEXEC SOURCE_DIR WORK_DIR
set -euo pipefail
ipomdpc=$1 mpiexec=$2 src=$3 work=$4
model=$src/models/victim_search.ipomdp
rm -rf "$work" && mkdir -p "$work" && cd "$work"
fail() { echo "sweep_mpi_test: FAIL: $*" >&2; exit 1; }
# In containers Open MPI's shared-memory single copy (CMA) may be refused (ptrace scope).
export OMPI_MCA_btl_vader_single_copy_mechanism=none
# Under AddressSanitizer (scripts/sanitize) the ranks do not check for leaks: Open MPI leaves
# about 120 kB in its own libraries and plugins at MPI_Finalize (reported from unloaded plugins,
# so no suppression can name them). The single-process runs here, the runner's unit tests and
# every other test still check ours.
mpi=(env "ASAN_OPTIONS=${ASAN_OPTIONS:-}:detect_leaks=0" "$mpiexec" -np 2)
[ "$(id -u)" -eq 0 ] && mpi+=(--allow-run-as-root)
mpi+=(--oversubscribe)
# 12 points of about 0.1-0.3 s each (the simulation dominates).
args=(sweep "$model" -D persist=0.5:0.9:4 -D victim_reward=5,10,20 --runs 40000 --no-plots)

"$ipomdpc" "${args[@]}" --out single -j 1 2>/dev/null
"${mpi[@]}" "$ipomdpc" "${args[@]}" --out ranks 2>/dev/null
cmp single/sweep.csv ranks/sweep.csv || fail "2 ranks and 1 process differ"
grep -q ',ok,' single/sweep.csv || fail "no point ran"

# Waits until the journal holds at least N finished points (its first line is the header).
wait_for() {
  local journal=$1 n=$2 pid=$3
  for _ in $(seq 1 600); do
    [ -f "$journal" ] && [ "$(wc -l <"$journal")" -gt "$n" ] && return 0
    kill -0 "$pid" 2>/dev/null || return 1
    sleep 0.05
  done
  return 1
}
finished() { echo $(($(wc -l <"$1") - 1)); }

# A single process killed with SIGKILL.
"$ipomdpc" "${args[@]}" --out killed -j 1 2>/dev/null &
pid=$!
wait_for killed/journal.jsonl 3 $pid || fail "the single-process run ended before it could be killed"
kill -9 $pid
wait $pid 2>/dev/null || true
[ ! -f killed/sweep.csv ] || fail "a killed run wrote sweep.csv"
done_before=$(finished killed/journal.jsonl)
[ "$done_before" -lt 12 ] || fail "the run finished before the kill"
"$ipomdpc" "${args[@]}" --out killed -j 1 2>resume.txt
grep -q "$done_before resumed from the journal, $((12 - done_before)) run" resume.txt ||
  fail "resume: expected $done_before resumed: $(tail -1 resume.txt)"
cmp single/sweep.csv killed/sweep.csv || fail "the resumed single-process sweep differs"

# The MPI run killed (its ranks, then mpirun, with SIGKILL: a machine lost), resumed under mpirun.
"${mpi[@]}" "$ipomdpc" "${args[@]}" --out mpikilled 2>/dev/null &
pid=$!
wait_for mpikilled/journal.jsonl 3 $pid || fail "the MPI run ended before it could be killed"
pkill -KILL -P $pid || true
kill -KILL $pid 2>/dev/null || true
wait $pid 2>/dev/null || true
[ ! -f mpikilled/sweep.csv ] || fail "a killed MPI run wrote sweep.csv"
done_before=$(finished mpikilled/journal.jsonl)
"${mpi[@]}" "$ipomdpc" "${args[@]}" --out mpikilled 2>resume_mpi.txt
grep -q "$done_before resumed from the journal" resume_mpi.txt || fail "MPI resume: $(tail -1 resume_mpi.txt)"
cmp single/sweep.csv mpikilled/sweep.csv || fail "the resumed MPI sweep differs"
# --fresh under MPI: rank 0 discards the journal before any rank starts, and every point runs again.
"${mpi[@]}" "$ipomdpc" "${args[@]}" --out mpikilled --fresh 2>fresh_mpi.txt
grep -q "0 resumed from the journal, 12 run" fresh_mpi.txt || fail "MPI --fresh: $(tail -1 fresh_mpi.txt)"
cmp single/sweep.csv mpikilled/sweep.csv || fail "the fresh MPI sweep differs"
echo "sweep_mpi_test: ok ($done_before of 12 points finished before the MPI kill)"
