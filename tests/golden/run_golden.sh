#!/usr/bin/env bash
# One golden case: run_golden.sh IPOMDPC CASE_DIR BENCHMARKS_DIR SOURCE_DIR [REPLAY...] [--update]
#
# CASE_DIR/args (sourced; ${BENCHMARKS} and ${SOURCE} are set):
#   model=<path>        the model (relative paths are relative to CASE_DIR)
#   options="..."       extra `ipomdpc compile` options
#   formats="cpp c ..." outputs compared byte for byte with expected.{hpp,h,json,dot}
#   expect=error        a diagnostics case: stderr compared with expected.stderr, non-zero exit,
#                       and no output file written
#   dumps="ast ir ..."  stages whose canonical text (`compile ... --dump=STAGE`) is compared with
#                       expected.STAGE. A text over 1 MiB is pinned by its head (the lines before
#                       its first line "start") and a last line "sha256 HEX bytes N" instead.
# For each REPLAY program (built from the golden headers), the compiler's own replay trace
# (--trace: observations sampled from the model, actions from its policy graph) is replayed
# and must give the same actions. With --update (or IPOMDPC_UPDATE_GOLDENS=1) the expected
# files are rewritten instead of compared.
set -uo pipefail
ipomdpc=$1 case_dir=$2 BENCHMARKS=$3 SOURCE=$4
shift 4
update=${IPOMDPC_UPDATE_GOLDENS:-0}
replays=()
for a in "$@"; do
  if [ "$a" = --update ]; then update=1; else replays+=("$a"); fi
done
model="" options="" formats="cpp" expect="ok" dumps=""
# shellcheck disable=SC1091
source "$case_dir/args"
cd "$case_dir" || exit 1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
ext_of() { case $1 in cpp) echo hpp ;; c) echo h ;; *) echo "$1" ;; esac; }

if [ "$expect" = error ]; then
  # shellcheck disable=SC2086
  "$ipomdpc" compile "$model" -o "$tmp/out" $options 2>"$tmp/stderr"
  rc=$?
  if [ $rc -eq 0 ]; then echo "golden: expected a failure, got exit 0" >&2; fail=1; fi
  if [ -e "$tmp/out" ]; then echo "golden: an output file was written despite the error" >&2; fail=1; fi
  if [ "$update" = 1 ]; then
    cp "$tmp/stderr" expected.stderr
  elif ! diff -u expected.stderr "$tmp/stderr"; then
    echo "golden: $case_dir/expected.stderr is out of date (scripts/update-golden)" >&2
    fail=1
  fi
  exit $fail
fi

# The --dump texts.
for stage in $dumps; do
  # shellcheck disable=SC2086
  if ! "$ipomdpc" compile "$model" -q $options --dump="$stage" >"$tmp/dump.$stage" 2>"$tmp/dump.err"; then
    cat "$tmp/dump.err" >&2
    echo "golden: ipomdpc compile --dump=$stage failed" >&2
    exit 1
  fi
  bytes=$(wc -c <"$tmp/dump.$stage")
  if [ "$bytes" -gt 1048576 ]; then
    { sed '/^start$/,$d' "$tmp/dump.$stage"; echo "sha256 $(sha256sum <"$tmp/dump.$stage" | cut -d' ' -f1) bytes $bytes"; } \
      >"$tmp/dump.$stage.pinned"
    mv "$tmp/dump.$stage.pinned" "$tmp/dump.$stage"
  fi
  if [ "$update" = 1 ]; then
    cp "$tmp/dump.$stage" "expected.$stage"
  elif ! cmp -s "expected.$stage" "$tmp/dump.$stage"; then
    diff -u "expected.$stage" "$tmp/dump.$stage" | head -40
    echo "golden: $case_dir/expected.$stage is out of date (scripts/update-golden)" >&2
    fail=1
  fi
done

first=1
for f in $formats; do
  ext=$(ext_of "$f")
  trace_args=()
  [ $first = 1 ] && trace_args=(--trace "$tmp/trace")
  # shellcheck disable=SC2086
  if ! "$ipomdpc" compile "$model" -q --format "$f" -o "$tmp/out.$ext" "${trace_args[@]}" $options; then
    echo "golden: ipomdpc compile failed for format $f" >&2
    exit 1
  fi
  first=0
  if [ "$update" = 1 ]; then
    cp "$tmp/out.$ext" "expected.$ext"
    continue
  fi
  if ! cmp -s "expected.$ext" "$tmp/out.$ext"; then
    diff -u "expected.$ext" "$tmp/out.$ext" | head -40
    echo "golden: $case_dir/expected.$ext is out of date (scripts/update-golden)" >&2
    fail=1
  fi
done
[ "$update" = 1 ] && exit 0

# The user-facing check on the same golden: exact for tables, tolerant for values.
ext=$(ext_of "${formats%% *}")
# shellcheck disable=SC2086
"$ipomdpc" compile "$model" -q --format "${formats%% *}" --check "expected.$ext" $options || fail=1

for r in "${replays[@]}"; do
  if ! "$r" "$tmp/trace"; then
    echo "golden: $(basename "$r") does not reproduce the compiler's actions" >&2
    fail=1
  fi
done
exit $fail
