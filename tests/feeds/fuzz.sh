#!/usr/bin/env bash
# Builds the feed parsers' libFuzzer targets with clang (ASan + UBSan, any
# finding aborts) and runs each on its seed corpus for SECONDS.
#   tests/feeds/fuzz.sh OUT_DIR [SECONDS]     (default 30 s per target)
# Exit 0 when no target found a crash, leak or undefined behaviour.
set -euo pipefail
src="$(cd "$(dirname "$0")/../.." && pwd)"
out="${1:?usage: fuzz.sh OUT_DIR [SECONDS]}"
seconds="${2:-30}"
mkdir -p "$out"
rm -f "$out"/fuzz_*-crash-* "$out"/fuzz_*-leak-* "$out"/fuzz_*-timeout-*
flags=(-std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
       -I"$src/libs/feeds/include" -I"$src/libs/core/include" -isystem /usr/include/eigen3)
for target in sbs aircraft_json; do
  echo "== fuzz_$target: build"
  clang++ "${flags[@]}" "$src/tests/feeds/fuzz_$target.cpp" "$src"/libs/feeds/src/*.cpp \
    -o "$out/fuzz_$target"
  corpus="$out/corpus_$target"
  mkdir -p "$corpus"
  seeds="$src/tests/feeds/corpus/${target%%_*}"
  [[ $target == aircraft_json ]] && seeds="$src/tests/feeds/corpus/json"
  echo "== fuzz_$target: ${seconds} s from $(ls "$seeds" | wc -l) seeds"
  log="$out/fuzz_$target.log"
  rc=0
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    "$out/fuzz_$target" -max_total_time="$seconds" -max_len=4096 -rss_limit_mb=2048 \
      -artifact_prefix="$out/fuzz_$target-" -print_final_stats=1 "$corpus" "$seeds" > "$log" 2>&1 || rc=$?
  grep -E "^stat::number_of_executed_units|^#[0-9]+ +DONE" "$log" || true
  # A finding makes libFuzzer exit non-zero and write a reproducer.
  if [[ $rc -ne 0 ]] || compgen -G "$out/fuzz_$target-*" > /dev/null; then
    tail -n 40 "$log"
    echo "fuzz_$target: FOUND A PROBLEM (exit $rc), reproducer: $(ls "$out/fuzz_$target"-* 2>/dev/null)"
    exit 1
  fi
done
echo "fuzz: no crash, leak or undefined behaviour"
