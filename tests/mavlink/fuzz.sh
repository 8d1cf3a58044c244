#!/usr/bin/env bash
# Builds the MAVLink stream parser's libFuzzer target with clang (ASan +
# UBSan, any finding aborts), generates its seed corpus with the codec
# (make_seeds.cpp) and runs it for SECONDS (tests/tools/run_fuzzer.sh, as
# tests/feeds/fuzz.sh does).
#   tests/mavlink/fuzz.sh OUT_DIR [SECONDS]     (default 30 s)
# Exit 0 when the target found no crash, leak or undefined behaviour.
set -euo pipefail
src="$(cd "$(dirname "$0")/../.." && pwd)"
out="${1:?usage: fuzz.sh OUT_DIR [SECONDS]}"
seconds="${2:-30}"
target=mavlink
mkdir -p "$out"
rm -f "$out"/fuzz_*-crash-* "$out"/fuzz_*-leak-* "$out"/fuzz_*-timeout-*
flags=(-std=c++20 -O1 -g -fsanitize=address,undefined -fno-sanitize-recover=undefined
       -I"$src/libs/mavlink/include" -I"$src/tests/mavlink")
echo "== fuzz_$target: build"
clang++ "${flags[@]}" -fsanitize=fuzzer "$src/tests/mavlink/fuzz_$target.cpp" \
  "$src"/libs/mavlink/src/*.cpp -o "$out/fuzz_$target"
clang++ "${flags[@]}" "$src/tests/mavlink/make_seeds.cpp" "$src"/libs/mavlink/src/*.cpp \
  -o "$out/make_seeds"
seeds="$out/seeds_$target"
rm -rf "$seeds"
mkdir -p "$seeds"
"$out/make_seeds" "$seeds"
bash "$src/tests/tools/run_fuzzer.sh" "$out/fuzz_$target" "$seconds" "$out/corpus_$target" "$seeds"
echo "fuzz: no crash, leak or undefined behaviour"
