#!/usr/bin/env bash
# Flat against factored kernels in the whole commands (docs/point-solvers.md, "Factored models"):
# for each member of the search_and_safety family, `ipomdpc bounds` and `ipomdpc solve --solver
# sarsop --time-limit T` once with --kernels flat and once as chosen (auto), each line with
# the bounds, wall and CPU seconds (user + sys, every thread) and peak RSS. The kernels auto
# picks are those `ipomdpc info` prints (its "Kernels:" line).
#
#   bench/structured/flat_vs_factored.sh [BUILD_DIR]
#     MEMBERS="levels,bins ..."  (default "10,3 20,8": 1,920 and 10,240 states; "100,16": 102,400)
#     SOLVE_SECONDS=30  THREADS=1  MODES="flat auto"
#
# One JSON line per run on stdout. The machine is shared: compare CPU seconds, and runs made
# side by side in the same invocation.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${1:-$root/build}"
ipomdpc="$build/ipomdpc"
model="$here/search_and_safety_grown.ipomdp"
members="${MEMBERS:-10,3 20,8}"
seconds="${SOLVE_SECONDS:-30}"
threads="${THREADS:-1}"
modes="${MODES:-flat auto}"
[[ -x "$ipomdpc" ]] || { echo "flat_vs_factored: build ipomdpc first ($ipomdpc)" >&2; exit 2; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# run NAME MODE CMD...: the command's JSON (stdout) reduced to the keys below, plus the clocks.
run() {
  local name=$1 mode=$2; shift 2
  /usr/bin/time -f "%e %U %S %M" -o "$tmp/time" "$@" --kernels "$mode" >"$tmp/out" 2>"$tmp/err" || true
  read -r wall user sys rss <"$tmp/time" || { wall=0; user=0; sys=0; rss=0; }
  python3 - "$name" "$mode" "$wall" "$user" "$sys" "$rss" "$tmp/out" <<'EOF'
import json, sys
name, mode, wall, user, sys_, rss, path = sys.argv[1:]
try:
    j = json.load(open(path))
except Exception:
    j = {"error": open(path).read()[:200]}
keep = {}
for k in ("states", "lower", "upper", "gap", "interrupted"):
    if k in j:
        keep[k] = j[k]
if "upper" in j and isinstance(j["upper"], dict):
    keep["upper"] = j["upper"]
    keep["lower"] = j.get("lower")
if "stats" in j:
    for k in ("lower", "upper", "gap", "iterations", "seconds"):
        if k in j["stats"]:
            keep[k] = j["stats"][k]
out = {"run": name, "kernels": mode, "wall_s": float(wall), "cpu_s": round(float(user) + float(sys_), 2),
       "peak_rss_mib": round(int(rss) / 1024.0, 1)}
out.update(keep)
if "error" in j:
    out["error"] = j["error"]
print(json.dumps(out))
EOF
}

for m in $members; do
  levels="${m%,*}" bins="${m#*,}"
  defs=(-D "levels=$levels" -D "distance_bins=$bins")
  label="search_and_safety_grown levels=$levels distance_bins=$bins"
  "$ipomdpc" info "$model" "${defs[@]}" | grep -E "^Kernels:|an I-POMDP" | sed 's/ Nonzeros.*//' >&2
  for mode in $modes; do
    run "bounds $label" "$mode" "$ipomdpc" bounds "$model" "${defs[@]}" --json
  done
  for mode in $modes; do
    run "solve sarsop ${seconds}s $label" "$mode" "$ipomdpc" solve "$model" "${defs[@]}" --solver sarsop \
      --time-limit "$seconds" --threads "$threads" --json
  done
done
