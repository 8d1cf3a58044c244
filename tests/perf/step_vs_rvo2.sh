#!/usr/bin/env bash
# The offline simulator's step against RVO2 side by side, and where the step
# goes (issue 26).
#
#   step_vs_rvo2.sh --bin BIN_DIR --out ROWS_FILE [--rounds N] [--rvo2 DIR]
#
# 1. RVO2 (the reference ORCA library; a copy of its source with a driver
#    in ../shared/bench/rvo2 of the workplace, or --rvo2 DIR) is built with
#    g++ -O2 -DNDEBUG into a temporary folder — never into the project — and
#    run interleaved with sim_bench's BM_GeneratedStep at the same density
#    (one vehicle per hectare: 1,000 in a 3,162 m square, 10,000 in
#    10,000 m), N rounds each (default 3); the rows give the medians and the
#    ratio, target ours ≥ 2 × RVO2. Without the RVO2 folder those rows are
#    skipped (a clone of the project has none).
# 2. The step by part, 1,000 vehicles, under callgrind (instructions per
#    agent-step, inclusive): the records (Simulator::Observe: clearances,
#    separations, conflicts), the world build (grid and per-vehicle world),
#    the obstacles for the law (candidate walks, combining), the law, the
#    integration, the rest. About 1 min.
# Appends Markdown rows | figure | value | baseline | ratio | target | met? |
# command | to ROWS_FILE.
set -euo pipefail

name=step_vs_rvo2
bin_dir="" out="" rounds=3
rvo2_dir=$(cd "$(dirname "$0")/../.." && pwd)/../shared/bench/rvo2
while [[ $# -gt 0 ]]; do
  case "$1" in
    --bin) bin_dir=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    --rvo2) rvo2_dir=$2; shift 2 ;;
    -h | --help) sed -n '2,21p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "$name: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ -n $bin_dir && -n $out ]] || { echo "$name: --bin and --out are required (see --help)" >&2; exit 2; }
[[ $rounds =~ ^[1-9][0-9]*$ ]] || { echo "$name: --rounds: not a positive integer: '$rounds'" >&2; exit 2; }
[[ -x $bin_dir/sim_bench ]] || { echo "$name: not an executable: '$bin_dir/sim_bench'" >&2; exit 2; }
command -v jq >/dev/null || { echo "$name: needs jq" >&2; exit 1; }
# The command in the rows, with the binaries' folder as a reader of the
# repository types it.
root=$(cd "$(dirname "$0")/../.." && pwd)
shown_bin=$(realpath -m --relative-to="$root" "$bin_dir")

log() { echo "$name: $*" >&2; }
row() { printf '| %s | %s | %s | %s | %s | %s | %s |\n' "$@" >>"$out"; }
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2) }'; }
work=$(mktemp -d "/tmp/wellclear-$name.XXXXXX")
trap 'rm -rf "$work"' EXIT

# ours N: sim_bench's agent-steps per second (M) at N vehicles.
ours() {
  "$bin_dir/sim_bench" --benchmark_filter="BM_GeneratedStep/vehicles:$1/grid:1\$" \
    --benchmark_min_time=1 --benchmark_format=json 2>/dev/null |
    jq -r '.benchmarks[0].agent_steps / 1e6'
}

if [[ -d $rvo2_dir/src && -f $rvo2_dir/rvo_bench.cpp ]]; then
  log "building RVO2 from $rvo2_dir into $work"
  g++ -O2 -DNDEBUG -std=c++17 -I "$rvo2_dir/src" "$rvo2_dir/rvo_bench.cpp" "$rvo2_dir"/src/*.cc \
    -o "$work/rvo_bench"
  for case in "1000 3162 400" "10000 10000 40"; do
    read -r n side steps <<<"$case"
    : > "$work/ours.$n" && : > "$work/rvo2.$n"
    for r in $(seq "$rounds"); do
      "$work/rvo_bench" "$n" "$side" "$steps" | sed 's/.*: \([0-9.]*\) M.*/\1/' >> "$work/rvo2.$n"
      ours "$n" >> "$work/ours.$n"
      log "round $r, $n vehicles: RVO2 $(tail -1 "$work/rvo2.$n") M, ours $(tail -1 "$work/ours.$n") M agent-steps/s"
    done
    o=$(median < "$work/ours.$n") b=$(median < "$work/rvo2.$n")
    ratio=$(awk -v a="$o" -v b="$b" 'BEGIN { printf "%.2f", a / b }')
    met=$(awk -v r="$ratio" 'BEGIN { print (r >= 2 ? "yes" : "no") }')
    row "simulation, $n vehicles at 1 per ha, one thread, vs RVO2 (same density, $rounds rounds interleaved, medians)" \
      "$(printf '%.2f' "$o") M agent-steps/s" "$(printf '%.2f' "$b") M (RVO2)" "$ratio×" "≥ 2×" "$met" \
      "\`tests/perf/step_vs_rvo2.sh --bin $shown_bin --out ROWS\`"
  done
