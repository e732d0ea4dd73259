#!/usr/bin/env bash
# The search_and_safety scaling family (models/search_and_safety.ipomdp, -D levels/distances/types):
# for each member, point_bench runs SARSOP for a CPU budget and records the CPU time to a 5% and a
# 1% gap (of |upper|), the bounds at b0 over time, the peak resident memory and the model's size;
# then plot.gp draws the curves (PNG and SVG).
#
#   bench/structured/run.sh [BUILD_DIR]                  every member, one at a time, under nice -n 5
#   MEMBERS="5120 10240" bench/structured/run.sh         some members (by state count)
#   PLOT_ONLY=1 bench/structured/run.sh                  redraw from the committed data
#
# Budgets (CPU seconds of the process): BUDGET_SMALL (default 120) for members up to 5,120 states,
# BUDGET_LARGE (default 600) above. A run stops early at a 1% gap (POINT_BENCH_STOP_GAP=0.01), and
# after the first trial that leaves it above MAX_RSS_MIB resident (default 3700: the issue's 4 GiB,
# less one trial's growth at 102,400 states, up to 350 MiB; POINT_BENCH_MAX_RSS_MIB).
# Threads: POINT_BENCH_THREADS (default 1: on a shared machine the CPU clock of one thread is the
# figure that means something; a helper thread's spinning would count as CPU time).
# Outputs (committed): results.jsonl (one point_bench line per member, plus /usr/bin/time's user,
# system and wall seconds and the load average at the start), results.dat (the table plot.gp
# reads), trace_<states>.dat (CPU seconds, lower, upper), structured_{scaling,bounds}.{png,svg}.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${1:-$root/build}"
bench="$build/bench/point/point_bench"
model="$root/models/search_and_safety.ipomdp"

# states -> -D flags (64 x levels x distances x types states)
declare -A member=(
  [1920]=""
  [5120]="-D levels=10 -D distances=4 -D types=2"
  [10240]="-D levels=20 -D distances=4 -D types=2"
  [30720]="-D levels=20 -D distances=6 -D types=4"
  [102400]="-D levels=50 -D distances=8 -D types=4"
)
members="${MEMBERS:-1920 5120 10240 30720 102400}"

if [[ -z "${PLOT_ONLY:-}" ]]; then
  [[ -x "$bench" ]] || { echo "run.sh: build point_bench first ($bench)" >&2; exit 2; }
  for n in $members; do
    [[ -v "member[$n]" ]] || { echo "run.sh: no member with $n states (${!member[*]})" >&2; exit 2; }
    budget=${BUDGET_SMALL:-120}
    [[ $n -gt 5120 ]] && budget=${BUDGET_LARGE:-600}
    echo "run.sh: $n states, ${member[$n]:-defaults}, $budget CPU s" >&2
    load=$(cut -d' ' -f1 /proc/loadavg)
    out=$(mktemp)
    # shellcheck disable=SC2086
    POINT_BENCH_THREADS=${POINT_BENCH_THREADS:-1} POINT_BENCH_STOP_GAP=0.01 POINT_BENCH_MAX_RSS_MIB=${MAX_RSS_MIB:-3700} \
      POINT_BENCH_TRACE="$here/trace_$n.dat" \
      /usr/bin/time -f "%U %S %e %M" -o "$out.time" \
      nice -n 5 "$bench" "$model" sarsop "$budget" 1e-3 ${member[$n]} >"$out" ||
      echo "{\"states\": $n, \"error\": true}" >"$out"
    python3 - "$out" "$out.time" "$load" "$budget" "${POINT_BENCH_THREADS:-1}" >>"$here/results.jsonl" <<'PY'
import json, sys
j = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])
t = open(sys.argv[2]).read().split()
if len(t) >= 4:
    j.update({"time_user_s": float(t[0]), "time_sys_s": float(t[1]), "time_wall_s": float(t[2]),
              "time_max_rss_mib": int(t[3]) / 1024})
j.update({"loadavg_at_start": float(sys.argv[3]), "budget_cpu_s": float(sys.argv[4]), "threads": int(sys.argv[5])})
print(json.dumps(j))
PY
    rm -f "$out" "$out.time"
  done
fi

# results.dat: the last run of each member (a member rerun replaces its earlier line).
python3 - "$here/results.jsonl" >"$here/results.dat" <<'PY'
import json, sys
last = {}
for line in open(sys.argv[1]):
    if line.strip():
        j = json.loads(line)
        last[j["states"]] = j
print("# states nonzeros_T peak_rss_mib cpu_to_5pct cpu_to_1pct lower upper rel_gap cpu_seconds budget memory_stop_cpu (-1: none)")
na = lambda v: -1 if v is None else v  # -1: not reached (gnuplot skips NaN rows altogether)
for n in sorted(last):
    j = last[n]
    if j.get("error"):
        print(f"{n} -1 -1 -1 -1 -1 -1 -1 -1 -1 -1")
        continue
    gap = (j["upper"] - j["lower"]) / abs(j["upper"])
    print(n, j["nonzeros_T"], round(j["peak_rss_mib"], 1), na(j["time_to_5pct_gap"]), na(j["time_to_1pct_gap"]),
          j["lower"], j["upper"], round(gap, 5), round(j["seconds"], 1), j["budget_cpu_s"],
          round(j["seconds"], 1) if j.get("stopped_by") == "memory" else -1)
PY
cd "$here" && gnuplot plot.gp
echo "run.sh: wrote $here/results.{jsonl,dat}, trace_*.dat, structured_{scaling,bounds}.{png,svg}" >&2
