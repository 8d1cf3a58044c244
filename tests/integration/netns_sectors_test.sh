#!/usr/bin/env bash
# Airspace sectors across hosts that are really separate (issue 23): four
# network namespaces on one bridge, each a "host" owning a quadrant of 5 x 5
# cells of 40 m around the origin, with its own tracker shard and monitor
# shard (wellclear-tracker/-monitor --sectors), DDS over
# deploy/cyclonedds/netns.xml (unicast peers, no multicast).
#
#   host "sw" 10.77.0.1  cells -5..-1 x -5..-1, and agent uav1 (sectors on)
#   host "se" 10.77.0.2  cells  0..4  x -5..-1, and wellclear-topic echo conflict
#   host "nw" 10.77.0.3  cells -5..-1 x  0..4,  and wellclear-traffic (the radar)
#   host "ne" 10.77.0.4  cells  0..4  x  0..4
#
# uav1 flies the paper's converging encounter from (-30, 0) to (30, 0) —
# along the border of the south and north hosts, from the west hosts' cells
# into the east ones' — while the obstacle comes down the border x = 0. As
# the encounter begins, host "ne"'s link goes down for 5 s. Checked: the
# vehicle arrives and keeps clear (the true clearance from the monitors'
# truth), the processes of the other hosts keep running, every alert sample
# (from all shards) stays below CONFLICT (but uav1's own returns from the
# rejoined host's tracker: below), and every alert the other hosts'
# shards ended reached the bus as CLEAR. Needs root; the namespaces come and
# go with netns_lib.sh.
#
#   netns_sectors_test.sh --agent EXE --traffic EXE --tracker EXE --monitor EXE
#                         --topic EXE [--source-dir DIR]
set -euo pipefail
test_name=netns_sectors_test usage_lines=2,25
# shellcheck source=tests/integration/netns_lib.sh
source "$(dirname "$0")/netns_lib.sh"
netns_parse_args "$@"
readonly link_down_s=5
readonly sectors='sectors { side_m: 40 reach_m: 30 }'
declare -A block=([sw]='-5:-1,-5:-1' [se]='0:4,-5:-1' [nw]='-5:-1,0:4' [ne]='0:4,0:4')

netns_up sw=10.77.0.1 se=10.77.0.2 nw=10.77.0.3 ne=10.77.0.4

# Every host: a tracker shard on the radar's plots and a monitor shard (its
# dashboard on that host's own 127.0.0.1:8080).
for host in sw se nw ne; do
  printf 'service_id: "tracker-%s"\nplot_sensors: "radar1"\n%s\n' "$host" "$sectors" \
    >"$work/tracker-$host.textproto"
  printf 'service_id: "monitor-%s"\nlook_ahead_s: 3\n%s\n' "$host" "$sectors" \
    >"$work/monitor-$host.textproto"
  start "$host" "tracker-$host" "$tracker_exe" --config "$work/tracker-$host.textproto" \
    --sectors "${block[$host]}"
  start "$host" "monitor-$host" "$monitor_exe" --config "$work/monitor-$host.textproto" \
    --sectors "${block[$host]}" --http-port 8080
done
start se conflicts "$topic_exe" --log-level warn echo conflict
sed 's/^require_surveillance: false/require_surveillance: true/' \
  "$source_dir/deploy/configs/agent.textproto" >"$work/agent.textproto"
echo "$sectors" >>"$work/agent.textproto"
start sw agent "$agent_exe" --config "$work/agent.textproto" --id uav1 --start -30,0 --route 30,0
cat >"$work/traffic.textproto" <<CONF
scenario: "$source_dir/deploy/scenarios/paper_converging.textproto"
seed: 6
radars { sensor_id: "radar1" site { x: 0 y: 0 } range_m: 2000 update_period_s: 0.1
  position_sigma_m: 2 detection_probability: 0.9 false_plots_per_scan: 3 latency_s: 0.05 }
$sectors
CONF
for host in sw se nw ne; do
  wait_for_line "$work/monitor-$host.log" 'dashboard: http' 20 "monitor-$host's dashboard"
done
wait_for_line "$work/agent.log" 'sectors of 40 m' 20 "the agent up (with sectors)"
start nw traffic "$traffic_exe" --config "$work/traffic.textproto"

