#!/usr/bin/env bash
# Runs one libFuzzer binary built by a tests/*/fuzz.sh for SECONDS on CORPUS
# (grown) and SEEDS (read), halting on the first UBSan report. Prints the
# executed-units line; on a crash, leak, timeout or UB prints the log's tail
# and the reproducer and exits 1.
#   tests/tools/run_fuzzer.sh BINARY SECONDS CORPUS SEEDS
set -euo pipefail
binary="${1:?usage: run_fuzzer.sh BINARY SECONDS CORPUS SEEDS}"
seconds="${2:?}"
corpus="${3:?}"
seeds="${4:?}"
name="$(basename "$binary")"
mkdir -p "$corpus"
echo "== $name: ${seconds} s from $(ls "$seeds" | wc -l) seeds"
log="$binary.log"
rc=0
UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  "$binary" -max_total_time="$seconds" -max_len=4096 -rss_limit_mb=2048 \
    -artifact_prefix="$binary-" -print_final_stats=1 "$corpus" "$seeds" > "$log" 2>&1 || rc=$?
grep -E "^stat::number_of_executed_units|^#[0-9]+ +DONE" "$log" || true
# A finding makes libFuzzer exit non-zero and write a reproducer.
if [[ $rc -ne 0 ]] || compgen -G "$binary-*" > /dev/null; then
  tail -n 40 "$log"
  echo "$name: FOUND A PROBLEM (exit $rc), reproducer: $(ls "$binary"-* 2>/dev/null)"
  exit 1
fi
