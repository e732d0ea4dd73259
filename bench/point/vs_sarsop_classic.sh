#!/usr/bin/env bash
# The whole command against APPL SARSOP on a directory of classic models, as a user runs both:
# `ipomdpc solve MODEL --solver sarsop --time-limit T --json` (loading, bounds, the solve, the
# extraction and certification of its policy graph, all within T) beside `pomdpsol MODEL
# --timeout T`, one after the other. One table row per model: both tools' bounds at b0, our wall
# clock (which --time-limit bounds: the target is T + max(1 s, 5%)), whether our policy graph was
# certified, and whether both of our bounds are at least as tight (within the 1e-3 precision both
# are given: a converged run stops there). Models with discount 1 are skipped (neither tool's
# point-based solver takes them).
#
#   SARSOP_POMDPSOL=.../pomdpsol bench/point/vs_sarsop_classic.sh DIR [BUILD_DIR]
#     T (default 10), THREADS (ours, default 0: every core; pomdpsol runs on one)
#
# The classic set (Cassandra's pomdp.org files, e.g. fourth, aloha.30, mit, pentagon, machine,
# iff): JuliaPOMDP/POMDPFiles.jl at commit 989dabd holds them verbatim under test/ (most gzipped).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
dir="${1:?usage: vs_sarsop_classic.sh DIR [BUILD_DIR]}"
build="${2:-$root/build}"
ipomdpc="$build/ipomdpc"
T="${T:-10}"
THREADS="${THREADS:-0}"
[[ -x "$ipomdpc" ]] || { echo "vs_sarsop_classic: build ipomdpc first ($ipomdpc)" >&2; exit 2; }
[[ -n "${SARSOP_POMDPSOL:-}" && -x "$SARSOP_POMDPSOL" ]] || { echo "vs_sarsop_classic: set SARSOP_POMDPSOL to APPL's pomdpsol" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

echo "| model | S / A / Z | ours: lower / upper | wall s | certified | SARSOP at $T s: lower / upper | both at least as tight |"
echo "|---|---|---|---|---|---|---|"
for m in "$dir"/*.POMDP "$dir"/*.pomdp; do
  [[ -f "$m" ]] || continue
  "$ipomdpc" info "$m" --json >"$tmp/info.json" 2>/dev/null || { echo "| $(basename "$m") | | ipomdpc info failed | | | | |"; continue; }
  python3 -c "import json,sys; sys.exit(0 if json.load(open(sys.argv[1]))['discount'] < 1 else 1)" "$tmp/info.json" || continue
  /usr/bin/time -o "$tmp/time" -f "%e" "$ipomdpc" solve "$m" --solver sarsop --time-limit "$T" \
    --threads "$THREADS" --json -q >"$tmp/ours.json" 2>"$tmp/ours.err" || true
  "$SARSOP_POMDPSOL" --timeout "$T" --precision 1e-3 -o "$tmp/out.policy" "$m" >"$tmp/sarsop.txt" 2>&1 || true
  python3 - "$m" "$tmp/info.json" "$tmp/ours.json" "$(tail -1 "$tmp/time")" "$(python3 "$here/sarsop_last_row.py" "$tmp/sarsop.txt")" <<'PY'
import json, sys
model, info, ours, wall, sarsop = sys.argv[1:]
i = json.load(open(info))
try:
    j = json.load(open(ours))
except (OSError, ValueError):
    print(f"| {model.split('/')[-1]} | | failed | {wall} | | | |")
    sys.exit()
count = lambda key: i[key]
_, sl, su = sarsop.split()
l, u = j["lower"], j["upper"]
cert = "yes" if j.get("certified_value") is not None else "no"
if sl == "nan":
    verdict = "(SARSOP printed no bounds)"
else:
    verdict = "yes" if l >= float(sl) - 1e-3 and u <= float(su) + 1e-3 else "no"
print(f"| {model.split('/')[-1]} | {count('states')} / {count('actions')} / {count('observations')} | "
      f"{l:.6g} / {u:.6g} | {wall} | {cert} | {float(sl):.6g} / {float(su):.6g} | {verdict} |")
PY
done
