#!/usr/bin/env bash
# `ipomdpc sweep` from the command line: each point's certified value is what `ipomdpc solve`
# finds for the same -D values on its own; a bad point is a row with its error (exit 1) and the
# others run; any number of threads gives the same bytes; a rerun resumes from the journal (nothing run again) to the same bytes; a journal of
# another sweep is refused. Usage: sweep_cli_test.sh IPOMDPC SOURCE_DIR WORK_DIR
set -euo pipefail
ipomdpc=$1 src=$2 work=$3
model=$src/models/victim_search.ipomdp
rm -rf "$work" && mkdir -p "$work" && cd "$work"
fail() { echo "sweep_cli_test: FAIL: $*" >&2; exit 1; }

# Two good values of persist, one out of its declared range [0, 1].
set +e
"$ipomdpc" sweep "$model" -D persist=0.6,1.5,0.85 -D victim_reward=5,10 -D levels=6 --runs 500 --out a -j 1 -q --no-plots 2>err.txt
status=$?
set -e
[ "$status" -eq 1 ] || fail "a failed point should give exit 1, got $status"
grep -q "sweep point 2 (persist=1.5 victim_reward=5)" err.txt || fail "the failed point is not named on stderr: $(cat err.txt)"
[ "$(wc -l <a/sweep.csv)" -eq 7 ] || fail "expected a header and 6 rows"
head -1 a/sweep.csv | grep -q '^persist,victim_reward,status,error,' || fail "header: $(head -1 a/sweep.csv)"
grep -q '^1.5,5,error,.*persist' a/sweep.csv || fail "the bad point's row: $(grep '^1.5,5' a/sweep.csv)"
[ "$(grep -c ',ok,' a/sweep.csv)" -eq 4 ] || fail "four good points"
# Every good point against solve on its own (a different command; same solver and settings).
col() { head -1 a/sweep.csv | tr ',' '\n' | grep -nx "$1" | cut -d: -f1; }
vcol=$(col certified_value)
while IFS=, read -r persist reward rest; do
  row=$(grep "^$persist,$reward,ok," a/sweep.csv)
  value=$(echo "$row" | cut -d, -f"$vcol")
  json=$("$ipomdpc" solve "$model" -D persist="$persist" -D victim_reward="$reward" -D levels=6 --json -q)
  expected=$(echo "$json" | sed -n 's/.*"certified_value": \([-0-9.e+]*\).*/\1/p')
  awk -v a="$value" -v b="$expected" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 1e-7 * (1 + (b < 0 ? -b : b))) }' ||
    fail "persist=$persist victim_reward=$reward: sweep $value, solve $expected"
done < <(grep ',ok,' a/sweep.csv)

# The rerun: everything from the journal, the same bytes.
cp a/sweep.csv first.csv
set +e
"$ipomdpc" sweep "$model" -D persist=0.6,1.5,0.85 -D victim_reward=5,10 -D levels=6 --runs 500 --out a --no-plots 2>err2.txt
set -e
grep -q "6 resumed from the journal, 0 run" err2.txt || fail "the rerun ran points again: $(cat err2.txt)"
cmp first.csv a/sweep.csv || fail "the resumed sweep.csv differs"
# Three threads at once: the same bytes (results land in their point's slot).
set +e
"$ipomdpc" sweep "$model" -D persist=0.6,1.5,0.85 -D victim_reward=5,10 -D levels=6 --runs 500 --out c -j 3 -q --no-plots 2>/dev/null
set -e
cmp first.csv c/sweep.csv || fail "-j 3 and -j 1 differ"
# Another grid in the same folder: refused, the journal untouched.
set +e
"$ipomdpc" sweep "$model" -D persist=0.6,0.7 --out a -q --no-plots 2>err3.txt
status=$?
set -e
[ "$status" -eq 1 ] || fail "another sweep's journal should be refused (exit 1), got $status"
grep -q "belongs to another sweep" err3.txt || fail "$(cat err3.txt)"
# A bad grid spec is a usage error (2).
set +e
"$ipomdpc" sweep "$model" -D persist=0:1:x --out b -q 2>err4.txt
status=$?
set -e
[ "$status" -eq 2 ] || fail "a bad range should give exit 2, got $status"
grep -q "bad sweep dimension 'persist=0:1:x'" err4.txt || fail "$(cat err4.txt)"
echo "sweep_cli_test: ok"
