#!/bin/sh
# Branch and bound over deterministic controllers (issue 20). Usage: bench/controller/run.sh BUILD_DIR
#   1. `ipomdpc solve --solver bnb --max-nodes N`, N = 1, 2, ... per model until a search does
#      not finish within the limit: seconds, partial controllers bounded, complete ones evaluated,
#      value, proven or not (and the certified bound when not);
#   2. `ipomdpc pareto` before (--no-bnb: BPI and the NLP alone) and after, 1-8 nodes.
# Limit per search and per pareto budget: BNB_BENCH_TIME_LIMIT seconds (default 60).
set -eu
build=${1:-build}
root=$(cd "$(dirname "$0")/../.." && pwd)
b="$root/../shared/benchmarks/pomdp"
limit=${BNB_BENCH_TIME_LIMIT:-60}
echo "== bnb per budget (time limit ${limit}s): model nodes seconds value proven bound graph-nodes"
for m in tiger.95 cheese.95 1d; do
  n=1
  while [ "$n" -le 12 ]; do
    start=$(date +%s.%N)
    out=$("$build/ipomdpc" solve "$b/$m.POMDP" --solver bnb --max-nodes "$n" --time-limit "$limit" --json -q 2>/dev/null || true)
    end=$(date +%s.%N)
    line=$(printf '%s' "$out" | python3 -c '
import json, sys
j = json.load(sys.stdin)
print("%.6f" % j["certified_value"], "yes" if j["controller_optimal"] else "no", "%.6f" % j["controller_bound"],
      j["policy_graph_nodes"])')
    echo "$m $n $(python3 -c "print('%.2f' % ($end - $start))") $line"
    case $line in *" no "*) break ;; esac
    n=$((n + 1))
  done
done
for m in tiger.95 cheese.95 1d; do
  echo "== pareto $m, before (--no-bnb)"
  "$build/ipomdpc" pareto "$b/$m.POMDP" --max-nodes 1,2,3,4,5,6,7,8 --no-bnb --time-limit "$limit" --timing || true
  echo "== pareto $m, after"
  "$build/ipomdpc" pareto "$b/$m.POMDP" --max-nodes 1,2,3,4,5,6,7,8 --time-limit "$limit" --timing || true
done
