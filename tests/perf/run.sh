#!/usr/bin/env bash
# Builds the release preset, runs every benchmark of tests/perf with
# repetitions, and writes BENCHMARKS.md at the repository root: one table of
# figure, value, baseline, ratio, target, met?, command (issue 11), then the
# system figures of tests/perf/mavlink_setpoints.sh, e2e_latency.sh,
# many_agents.sh, sector_scale.sh and step_vs_rvo2.sh (the simulator against
# RVO2 when ../shared/bench/rvo2 is there, and the step by part) when they are
# there, and a callgrind summary (top functions)
# for each figure that misses its target. The MAVLink codec's baseline is
# npm's node-mavlink (tests/perf/mavlink_node_rate.js), installed into
# DIR/mavlink-peer by tests/mavlink/peer/setup.sh when it is not there (its
# rows say "missing" when that fails).
#
#   tests/perf/run.sh [--build-dir DIR] [--quick] [--no-build] [--out FILE]
#
#   --build-dir DIR  build (preset release) and run from DIR (default build/release)
#   --quick          one repetition, short minimum times, no profiles (a smoke run)
#   --no-build       use the binaries already in DIR/bin
#   --out FILE       write the report here instead of BENCHMARKS.md
#
# Every DDS participant runs on deploy/cyclonedds/loopback.xml, domain 59.
# Progress goes to stderr. Exit 0 when the report is written (a target
# missed is a "no" in the table), 1 when a benchmark binary fails to run, 2
# for a usage error.
set -uo pipefail

usage() { sed -n '2,22p' "$0" | sed 's/^# \{0,1\}//'; }

