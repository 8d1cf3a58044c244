#!/usr/bin/env bash
# Hosts that are really separate (issue 9): three network namespaces on one
# bridge, DDS discovering across them with deploy/cyclonedds/netns.xml.
#
#   host "trk" 10.77.0.1   wellclear-traffic + wellclear-tracker
#   host "agt" 10.77.0.2   wellclear-agent uav1 (waits for the tracker)
#   host "mon" 10.77.0.3   wellclear-monitor (its dashboard on that host's own
#                          127.0.0.1:8080, read with curl inside the namespace)
#                          and wellclear-topic echo track
#
# Then the agent's link goes down for 5 s: the agent must enter FAILSAFE
# (the tracker's heartbeat goes stale after track_staleness_s), and after the
# link returns it must leave FAILSAFE and arrive, seen from the third host;
# while the link is down the monitor must lose the vehicle (alive false).
#
# The bridge lives in a fourth namespace ("sw", the switch) and every veth is
# created there, so nothing is added to the host's own namespace (no host
# interface, route or firewall rule is involved). Needs root. Everything is
# removed on exit, also on failure; namespaces left by a killed run are
# removed by the next one (tests/integration/netns_lib.sh).
#
#   netns_test.sh --agent EXE --traffic EXE --tracker EXE --monitor EXE
#                 --topic EXE [--source-dir DIR]
set -euo pipefail
test_name=netns_test usage_lines=2,23
# shellcheck source=tests/integration/netns_lib.sh
source "$(dirname "$0")/netns_lib.sh"
netns_parse_args "$@"
readonly link_down_s=5

# ---- the network: a bridge in the switch namespace, one veth per host
netns_up trk=10.77.0.1 agt=10.77.0.2 mon=10.77.0.3

# The shipped agent configuration, except that it waits for the tracker: the
# first EN_ROUTE proves the tracker's heartbeat crossed the bridge.
sed 's/^require_surveillance: false/require_surveillance: true/' \
  "$source_dir/deploy/configs/agent.textproto" >"$work/agent.textproto"
grep -q '^require_surveillance: true' "$work/agent.textproto" ||
  fail "deploy/configs/agent.textproto has no 'require_surveillance: false' line to turn on"

# The monitor's snapshot, read on the monitor's host.
snapshot() {
  ip netns exec "${ns[mon]}" curl -fsS -m 2 http://127.0.0.1:8080/api/snapshot 2>/dev/null
}

# Waits until the snapshot satisfies a jq condition, at most S seconds.
wait_for_snapshot() {
  local condition=$1 seconds=$2 what=$3
  local deadline=$((SECONDS + seconds))
  until snapshot | jq -e "$condition" >/dev/null 2>&1; do
    [[ $SECONDS -lt $deadline ]] || fail "no $what within ${seconds} s (snapshot: $(snapshot | jq -c '.vehicles' 2>&1))"
    sleep 0.2
  done
}
uav1='.vehicles[] | select(.vehicle_id == "uav1")'

configs=$source_dir/deploy/configs
start mon monitor "$monitor_exe" --config "$configs/monitor.textproto"
start mon tracks "$topic_exe" --log-level warn echo track
start trk tracker "$tracker_exe" --config "$configs/tracker.textproto"
start agt agent "$agent_exe" --config "$work/agent.textproto" --id uav1 --start -30,0 \
  --route "30,0;30,50"
start trk traffic "$traffic_exe" --config "$configs/traffic.textproto"

# ---- discovery across the three hosts
wait_for_line "$work/agent.log" 'mode EN_ROUTE' 20 "EN_ROUTE (the tracker's heartbeat at the agent)"
wait_for_snapshot "[$uav1 | select(.alive and .mode == \"EN_ROUTE\")] | length == 1" 10 \
  "uav1 EN_ROUTE at the monitor"
# (The snapshot leaves a vehicle's own fused track out: read the topic.)
wait_for_line "$work/tracks.out" '"external_id":"uav1"' 10 \
  "fused track of uav1 on the monitor's host (agent -> tracker -> monitor host)"
wait_for_snapshot '[.peers[] | select(.alive and (.kind == "tracker" or .kind == "traffic"))] | length == 2' 10 \
  "the tracker's and the traffic's status at the monitor"
log "discovered across the bridge: tracker -> agent, agent -> tracker, all -> monitor"
grep -q 'mode ARRIVED' "$work/agent.log" && fail "uav1 arrived before the link went down"

# ---- the agent's link goes down for 5 s
sleep 1
link agt down
down_ms=$(now_ms)
log "agent link down"
# Until the link returns: when the agent enters FAILSAFE, and when the
# monitor loses the vehicle (alive false, after its staleness_s).
failsafe_after_ms="" lost_after_ms=""
while [[ $(($(now_ms) - down_ms)) -lt $((link_down_s * 1000)) ]]; do
  if [[ -z $failsafe_after_ms ]] && grep -q 'mode FAILSAFE' "$work/agent.log"; then
    failsafe_after_ms=$(($(now_ms) - down_ms))
  fi
  if [[ -z $lost_after_ms ]] && snapshot | jq -e "[$uav1 | select(.alive | not)] | length == 1" >/dev/null 2>&1; then
    lost_after_ms=$(($(now_ms) - down_ms))
  fi
  [[ -n $failsafe_after_ms && -n $lost_after_ms ]] && break
  sleep 0.1
done
left_ms=$((link_down_s * 1000 - ($(now_ms) - down_ms)))
[[ $left_ms -le 0 ]] || sleep "$((left_ms / 1000)).$(printf '%03d' $((left_ms % 1000)))"
link agt up
up_ms=$(now_ms)
log "agent link up after $(($(now_ms) - down_ms)) ms; FAILSAFE after ${failsafe_after_ms:-never} ms," \
  "the monitor lost uav1 after ${lost_after_ms:-never} ms"
[[ -n $failsafe_after_ms ]] || fail "no FAILSAFE while the agent's link was down"
[[ -n $lost_after_ms ]] || fail "the monitor still saw uav1 alive while the agent's link was down"

# ---- recovery: heartbeat back, on its way again, arrived, seen by the monitor
wait_for_line "$work/agent.log" 'tracker heartbeat back' 15 "the tracker's heartbeat back at the agent"
log "the tracker's heartbeat back at the agent $(($(now_ms) - up_ms)) ms after the link returned"
wait_for_line "$work/agent.log" 'mode ARRIVED' 40 "uav1 ARRIVED after the link returned"
wait_for_snapshot "[$uav1 | select(.alive and .mode == \"ARRIVED\")] | length == 1" 10 \
  "uav1 ARRIVED and alive at the monitor"
# The flight modes in order (AVOIDING is part of EN_ROUTE here).
modes=$(grep -o -E 'mode [A-Z_]+' "$work/agent.log" | awk '$2 != "AVOIDING" {print $2}' | uniq | paste -sd' ')
[[ $modes =~ EN_ROUTE\ FAILSAFE\ EN_ROUTE\ ARRIVED$ ]] || fail "agent modes in order: $modes"
alerts=$(ip netns exec "${ns[mon]}" curl -fsS -m 2 'http://127.0.0.1:8080/api/alerts?since=0') ||
  fail "GET /api/alerts?since=0"
# Logged, not judged here: whether the encounter stays clear is the compose
# test's and the demo's business; this test is about the network.
levels=$(jq -r '[.events[].worst_level] | unique | join(" ")' <<<"$alerts")
for name in monitor tracker traffic agent; do
  kill -0 "${pid_of[$name]}" 2>/dev/null || fail "$name exited early"
done
log "agent modes: $modes; alert levels seen: ${levels:-none}; PASS"
