#!/usr/bin/env bash
# Builds the readers' CDR decoder's libFuzzer target (tests/bus/fuzz_cdr.cpp)
# with clang (ASan + UBSan, any finding aborts) and runs it on its seed
# corpus (tests/bus/corpus/cdr: samples serialised by Cyclone) for SECONDS.
#   tests/bus/fuzz.sh OUT_DIR [SECONDS] [GENERATED_DIR]     (default 30 s)
# GENERATED_DIR holds idlc's wellclear.h (the build's libs/bus; by default
# found from OUT_DIR = BUILD/tests/bus/fuzz, as ctest passes it).
# Exit 0 when the target found no crash, leak or undefined behaviour.
set -euo pipefail
src="$(cd "$(dirname "$0")/../.." && pwd)"
out="${1:?usage: fuzz.sh OUT_DIR [SECONDS] [GENERATED_DIR]}"
seconds="${2:-30}"
mkdir -p "$out"
generated="${3:-$(cd "$out/../../.." && pwd)/libs/bus}"
[[ -f $generated/wellclear.h ]] ||
  { echo "fuzz.sh: no wellclear.h in '$generated' (pass the build's libs/bus)" >&2; exit 2; }
rm -f "$out"/fuzz_*-crash-* "$out"/fuzz_*-leak-* "$out"/fuzz_*-timeout-*
echo "== fuzz_cdr: build"
clang++ -std=c++20 -O1 -g -fno-sanitize-recover=undefined -fsanitize=fuzzer,address,undefined \
  -I"$src/libs/bus/include" -I"$src/libs/core/include" -I"$generated" -isystem /usr/include/eigen3 \
  "$src/tests/bus/fuzz_cdr.cpp" -o "$out/fuzz_cdr"
bash "$src/tests/tools/run_fuzzer.sh" "$out/fuzz_cdr" "$seconds" "$out/corpus_cdr" \
  "$src/tests/bus/corpus/cdr"
echo "fuzz: no crash, leak or undefined behaviour"
