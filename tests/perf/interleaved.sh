#!/usr/bin/env bash
# Old against new build of one benchmark binary, run alternately ROUNDS times
# each (this VM's speed drifts by up to 1.5x within minutes: only ratios taken
# side by side mean anything); prints each benchmark's median CPU time and
# new/old.
#   tests/perf/interleaved.sh OLD_BIN_DIR NEW_BIN_DIR BENCH FILTER [ROUNDS=5]
# e.g. tests/perf/interleaved.sh /tmp/old/build/ci/bin build/ci/bin sim_bench 'BM_SuperConflict/vehicles:41/grid:1'
set -euo pipefail
[[ $# -ge 4 ]] || { sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }
old=$1 new=$2 bench=$3 filter=$4 rounds=${5:-5}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export CYCLONEDDS_URI="file://$(cd "$(dirname "$0")/../.." && pwd)/deploy/cyclonedds/loopback.xml"
for r in $(seq "$rounds"); do
  for side in old new; do
    bin=$old; [[ $side == new ]] && bin=$new
    "$bin/$bench" --benchmark_filter="$filter" --benchmark_min_time=0.3 \
      --benchmark_format=json >"$tmp/$side.$r.json" 2>/dev/null
  done
done
python3 - "$tmp" "$rounds" <<'PY'
import json, statistics, sys
tmp, rounds = sys.argv[1], int(sys.argv[2])
res = {}
for side in ("old", "new"):
    for r in range(1, rounds + 1):
        for b in json.load(open(f"{tmp}/{side}.{r}.json"))["benchmarks"]:
            res.setdefault(b["name"], {}).setdefault(side, []).append(b["cpu_time"])
print(f"{'benchmark':58} {'old cpu':>12} {'new cpu':>12} {'new/old':>8}")
for name, d in res.items():
    o, n = statistics.median(d["old"]), statistics.median(d["new"])
    print(f"{name:58} {o:12.4g} {n:12.4g} {n / o:8.3f}")
PY
