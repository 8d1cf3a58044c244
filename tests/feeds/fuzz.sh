#!/usr/bin/env bash
# Builds the feed parsers' libFuzzer targets with clang (ASan + UBSan, any
# finding aborts) and runs each on its seed corpus for SECONDS.
#   tests/feeds/fuzz.sh OUT_DIR [SECONDS]     (default 30 s per target)
# The default run gives each of the seven targets 12 s (tests/feeds/CMakeLists.txt;
# it was 20 s until the default run neared its 50 min budget).
# Exit 0 when no target found a crash, leak or undefined behaviour.
set -euo pipefail
src="$(cd "$(dirname "$0")/../.." && pwd)"
out="${1:?usage: fuzz.sh OUT_DIR [SECONDS]}"
seconds="${2:-30}"
mkdir -p "$out"
rm -f "$out"/fuzz_*-crash-* "$out"/fuzz_*-leak-* "$out"/fuzz_*-timeout-*
common=(-std=c++20 -O1 -g -fno-sanitize-recover=undefined
        -I"$src/libs/feeds/include" -I"$src/libs/core/include" -isystem /usr/include/eigen3)
# The library once (instrumented, no fuzzer main), then each target on it.
echo "== libs/feeds: build"
objects=()
for source in "$src"/libs/feeds/src/*.cpp; do
  object="$out/$(basename "${source%.cpp}").o"
  clang++ "${common[@]}" -fsanitize=fuzzer-no-link,address,undefined -c "$source" -o "$object"
  objects+=("$object")
done
for target in sbs aircraft_json beast mode_s gdl90 asterix remote_id; do
  echo "== fuzz_$target: build"
  clang++ "${common[@]}" -fsanitize=fuzzer,address,undefined "$src/tests/feeds/fuzz_$target.cpp" \
    "${objects[@]}" -o "$out/fuzz_$target"
  seeds="$src/tests/feeds/corpus/$target"
  [[ $target == aircraft_json ]] && seeds="$src/tests/feeds/corpus/json"
  bash "$src/tests/tools/run_fuzzer.sh" "$out/fuzz_$target" "$seconds" "$out/corpus_$target" "$seeds"
done
echo "fuzz: no crash, leak or undefined behaviour"
