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
# 2. The step on 2 threads against 1 (wall time), 1,000 and 10,000 vehicles,
#    N rounds; target ≥ 1.8×, with the CPU time and the load average.
# 3. The step by part, 1,000 vehicles, under callgrind (instructions and
#    mispredicted branches per agent-step, self costs): the records
#    (clearances, separations, conflicts), the obstacles for the law
#    (candidate searches), the law, the world build (grids, combining), each
#    vehicle's own step, the rest. About 1 min.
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
    -h | --help) sed -n '2,23p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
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

# The step on 2 threads against 1 (BM_GeneratedStepThreads, wall time),
# interleaved, with the process's CPU time and the load average beside it.
for n in 1000 10000; do
  : > "$work/t1.$n" && : > "$work/t2.$n" && : > "$work/cpu2.$n"
  for r in $(seq "$rounds"); do
    "$bin_dir/sim_bench" --benchmark_filter="BM_GeneratedStepThreads/vehicles:$n/" \
      --benchmark_min_time=1 --benchmark_format=json 2>/dev/null > "$work/threads.json"
    jq -r '.benchmarks[] | select(.name | test("threads:1/")) | .real_time' "$work/threads.json" >> "$work/t1.$n"
    jq -r '.benchmarks[] | select(.name | test("threads:2/")) | .real_time' "$work/threads.json" >> "$work/t2.$n"
    jq -r '.benchmarks[] | select(.name | test("threads:2/")) | .cpu_time' "$work/threads.json" >> "$work/cpu2.$n"
    log "round $r, $n vehicles: 1 thread $(tail -1 "$work/t1.$n") ms, 2 threads $(tail -1 "$work/t2.$n") ms per step (wall)"
  done
  one=$(median < "$work/t1.$n") two=$(median < "$work/t2.$n") cpu=$(median < "$work/cpu2.$n")
  ratio=$(awk -v a="$one" -v b="$two" 'BEGIN { printf "%.2f", a / b }')
  met=$(awk -v r="$ratio" 'BEGIN { print (r >= 1.8 ? "yes" : "no") }')
  load=$(cut -d' ' -f1 /proc/loadavg)
  row "simulation, $n vehicles at 1 per ha, 2 threads vs 1 (wall time per step; CPU of both threads $(printf '%.2f' "$cpu") ms; load average $load; $rounds rounds, medians)" \
    "$(printf '%.2f' "$two") ms per step" "$(printf '%.2f' "$one") ms (1 thread)" "$ratio×" "≥ 1.8×" "$met" \
    "\`tests/perf/step_vs_rvo2.sh --bin $shown_bin --out ROWS\`"
done

# The step by part: the instructions and mispredicted branches of
# Simulator::Step only (callgrind collects inside it, with its branch
# predictor model), each function's own (self) cost summed over its source
# files (code inlined from a header is a line of its own), grouped by part,
# per agent-step (the benchmark's iterations x 1,000).
log "profiling BM_GeneratedStep/vehicles:1000 under callgrind (about 30 s)"
valgrind --tool=callgrind --branch-sim=yes --callgrind-out-file="$work/cg.out" \
  '--toggle-collect=wellclear::sim::Simulator::Step() ?clone .part.0?' "$bin_dir/sim_bench" \
  --benchmark_filter='BM_GeneratedStep/vehicles:1000/grid:1$' --benchmark_min_time=8 \
  --benchmark_format=json > "$work/cg.json" 2> "$work/cg.err"
agent_steps=$(jq -r '.benchmarks[0].iterations * 1000' "$work/cg.json")
callgrind_annotate --auto=no --threshold=100 --show=Ir,Bcm "$work/cg.out" > "$work/cg.txt" 2>/dev/null
python3 - "$work/cg.txt" "$agent_steps" "\`tests/perf/step_vs_rvo2.sh --bin $shown_bin --out ROWS\` (callgrind)" >> "$out" <<'PY'
import re, sys
text, agent_steps, command = open(sys.argv[1]).read(), int(sys.argv[2]), sys.argv[3]
parts = [  # (label, function-name pattern), the first that matches
    ("the records (Simulator::ObserveGrid, UpdateConflicts: nearest obstacle and vehicle at any distance, separations, conflicts)", r"wellclear::sim::Simulator::(Observe|UpdateConflicts)"),
    ("the obstacles for the law (Guidance::FillLawObstacles, PointGrid::CollectWithin)", r"wellclear::(guidance::Guidance::FillLawObstacles|PointGrid::CollectWithin|PointGrid::ForEachRowRun)"),
    ("the law (avoidance::ComputeCommand)", r"wellclear::avoidance::(ComputeCommand|LookAhead|Saturat)"),
    ("the world build (Simulator::BuildWorld, PointGrid::Build, World, combining)", r"wellclear::(sim::Simulator::BuildWorld|PointGrid::Build|guidance::World|avoidance::(CombineParallelObstacles|LabelParallelGroups)|PointGrid::ForEachNearPair)"),
    ("each vehicle's own step (Simulator::StepVehicle, Guidance::Step: route, mode, integration)", r"wellclear::(sim::Simulator::StepVehicle|guidance::Guidance::Step|avoidance::StepExact)"),
]
ir_of = [0] * (len(parts) + 1)
miss_of = [0] * (len(parts) + 1)
ir_total = miss_total = 0
for line in text.splitlines():
    m = re.match(r"\s*([\d,]+) \([ \d.]+%\)\s+(?:([\d,]+) \([ \d.]+%\)|\.)\s+(\S.*?):(\S.*)$", line)
    if not m or m.group(3) == "PROGRAM TOTALS":
        continue
    ir = int(m.group(1).replace(",", ""))
    miss = int(m.group(2).replace(",", "")) if m.group(2) else 0
    fn = m.group(4).split(" [")[0]
    ir_total += ir
    miss_total += miss
    for i, (_, pattern) in enumerate(parts):
        if re.search(pattern, fn):
            ir_of[i] += ir
            miss_of[i] += miss
            break
    else:
        ir_of[-1] += ir
        miss_of[-1] += miss
labels = [p[0] for p in parts] + ["the rest of the step (the obstacles' motion, copies)"]
for label, ir, miss in zip(labels, ir_of, miss_of):
    print(f"| step of 1,000 vehicles by part: {label} | {ir / agent_steps:.0f} instructions ({100 * ir / ir_total:.1f} %), {miss / agent_steps:.1f} mispredicted branches per agent-step | — | — | — | — | {command} |")
print(f"| step of 1,000 vehicles, all parts | {ir_total / agent_steps:.0f} instructions, {miss_total / agent_steps:.1f} mispredicted branches per agent-step | — | — | — | — | {command} |")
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
