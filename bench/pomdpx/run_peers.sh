#!/usr/bin/env bash
# ipomdpc beside APPL's SARSOP and pomdp-solve on the same files, per model:
#   read   ipomdpc check (wall s, peak RSS) and pomdpsol's own load time
#   SARSOP pomdpsol --timeout T (bounds), its .policy simulated by pomdpeval and by ipomdpc
#          simulate --policy (mean, 95% CI), and compiled by ipomdpc compile --policy
#          (certified value of the extracted graph)
#   ours   ipomdpc solve --solver sarsop --time-limit T (bounds, certified value)
#   pomdp-solve  (POMDP_SOLVE, .POMDP models or their export) -horizon H: value of its .alpha
#          certified by ipomdpc compile --policy
# Peers run only when SARSOP_POMDPSOL / SARSOP_POMDPEVAL / POMDP_SOLVE name them (skipped
# cleanly otherwise). Models: POMDPX and .POMDP files, e.g. APPL's (/work/peers/models).
#
#   bench/pomdpx/run_peers.sh [BUILD_DIR] [MODEL...]
#   env: TIME (solver seconds, 10), RUNS (simulations, 2000), STEPS (100), PS_HORIZON (pomdp-solve
#        epochs, 50)
# Prints one markdown table row per model. Generated files go to a temporary folder.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${1:-$root/build}"
[[ $# -gt 0 ]] && shift
ipomdpc="$build/ipomdpc"
[[ -x "$ipomdpc" ]] || { echo "run_peers: build ipomdpc first ($ipomdpc)" >&2; exit 2; }
shared="${IPOMDPC_SHARED_DIR:-$root/../shared}/benchmarks"
models=("$@")
[[ ${#models[@]} -gt 0 ]] || models=("$shared/pomdpx/Tiger.pomdpx" "$shared/pomdp/tiger.95.POMDP" "$shared/pomdp/hallway.POMDP")
t="${TIME:-10}" runs="${RUNS:-2000}" steps="${STEPS:-100}" horizon="${PS_HORIZON:-50}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
json() { python3 -c "import json,sys; d=json.load(sys.stdin); print(eval(sys.argv[1], {}, {'d': d}))" "$1"; }

echo "| model | read s (RSS MiB) | pomdpsol load s | pomdpsol [LB, UB] | pomdpeval mean [95% CI] | ipomdpc simulate of the .policy | certified (.policy) | ipomdpc sarsop [LB, UB] certified | pomdp-solve certified |"
echo "|---|---|---|---|---|---|---|---|---|"
for m in "${models[@]}"; do
  name=$(basename "$m")
  /usr/bin/time -f "%e %M" -o "$tmp/time" "$ipomdpc" check "$m" > /dev/null
  read -r rs rk < "$tmp/time"
  read_col="$rs ($((rk / 1024)))"
  load="-" bounds="-" evalc="-" simc="-" cert="-" oursc="-" psc="-"
  if [[ -n "${SARSOP_POMDPSOL:-}" ]]; then
    (cd "$tmp" && "$SARSOP_POMDPSOL" --timeout "$t" -o "$tmp/p.policy" "$m" > "$tmp/sol.txt" 2>&1) || true
    load=$(grep -o "loading time : [0-9.]*" "$tmp/sol.txt" | awk '{print $4}' || true)
    row=$(grep -E '^ *[0-9.]+ +[0-9]+ +[0-9]+ +-?[0-9.e+-]+ +-?[0-9.e+-]+ ' "$tmp/sol.txt" | tail -1 || true)
    [[ -n "$row" ]] && bounds="[$(echo "$row" | awk '{print $4}'), $(echo "$row" | awk '{print $5}')]"
    if [[ -f "$tmp/p.policy" ]]; then
      if [[ -n "${SARSOP_POMDPEVAL:-}" ]]; then
        "$SARSOP_POMDPEVAL" "$m" --policy-file "$tmp/p.policy" --simLen "$steps" --simNum "$runs" > "$tmp/eval.txt" 2>&1 || true
        evalc=$(grep -E '^ *[0-9]+ +-?[0-9.]+ +\(' "$tmp/eval.txt" | tail -1 | awk '{print $2, $3, $4}' || true)
      fi
      if "$ipomdpc" simulate "$m" --policy "$tmp/p.policy" --runs "$runs" --steps "$steps" --json > "$tmp/sim.json" 2>/dev/null; then
        simc=$(json '"%.4f [%.4f, %.4f]" % (d["mean"], d["ci95"][0], d["ci95"][1])' < "$tmp/sim.json")
      else
        simc="not read (MOMDP policy)"
      fi
      if "$ipomdpc" compile "$m" --policy "$tmp/p.policy" --format json -q -o "$tmp/g.json" 2>/dev/null; then
        cert=$(json 'd.get("certified_value")' < "$tmp/g.json")
      fi
    fi
  fi
  if "$ipomdpc" solve "$m" --solver sarsop --time-limit "$t" --json -q > "$tmp/ours.json" 2>/dev/null; then
    oursc=$(json '"[%.4f, %.4f] %s" % (d["lower"], d["upper"], d.get("certified_value"))' < "$tmp/ours.json" 2>/dev/null || echo "-")
  fi
  if [[ -n "${POMDP_SOLVE:-}" ]]; then
    f="$m"
    if [[ "$m" == *.pomdpx ]]; then "$ipomdpc" export "$m" --format pomdp -o "$tmp/x.POMDP"; f="$tmp/x.POMDP"; fi
    if (cd "$tmp" && timeout $((t * 6)) "$POMDP_SOLVE" -pomdp "$f" -horizon "$horizon" -o "$tmp/ps" > /dev/null 2>&1) &&
       "$ipomdpc" compile "$f" --policy "$tmp/ps.alpha" --format json -q -o "$tmp/ps.json" 2>/dev/null; then
      psc=$(json 'd.get("certified_value")' < "$tmp/ps.json")
    fi
  fi
  echo "| $name | $read_col | ${load:--} | $bounds | ${evalc:--} | $simc | $cert | $oursc | $psc |"
done
