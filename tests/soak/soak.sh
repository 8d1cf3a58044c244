#!/usr/bin/env bash
# Soak test (ctest label soak, not in the default run): the demo on the soak
# airspace (deploy/scenarios/soak.textproto: the demo's vehicles flying their
# routes back and forth) for a bounded time, then four verdicts:
#   - memory: the RSS of every process grows by at most 10 % from the end of
#     the warm-up to the end (medians of three samples, one sample per 10 s).
#     The warm-up is long (300 s): every DDS process, even an idle publisher,
#     grows by about 1 MB over its first five minutes (Cyclone's and the
#     allocator's pools), then stays flat;
#   - reliable topics: every Mission published reached the recorder, and the
#     recorder and a second subscriber (the demo's echo of wellclear/conflict)
#     hold the same ConflictAlert lifecycle events (pair, level, since_ns) up
#     to the last check (a refresh may be replaced by the next sample of its
#     pair: keep-last-1);
#   - no alert stuck: no alert of the monitor lasted longer than --max-alert-s;
#   - the demo's own: every vehicle arrived, no CONFLICT or COLLISION sample.
# Stops by itself; exits non-zero when a verdict fails.
#
#   tests/soak/soak.sh [--minutes 10] [--warmup-s 300] [--max-alert-s 120]
#                      [--domain 64] [--http-port 8090] [--run-dir DIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD

minutes=10 warmup=300 max_alert=120 domain=64 http_port=8090 run_dir=""
usage() { sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; }
need() { [[ $# -ge 2 ]] || { echo "soak: $1 needs a value" >&2; exit 2; }; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --minutes) need "$@"; minutes=$2; shift 2 ;;
    --warmup-s) need "$@"; warmup=$2; shift 2 ;;
    --max-alert-s) need "$@"; max_alert=$2; shift 2 ;;
    --domain) need "$@"; domain=$2; shift 2 ;;
    --http-port) need "$@"; http_port=$2; shift 2 ;;
    --run-dir) need "$@"; run_dir=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "soak: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
for n in "$minutes" "$warmup" "$max_alert"; do
  [[ $n =~ ^[0-9]+$ ]] || { echo "soak: '$n' is not a whole number" >&2; exit 2; }
done
duration=$((minutes * 60))
(( duration > warmup + 60 )) || { echo "soak: --minutes must leave a minute after the warm-up" >&2; exit 2; }
run_dir=${run_dir:-runs/soak-$(date +%Y%m%d-%H%M%S)}
mkdir -p "$run_dir"
run_dir=$(cd "$run_dir" && pwd)
export CYCLONEDDS_URI="file://$root/deploy/cyclonedds/loopback.xml"

echo "soak: $minutes min of deploy/demo.sh on deploy/scenarios/soak.textproto, domain $domain; run in $run_dir"
bash deploy/demo.sh --scenario deploy/scenarios/soak.textproto --duration "$duration" --headless \
  --domain "$domain" --http-port "$http_port" --run-dir "$run_dir" >"$run_dir/demo.out" 2>&1 &
demo=$!
trap 'kill -TERM $demo 2>/dev/null || true; wait $demo 2>/dev/null || true' EXIT

# The demo builds first (once); its services start when it prints the run folder.
until grep -q "demo: logs and recording in" "$run_dir/demo.out" 2>/dev/null; do
  kill -0 $demo 2>/dev/null || { cat "$run_dir/demo.out" >&2; echo "soak: the demo ended before it started" >&2; exit 1; }
  sleep 1
done
start=$(date +%s)
echo "soak: services up; sampling RSS every 10 s (warm-up $warmup s)"

# rss.tsv: elapsed seconds, pid, name, VmRSS in kB — every child of demo.sh.
: >"$run_dir/rss.tsv"
last_check_ns=0
while kill -0 $demo 2>/dev/null; do
  elapsed=$(( $(date +%s) - start ))
  for pid in $(ps -o pid= --ppid $demo); do
    [[ -r /proc/$pid/status ]] || continue
    name=$(tr '\0' ' ' </proc/$pid/cmdline 2>/dev/null | awk '{n=$1; sub(".*/", "", n); for (i=2;i<=NF;i++) if ($i=="--id" || $i=="echo" || $i=="pub") {n=n"-"$(i+1)}; print n}')
    rss=$(awk '/^VmRSS/ {print $2}' /proc/$pid/status 2>/dev/null || true)
    [[ -n $name && -n $rss && $name != tail* && $name != sleep* ]] && printf '%s\t%s\t%s\t%s\n' "$elapsed" "$pid" "$name" "$rss" >>"$run_dir/rss.tsv"
  done
  # Both subscribers are alive at this instant: the sample comparison stops here.
  (( elapsed < duration - 5 )) && last_check_ns=$(date +%s%N)
  (( elapsed % 60 < 10 )) && echo "soak: $elapsed s of $duration s"
  sleep 10
