#!/bin/bash
# The scenario's operator inside compose (what deploy/demo.sh does on one
# host): publishes each vehicle's route as a Mission (transient local, so
# that the monitor and its dashboard get it whenever they start) and keeps
# the writers until stopped. With WELLCLEAR_AGENTS=N only the first N
# vehicles, the ones whose agents fly.
#
#   wellclear-missions SCENARIO
set -euo pipefail
[[ $# -eq 1 && $1 != -h && $1 != --help ]] || { sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
scenario=$1
agents=${WELLCLEAR_AGENTS:-0}
[[ $agents =~ ^[0-9]+$ ]] || { echo "missions: WELLCLEAR_AGENTS='$agents': expected a whole number" >&2; exit 2; }

mapfile -t missions < <(wellclear-sim vehicles --missions "$scenario")
[[ ${#missions[@]} -gt 0 ]] || { echo "missions: $scenario has no vehicles" >&2; exit 2; }
[[ $agents -eq 0 || $agents -ge ${#missions[@]} ]] || missions=("${missions[@]:0:$agents}")

pids=()
stop() { kill -TERM "${pids[@]}" 2>/dev/null; wait "${pids[@]}" 2>/dev/null; exit 0; }
trap stop TERM INT
for m in "${missions[@]}"; do
  wellclear-topic --log-level warn pub mission --json "$m" --count 1 --linger -1 &
  pids+=($!)
done
echo "missions: ${#missions[@]} published from $scenario"
# Any publisher that ends on its own is an error: the container restarts.
wait -n "${pids[@]}"
echo "missions: a publisher ended" >&2
kill -TERM "${pids[@]}" 2>/dev/null
exit 1