root=$(cd "$(dirname "$0")/../.." && pwd)
build_dir=$root/build/release
quick=0
build=1
out=$root/BENCHMARKS.md
while [[ $# -gt 0 ]]; do
  case $1 in
    --build-dir) [[ $# -ge 2 ]] || { echo "run.sh: --build-dir needs a value" >&2; exit 2; }
                 build_dir=$(realpath -m "$2"); shift 2 ;;
    --quick) quick=1; shift ;;
    --no-build) build=0; shift ;;
    --out) [[ $# -ge 2 ]] || { echo "run.sh: --out needs a value" >&2; exit 2; }
           out=$(realpath -m "$2"); shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "run.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done

export CYCLONEDDS_URI=file://$root/deploy/cyclonedds/loopback.xml
export WELLCLEAR_TEST_DOMAIN=59
export CCACHE_BASEDIR=$root
bin=$build_dir/bin
work=$(mktemp -d /tmp/wellclear-perf.XXXXXX)
trap 'rm -rf "$work"' EXIT
started=$(date +%s)
log() { echo "[perf $(date -u +%H:%M:%S)] $*" >&2; }

benches=(avoidance_bench sim_bench monitor_bench tracking_bench agent_bench mavlink_bench
         feeds_bench history_bench record_bench)
if [[ $build -eq 1 ]]; then
  log "configuring $build_dir (preset release)"
  launcher=()
  command -v ccache >/dev/null &&
    launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  (cd "$root" && cmake --preset release -B "$build_dir" -DCMAKE_RUNTIME_OUTPUT_DIRECTORY="$bin" \
    "${launcher[@]}") > "$work/configure.log" 2>&1 ||
    { cat "$work/configure.log" >&2; echo "run.sh: configure failed" >&2; exit 1; }
  targets=("${benches[@]}" wellclear-agent wellclear-tracker wellclear-monitor wellclear-traffic
    wellclear-topic sector_model)
  # Not a pipe into grep -q: under pipefail its early exit fails the pipe.
  help=$(cmake --build "$build_dir" --target help 2>/dev/null)
  [[ $help == *" e2e_probe"* ]] && targets+=(e2e_probe)
  log "building ${targets[*]} (-j2)"
  cmake --build "$build_dir" -j2 --target "${targets[@]}" > "$work/build.log" 2>&1 ||
    { tail -40 "$work/build.log" >&2; echo "run.sh: build failed" >&2; exit 1; }
fi

if [[ $quick -eq 1 ]]; then
  bench_args=(--benchmark_repetitions=1 --benchmark_min_time=0.05)
else
  # Repetitions in random order: a value and its baseline are measured
  # interleaved, so a change in the machine's speed during the run (it does
  # change, by up to 1.5× here) falls on both.
  bench_args=(--benchmark_repetitions=3 --benchmark_report_aggregates_only=true
              --benchmark_min_time=0.5 --benchmark_enable_random_interleaving=true)
fi
failed=0
for b in "${benches[@]}"; do
  [[ -x $bin/$b ]] || { echo "run.sh: not built: $bin/$b" >&2; exit 1; }
  log "running $b ${bench_args[*]}"
  t0=$(date +%s)
  if ! "$bin/$b" --benchmark_format=json "${bench_args[@]}" > "$work/$b.json" 2> "$work/$b.err"; then
    tail -5 "$work/$b.err" >&2
    echo "run.sh: $b failed" >&2
    failed=1
  fi
  log "  $b done in $(( $(date +%s) - t0 )) s"
done

# node-mavlink's rate for the same two operations as mavlink_bench, the
# baseline of its rows: 3 runs of 2 s (1 of 1 s with --quick), one JSON line
# each in mavlink_node.jsonl; report.py takes the median. No node-mavlink
# (npm unreachable, no node): no lines, and the rows' baseline says missing.
: > "$work/mavlink_node.jsonl"
if [[ $quick -eq 1 ]]; then node_runs=1 node_seconds=1; else node_runs=3 node_seconds=2; fi
log "node-mavlink into $build_dir/mavlink-peer (tests/mavlink/peer/setup.sh)"
if bash "$root/tests/mavlink/peer/setup.sh" "$build_dir" > "$work/peer-setup.log" 2>&1; then
  log "running tests/perf/mavlink_node_rate.js, $node_runs × $node_seconds s"
  for _ in $(seq "$node_runs"); do
    node "$root/tests/perf/mavlink_node_rate.js" "$build_dir/mavlink-peer" "$node_seconds" \
      >> "$work/mavlink_node.jsonl" 2>> "$work/mavlink_node.err" ||
      { log "  mavlink_node_rate.js failed:"; tail -5 "$work/mavlink_node.err" >&2; }
  done
else
  log "  node-mavlink could not be installed: the MAVLink rows' baseline is missing"
  tail -5 "$work/peer-setup.log" >&2
fi

# The system figures of the end-to-end scripts: their rows, or a "missing"
# row when a script fails, so the rest of the table is kept. The setpoint
# stream first, while the machine is quietest (before 44 processes).
: > "$work/system.rows"
for s in mavlink_setpoints e2e_latency many_agents sector_scale step_vs_rvo2; do
  script=$root/tests/perf/$s.sh
  [[ -x $script ]] || { log "$s.sh not there: skipped"; continue; }
  log "running tests/perf/$s.sh --bin $bin"
  t0=$(date +%s)
  : > "$work/$s.rows"
  if "$script" --bin "$bin" --out "$work/$s.rows" > "$work/$s.log" 2>&1; then
    cat "$work/$s.rows" >> "$work/system.rows"
  else
    log "  $s.sh failed (exit $?); last lines:"
    tail -5 "$work/$s.log" >&2
    cat "$work/$s.rows" >> "$work/system.rows"
    echo "| $s.sh | missing: the script failed (exit code non-zero), see its log | — | — | — | — | \`tests/perf/$s.sh --bin $bin --out ROWS\` |" >> "$work/system.rows"
  fi
  [[ -s $work/$s.rows.notes ]] && { echo "**$s.sh.** $(cat "$work/$s.rows.notes")"; echo; } >> "$work/system.notes"
  log "  $s.sh done in $(( $(date +%s) - t0 )) s"
done

python3 "$root/tests/perf/report.py" --work "$work" --bin "$bin" --quick "$quick" \
  --root "$root" --started "$started" --out "$out" || exit 1
log "wrote $out ($(( $(date +%s) - started )) s in all)"
exit $failed