else
  log "no RVO2 at $rvo2_dir: the side-by-side rows are skipped"
fi

# The step by part: the instructions of Simulator::Step only (callgrind
# collects inside it), each function's own (self) cost summed over its source
# files (code inlined from a header is a line of its own), grouped by part,
# per agent-step (the benchmark's iterations x 1,000).
log "profiling BM_GeneratedStep/vehicles:1000 under callgrind (about 20 s)"
valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" \
  '--toggle-collect=wellclear::sim::Simulator::Step() ?clone .part.0?' "$bin_dir/sim_bench" \
  --benchmark_filter='BM_GeneratedStep/vehicles:1000/grid:1$' --benchmark_min_time=8 \
  --benchmark_format=json > "$work/cg.json" 2> "$work/cg.err"
agent_steps=$(jq -r '.benchmarks[0].iterations * 1000' "$work/cg.json")
callgrind_annotate --auto=no --threshold=100 "$work/cg.out" > "$work/cg.txt" 2>/dev/null
python3 - "$work/cg.txt" "$agent_steps" "\`tests/perf/step_vs_rvo2.sh --bin $shown_bin --out ROWS\` (callgrind)" >> "$out" <<'PY'
import re, sys
text, agent_steps, command = open(sys.argv[1]).read(), int(sys.argv[2]), sys.argv[3]
parts = [  # (label, function-name pattern), the first that matches
    ("the records (Simulator::Observe*: nearest obstacle and vehicle at any distance, separations, conflicts)", r"wellclear::sim::Simulator::Observe"),
    ("the obstacles for the law (Guidance::FillLawObstacles: candidate walks, combining)", r"wellclear::guidance::Guidance::FillLawObstacles"),
    ("the law (avoidance::ComputeCommand)", r"wellclear::avoidance::(ComputeCommand|LookAhead|Saturat)"),
    ("the world build (Simulator::BuildWorld, PointGrid::Build, World)", r"wellclear::(sim::Simulator::BuildWorld|PointGrid::Build|guidance::World)"),
    ("the integration (avoidance::StepExact)", r"wellclear::avoidance::StepExact"),
    ("libm's exp and expm1", r"(exp|expm1)[_a-z0-9]*$"),
]
costs = [0] * (len(parts) + 1)
total = 0
for line in text.splitlines():
    m = re.match(r"\s*([\d,]+) \([ \d.]+%\)\s+(\S.*?):(\S.*)$", line)
    if not m or m.group(2) == "PROGRAM TOTALS":
        continue
    ir, fn = int(m.group(1).replace(",", "")), m.group(3).split(" [")[0]
    total += ir
    for i, (_, pattern) in enumerate(parts):
        if re.search(pattern, fn):
            costs[i] += ir
            break
    else:
        costs[-1] += ir
labels = [p[0] for p in parts] + ["the rest of the step (guidance bookkeeping, modes, copies)"]
for label, c in zip(labels, costs):
    print(f"| step of 1,000 vehicles by part: {label} | {c / agent_steps:.0f} instructions per agent-step ({100 * c / total:.1f} %) | — | — | — | — | {command} |")
print(f"| step of 1,000 vehicles, all parts | {total / agent_steps:.0f} instructions per agent-step | — | — | — | — | {command} |")
PY
cat > "$out.notes" <<NOTES
The simulator against RVO2 (tests/perf/step_vs_rvo2.sh): RVO2 is the reference ORCA library,
built with g++ -O2 from the workplace's copy (../shared/bench/rvo2, never part of the project; a
clone without it has no such rows) and run in its own process, interleaved round by round with
sim_bench's BM_GeneratedStep at the same density (one vehicle per hectare; on our side also one
obstacle per 10 vehicles); the ratio is of the medians. The rows by part count the instructions
of Simulator::Step only (callgrind collecting inside it), each function's self cost grouped by
part: the largest is what to make cheaper first.
NOTES
log "rows appended to $out"
