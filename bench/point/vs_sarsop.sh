#!/usr/bin/env bash
# Equal-time comparison with APPL SARSOP on the same model files, in one run: our sarsop's bounds
# at b0 after T/4 and T CPU seconds (point_bench's JSON: the last values reported before each
# mark) against pomdpsol's after --timeout T/4 and --timeout T (the last row of its progress
# table). One table row per model, with whether both of our bounds are at least as tight at T,
# and at T/4 against SARSOP's at T.
#
#   SARSOP_POMDPSOL=.../pomdpsol bench/point/vs_sarsop.sh [BUILD_DIR]
#     T (default 30), MODELS (default: APPL's Hallway, Hallway2, TagAvoid and RockSample_7_8 from
#     IPOMDPC_PEER_MODELS, as the peer tests use them)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${1:-$root/build}"
bench="$build/bench/point/point_bench"
T="${T:-30}"
peer="${IPOMDPC_PEER_MODELS:-}"
[[ -x "$bench" ]] || { echo "vs_sarsop: build point_bench first ($bench)" >&2; exit 2; }
[[ -n "${SARSOP_POMDPSOL:-}" && -x "$SARSOP_POMDPSOL" ]] || { echo "vs_sarsop: set SARSOP_POMDPSOL to APPL's pomdpsol" >&2; exit 2; }
if [[ -z "${MODELS:-}" ]]; then
  [[ -n "$peer" ]] || { echo "vs_sarsop: set MODELS or IPOMDPC_PEER_MODELS" >&2; exit 2; }
  MODELS="$peer/pomdp/Hallway.pomdp $peer/pomdp/Hallway2.pomdp $peer/pomdp/TagAvoid.pomdp $peer/pomdpx/RockSample_7_8.pomdpx"
fi
quarter=$(python3 -c "print($T / 4)")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

sarsop_at() {  # MODEL SECONDS -> "lower upper" of pomdpsol's last progress row (sarsop_last_row.py)
  "$SARSOP_POMDPSOL" --timeout "$2" --precision 1e-3 -o "$tmp/out.policy" "$1" >"$tmp/sarsop.txt" 2>&1 || true
  python3 "$here/sarsop_last_row.py" "$tmp/sarsop.txt" | awk '{print $2, $3}'
}

echo "| model | ours at $quarter s | ours at $T s | SARSOP at $quarter s | SARSOP at $T s | ours at $T >= SARSOP at $T | ours at $quarter >= SARSOP at $T |"
echo "|---|---|---|---|---|---|---|"
for m in $MODELS; do
  "$bench" "$m" sarsop "$T" 1e-3 >"$tmp/ours.json"
  read -r ql qu < <(python3 -c "import json,sys; b=json.load(open(sys.argv[1]))['bounds_at_quarter'] or [float('nan')]*2; print(f'{b[0]:.6g} {b[1]:.6g}')" "$tmp/ours.json")
  read -r fl fu < <(python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print(f\"{j['lower']:.6g} {j['upper']:.6g}\")" "$tmp/ours.json")
  read -r sql squ < <(sarsop_at "$m" "$quarter")
  read -r sl su < <(sarsop_at "$m" "$T")
  # Within the precision both were given (1e-3) counts as equal: a converged run stops there.
  verdict() { python3 -c "import sys; l,u,L,U=map(float,sys.argv[1:]); print('yes' if l >= L - 1e-3 and u <= U + 1e-3 else 'no')" "$@"; }
  echo "| $(basename "$m") | $ql / $qu | $fl / $fu | $sql / $squ | $sl / $su | $(verdict "$fl" "$fu" "$sl" "$su") | $(verdict "$ql" "$qu" "$sl" "$su") |"
done
