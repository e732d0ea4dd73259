#!/usr/bin/env bash
# Point-based solvers, per model and solver: bounds at b0 after 1, 10 and 60 CPU seconds, CPU
# time to a 1% gap, peak memory (one JSON line per run, from point_bench), and, when
# SARSOP_POMDPSOL names APPL's pomdpsol, SARSOP's bounds at the same budgets side by side
# (skipped cleanly otherwise).
#
#   bench/point/run_bench.sh [BUILD_DIR]        (default build/; BUDGET=60 MODELS="..." SOLVERS="...")
#
# Generated RockSample instances go to /tmp (never into the repository).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${1:-$root/build}"
bench="$build/bench/point/point_bench"
shared="${IPOMDPC_SHARED_DIR:-$root/../shared}/benchmarks/pomdp"
budget="${BUDGET:-60}"
solvers="${SOLVERS:-sarsop hsvi2 perseus pbvi}"
[[ -x "$bench" ]] || { echo "run_bench: build point_bench first ($bench)" >&2; exit 2; }

gen() {  # N K FILE [GENERATOR OPTIONS...]; regenerated when older than the generator
  local n=$1 k=$2 f=$3; shift 3
  [[ -f "$f" && "$f" -nt "$here/gen_rocksample.py" ]] || python3 "$here/gen_rocksample.py" "$n" "$k" "$f" "$@"
}
# 7x8: the canonical layout and sensor (half-efficiency distance 20) of SARSOP's RockSample_7_8;
# 5x7: DESPOT's layout (not checked against a zmdp file); 6x7: seeded random layout.
gen 5 7 /tmp/ipomdpc-rs-5-7.pomdp
gen 6 7 /tmp/ipomdpc-rs-6-7.pomdp
gen 7 8 /tmp/ipomdpc-rs-7-8.pomdp

models="${MODELS:-$shared/hallway.POMDP $shared/network.POMDP $shared/RockSample_4_4.pomdp /tmp/ipomdpc-rs-5-7.pomdp /tmp/ipomdpc-rs-6-7.pomdp /tmp/ipomdpc-rs-7-8.pomdp}"

for m in $models; do
  for s in $solvers; do
    "$bench" "$m" "$s" "$budget" 1e-3 || echo "{\"model\":\"$(basename "$m")\",\"solver\":\"$s\",\"error\":true}"
  done
  if [[ -n "${SARSOP_POMDPSOL:-}" ]]; then
    for t in 1 10 60; do
      [[ "$t" -le "$budget" ]] || continue
      out=$(mktemp)
      /usr/bin/time -f "%M" -o "$out.mem" "$SARSOP_POMDPSOL" --timeout "$t" --precision 1e-3 \
        -o "$out.policy" "$m" >"$out" 2>&1 || true
      read -r secs lower upper < <(python3 "$here/sarsop_last_row.py" "$out")
      python3 - "$out.mem" "$(basename "$m")" "$t" "$secs" "$lower" "$upper" <<'PY'
import json, math, sys
mem = open(sys.argv[1]).read().strip().splitlines()
num = lambda x: None if math.isnan(float(x)) else float(x)
print(json.dumps({"model": sys.argv[2], "solver": "SARSOP (pomdpsol)", "timeout": int(sys.argv[3]),
                  "seconds": num(sys.argv[4]), "lower": num(sys.argv[5]), "upper": num(sys.argv[6]),
                  "peak_rss_mib": int(mem[-1]) / 1024 if mem and mem[-1].isdigit() else None}))
PY
      rm -f "$out" "$out.mem" "$out.policy"
    done
  else
    echo "{\"model\":\"$(basename "$m")\",\"solver\":\"SARSOP (pomdpsol)\",\"skipped\":\"SARSOP_POMDPSOL is not set\"}"
  fi
done