# The monitor's snapshot on HOST.
snapshot() { ip netns exec "${ns[$1]}" curl -fsS -m 2 http://127.0.0.1:8080/api/snapshot 2>/dev/null; }

# ---- across the hosts: the tracker shards' heartbeat at the agent
wait_for_line "$work/agent.log" 'mode EN_ROUTE' 20 "EN_ROUTE (a tracker's heartbeat at the agent)"
log "uav1 EN_ROUTE on sw: a tracker shard's heartbeat crossed the bridge"

# ---- host ne's link goes down for 5 s as the encounter begins
sleep 1
link ne down
down_ms=$(now_ms)
log "host ne's link down"
while [[ $(($(now_ms) - down_ms)) -lt $((link_down_s * 1000)) ]]; do sleep 0.2; done
link ne up
up_ms=$(now_ms)
log "host ne's link up after $((up_ms - down_ms)) ms"

wait_for_line "$work/agent.log" 'mode ARRIVED' 40 "uav1 ARRIVED"
sleep 3  # the last alert's END (hold 1 s) and a snapshot
for name in tracker-sw tracker-se tracker-nw monitor-sw monitor-se monitor-nw traffic agent; do
  kill -0 "${pid_of[$name]}" 2>/dev/null || fail "$name exited"
done

# The true clearance of uav1 from the obstacle, as the sw monitor (it reads
# uav1's cells and the truth) saw it over the run.
clearance=$(snapshot sw | jq -r '.vehicles[] | select(.vehicle_id == "uav1") | .min_true_clearance_m')
[[ $clearance =~ ^-?[0-9.]+$ ]] || fail "no true clearance of uav1 at monitor-sw: '$clearance'"
awk -v c="$clearance" 'BEGIN { exit !(c > 4.0) }' ||
  fail "uav1's smallest true clearance $clearance m (r_s 5 m: more than 4 m expected)"

# Every alert sample of every shard (the echo on se): none at CONFLICT or
# COLLISION. Each alert the shards of the connected hosts ended (their "alert
# end" lines) reached the bus as CLEAR. (Those monitor-ne owned it ended on
# its own during the cut, its view stale; that END never reached the others:
# it was disposed before the link returned. A dead shard's block has no
# monitor: shards do not take over each other's blocks.)
#
# One exception, a known limit (docs/sectors.md, "A shard that rejoins"): the
# cut host's tracker finds the radar's host again before uav1's (discovery's
# order), and until uav1's states reach it, it publishes uav1's own radar
# returns as a track on top of uav1, which the monitors pair with uav1 —
# COLLISION. Such a sample is let through when its track is tracker-ne's,
# within 2 m of uav1, in the 3 s after the link returned: the obstacle
# (r 10 m) never came closer than the true clearance checked above (> 4 m,
# so more than 14.5 m between the centres), so a track within 2 m is uav1.
levels=$(jq -r '.level' "$work/conflicts.out" | sort | uniq -c | paste -sd' ')
# (jq -s: a plain `jq -e 'select(...)'` answers for the last line only.)
own_return='(.first_id | startswith("tracker-ne/")) and .second_id == "uav1" and .distance_m < 2
  and .stamp_ns >= $up and .stamp_ns <= $up + 3000000000'
alarming='.level == "CONFLICT" or .level == "COLLISION"'
up_ns=$((up_ms * 1000000))
jq -s -e --argjson up "$up_ns" "any(.[]; ($alarming) and (($own_return) | not))" \
  "$work/conflicts.out" >/dev/null && fail "a CONFLICT or COLLISION sample: $levels"
own_returns=$(jq -s -r --argjson up "$up_ns" \
  "[.[] | select(($alarming) and ($own_return)) | .first_id] | unique | join(\" \")" \
  "$work/conflicts.out")
mapfile -t ended < <(grep -h -o 'alert end [^ ]*' "$work"/monitor-{sw,se,nw}.log | awk '{ print $3 }' | sort -u)
[[ ${#ended[@]} -gt 0 ]] || fail "no alert ended at the connected hosts' monitors (levels: ${levels:-none})"
for pair in "${ended[@]}"; do
  jq -s -e --arg p "$pair" 'any(.[]; .first_id + "/" + .second_id == $p and .level == "CLEAR")' \
    "$work/conflicts.out" >/dev/null ||
    fail "the END of $pair did not reach the bus (ended by:" \
      "$(grep -l "alert end $pair" "$work"/monitor-*.log | xargs -r -n1 basename | paste -sd' ');" \
      "its last samples: $(grep -F "\"first_id\":\"${pair%/*}\"" "$work/conflicts.out" | tail -n 2 | jq -c '{level, stamp_ns}' | paste -sd' '))"
done
ne_ended=$(grep -c 'alert end ' "$work/monitor-ne.log" || true)
owners=$(grep -l -e 'alert begin ' -e 'alert taken over ' "$work"/monitor-*.log |
  xargs -r -n1 basename | sed 's/\.log$//' | paste -sd' ' || true)
log "uav1 arrived; smallest true clearance $clearance m; alert samples: $levels;" \
  "${#ended[@]} alert(s) ended at sw, se, nw and reached the bus, $ne_ended at ne;" \
  "alerting shards: $owners; uav1's own returns from the rejoined tracker: ${own_returns:-none}; PASS"
