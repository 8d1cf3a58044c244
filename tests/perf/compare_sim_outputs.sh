#!/usr/bin/env bash
# Compares what two wellclear-sim binaries write, byte for byte: for every
# deploy/scenarios file the summary JSON, the CSV and both SVGs; a generated
# airspace; three Monte Carlo batches (their wall_time_s left out). For a
# refactoring that must not change behaviour (issue 17): build the old
# commit in a worktree, then
#   tests/perf/compare_sim_outputs.sh OLD_BIN_DIR NEW_BIN_DIR OUT_DIR
# Exits 1 when anything differs. Takes ~6 min on the 2-core machine.
set -uo pipefail
[[ $# -eq 3 ]] || { sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }
old=$1 new=$2 out=$3
cd "$(dirname "$0")/../.."
mkdir -p "$out/old" "$out/new"
run_side() {  # run_side SIDE BIN_DIR
  local side=$1 sim=$2/wellclear-sim f n
  for f in deploy/scenarios/*.textproto; do
    n=$(basename "$f" .textproto)
    echo "  $side: $n" >&2
    "$sim" run "$f" --summary-json "$out/$side/$n.json" --csv "$out/$side/$n.csv" \
      --trajectory-svg "$out/$side/$n.traj.svg" --distance-svg "$out/$side/$n.dist.svg" \
      >/dev/null 2>&1 || echo "$side $n: exit $?"
  done
  "$sim" run --generate vehicles=300,area=2000,obstacles=40,duration=60 \
    --summary-json "$out/$side/gen300.json" --csv "$out/$side/gen300.csv" >/dev/null 2>&1
  "$sim" batch --encounters 2000 --seed 3 --json "$out/$side/batch.json" >/dev/null 2>&1
  "$sim" batch --encounters 2000 --seed 4 --latency-ms 200 --noise-m 2 \
    --json "$out/$side/batch_noise.json" >/dev/null 2>&1
  "$sim" batch --encounters 2000 --seed 5 --latency-ms 200 --latency-compensation \
    --json "$out/$side/batch_comp.json" >/dev/null 2>&1
}
run_side old "$old"
run_side new "$new"
fail=0
for f in "$out"/old/*; do
  b=$(basename "$f")
  if cmp -s <(grep -v '"wall_time_s"' "$f") <(grep -v '"wall_time_s"' "$out/new/$b"); then
    echo "same  $b"
  else
    echo "DIFF  $b"
    fail=1
  fi
done
exit $fail