done
trap - EXIT
demo_rc=0
wait $demo || demo_rc=$?
tail -n 1 "$run_dir/demo.out"

failed=0
# 1. Memory.
echo "soak: RSS (kB) after warm-up → end, per process:"
if ! awk -F'\t' -v warm="$warmup" '
    function med(p, from,   a, b, c, t) {
      a = v[p, from] + 0; b = v[p, from + 1] + 0; c = v[p, from + 2] + 0
      if (a > b) { t = a; a = b; b = t }
      if (b > c) { t = b; b = c; c = t }
      if (a > b) { t = a; a = b; b = t }
      return b
    }
    $1 >= warm && $3 ~ /^wellclear-/ { n[$2]++; v[$2, n[$2]] = $4; name[$2] = $3 }
    END {
      bad = 0
      for (p in n) {
        if (n[p] < 6) continue
        first = med(p, 1); last = med(p, n[p] - 2); growth = (last - first) / first * 100
        printf "  %-28s %8d -> %8d kB  %+5.1f %%%s\n", name[p], first, last, growth, (growth > 10 ? "  GROWS" : "")
        if (growth > 10) bad = 1
      }
      exit bad
    }' "$run_dir/rss.tsv"; then
  echo "soak: FAIL memory: a process grew by more than 10 %"; failed=1
fi

# 2. Reliable topics.
recorded=$(mktemp)
"$root/build/release/bin/wellclear-replay" --print "$run_dir/demo.wcr" >"$recorded"
# A ConflictAlert lifecycle event is (pair, level, since_ns): refreshes of one
# level repeat it. The topic is reliable keep-last-1 per pair, so a refresh
# may be replaced by the next sample of its pair before a reader takes it;
# an event never may. Compared up to the last check, when both were alive.
events() {
  grep -o '"first_id":"[^"]*","second_id":"[^"]*","level":"[A-Z]*".*"since_ns":[0-9]*' |
    sed 's/^"first_id":"\([^"]*\)","second_id":"\([^"]*\)","level":"\([A-Z]*\)".*"since_ns":\([0-9]*\)$/\1 \2 \3 \4/' |
    awk -v cut="$last_check_ns" '$4 <= cut' | sort -u
}
missions_published=$(ls "$run_dir"/mission-*.log | wc -l)
missions_recorded=$(grep -c '"topic":"wellclear/mission"' "$recorded" || true)
grep '"topic":"wellclear/conflict"' "$recorded" | events >"$run_dir/events.recorded"
events <"$run_dir/conflicts.log" >"$run_dir/events.echoed"
conflict_recorded=$(wc -l <"$run_dir/events.recorded")
conflict_echoed=$(wc -l <"$run_dir/events.echoed")
rm -f "$recorded"
echo "soak: missions published $missions_published, recorded $missions_recorded;" \
  "ConflictAlert lifecycle events recorded $conflict_recorded, echoed $conflict_echoed"
if (( missions_recorded != missions_published || conflict_echoed == 0 )) ||
   ! diff "$run_dir/events.recorded" "$run_dir/events.echoed" >/dev/null; then
  echo "soak: FAIL reliable topics: missions or alert events differ between subscribers"; failed=1
fi

# 3. No alert stuck.
longest=$(grep -o 'alert end .* after [0-9.]* s' "$run_dir/monitor.log" | awk '{print $(NF-1)}' | sort -g | tail -n 1)
open=$(( $(grep -c 'alert begin' "$run_dir/monitor.log" || true) - $(grep -c 'alert end' "$run_dir/monitor.log" || true) ))
echo "soak: alerts begun $(grep -c 'alert begin' "$run_dir/monitor.log" || true), longest ${longest:-0} s, open at the end $open"
if awk -v l="${longest:-0}" -v m="$max_alert" 'BEGIN { exit !(l > m) }'; then
  echo "soak: FAIL an alert lasted ${longest} s (> $max_alert s)"; failed=1
fi

(( demo_rc == 0 )) || { echo "soak: FAIL the demo's verdict (exit $demo_rc)"; failed=1; }
(( failed == 0 )) && echo "soak: PASS after $minutes min; logs in $run_dir"
exit $failed
