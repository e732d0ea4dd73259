#!/usr/bin/env bash
# "First policy in five minutes" (README.md and docs/cli.md copy their commands from here; the
# firstrun test checks that they do): write a model, check it, solve it, compile it, include the
# header and step it. Run by CTest as firstrun_first_policy:
#   first_policy.sh IPOMDPC SOURCE_DIR
# The commands run in a fresh folder with `build/ipomdpc` and `runtime/include` linked in, as in
# a checkout after scripts/build.
set -euo pipefail
ipomdpc=$1 source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/build"
ln -s "$ipomdpc" "$work/build/ipomdpc"
ln -s "$source_dir/runtime" "$work/runtime"
cp "$source_dir/tests/firstrun/fatigue.ipomdp" "$source_dir/tests/firstrun/robot.cpp" "$work/"
cd "$work"

# 1. check the model: sizes, discount, rewards, the model hash
build/ipomdpc check fatigue.ipomdp
# 2. solve it: the default solver (sarsop) within the default budget (60 s), a certified value
build/ipomdpc solve fatigue.ipomdp
# 3. compile the policy into a header (exit 0 only for a complete run)
build/ipomdpc compile fatigue.ipomdp -o fatigue.hpp
# 4. include the header, step the policy once per observation
c++ -std=c++17 -I runtime/include robot.cpp -o robot && ./robot

# What the steps must have given (not part of the walkthrough).
grep -q '^//   run:             complete' fatigue.hpp
grep -q '^//   certified value: [0-9]' fatigue.hpp
./robot | grep -q '^start: '
echo "first_policy: ok"
