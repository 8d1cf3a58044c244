#!/usr/bin/env bash
# Many processes on this host (issue 11, item 6): 40 wellclear-agent
# processes (vehicles 1-40 of the paper's super conflict) with
# wellclear-traffic, wellclear-tracker and wellclear-monitor, plus e2e_probe.
#
#   many_agents.sh --bin BIN_DIR --out ROWS_FILE [--domain 62]
#
# Measures, every process on deploy/cyclonedds/loopback.xml and domain 62
# (--domain):
#   - the time from the last agent's start until every agent's vehicle_state
#     reader matched all 40 writers (from the agents' ServiceStatus counters,
#     published every 250 ms: that is the resolution);
#   - CPU per agent, from /proc/PID/stat (utime + stime) over a 10 s window
#     starting 10 s after the last start;
#   - the end-to-end latency p99 over 4,000 new commands (plot stamp ->
#     probe, the default configuration: the one obstacle's track wakes a
#     step only in the agents near it, the others use it at their 20 Hz
#     periodic step).
# Appends Markdown rows | figure | value | baseline | ratio | target | met? |
# command | to ROWS_FILE and a paragraph to ROWS_FILE.notes. Progress on
# stderr; exits 1 when a measurement fails. About 60-150 s (the start of 44
# processes on a loaded machine dominates); every process it
# started is stopped on exit.
set -euo pipefail

name=many_agents
usage_lines=2,21
domain=62
# shellcheck source=tests/perf/e2e_lib.sh
source "$(dirname "$0")/e2e_lib.sh"
parse_args "$@"
[[ -x $bin_dir/wellclear-monitor ]] || { echo "$name: not an executable: '$bin_dir/wellclear-monitor'" >&2; exit 2; }
readonly agents=40 samples=4000 window_s=10
cmd="tests/perf/many_agents.sh --bin $bin_dir --out $out"
max_index=$(grep -o '<MaxAutoParticipantIndex>[0-9]*' "$loopback_xml" | grep -o '[0-9]*$')
((max_index > agents + 4)) ||
  die "MaxAutoParticipantIndex $max_index in $loopback_xml leaves no room for $((agents + 4)) participants"

write_configs 0.1 "" ""
start probe "$bin_dir/e2e_probe" --domain "$domain" --agents "$agents" --samples "$samples" \
  --warmup 8 --max-run 45
probe_pid=$started_pid
start monitor "$bin_dir/wellclear-monitor" --config "$source_dir/deploy/configs/monitor.textproto" \
  --http-port 0 --domain "$domain" --log-level warn
monitor_pid=$started_pid
start tracker "$bin_dir/wellclear-tracker" --config "$work/tracker.textproto" \
  --domain "$domain" --log-level warn
tracker_pid=$started_pid
start traffic "$bin_dir/wellclear-traffic" --config "$work/traffic.textproto" \
  --domain "$domain" --log-level warn
log "starting $agents agents"
agent_pids=()
for i in $(seq "$agents"); do
  start "agent$i" "$bin_dir/wellclear-agent" --config "$work/agent.textproto" \
    --scenario "$source_dir/deploy/scenarios/paper_super_conflict.textproto" --id "uav$i" \
    --domain "$domain" --log-level warn
  agent_pids+=("$started_pid")
done
last_start_ns=$(date +%s%N)

# cpu_ticks PID...: utime + stime of each (fields 14 and 15; comm has no space).
cpu_ticks() { for pid in "$@"; do awk '{ print $14 + $15 }' "/proc/$pid/stat"; done; }
sleep 10
check_alive
t1=$(date +%s%N)
mapfile -t before < <(cpu_ticks "${agent_pids[@]}" "$tracker_pid" "$monitor_pid")
sleep "$window_s"
t2=$(date +%s%N)
mapfile -t after < <(cpu_ticks "${agent_pids[@]}" "$tracker_pid" "$monitor_pid")
hz=$(getconf CLK_TCK)
cpu=()  # % of one core, agents then tracker then monitor
for i in "${!before[@]}"; do
  cpu+=("$(awk -v a="${before[$i]}" -v b="${after[$i]}" -v hz="$hz" -v ns=$((t2 - t1)) \
    'BEGIN { printf "%.2f", (b - a) / hz / (ns / 1e9) * 100 }')")
done
agent_cpu=("${cpu[@]:0:agents}")
cpu_mean=$(printf '%s\n' "${agent_cpu[@]}" | awk '{ s += $1 } END { printf "%.2f", s / NR }')
cpu_max=$(printf '%s\n' "${agent_cpu[@]}" | sort -g | tail -n 1)
tracker_cpu=${cpu[agents]} monitor_cpu=${cpu[agents + 1]}
log "CPU per agent: mean $cpu_mean %, max $cpu_max %; tracker $tracker_cpu %, monitor $monitor_cpu %"

if ! wait "$probe_pid"; then
  tail_err probe; tail_err agent1; tail_err tracker
  die "the probe failed: $(cat "$work/probe.out")"
fi
check_alive "$probe_pid"
result=$(cat "$work/probe.out")
log "probe: $result"
stop_all

matched_ns=$(jq -r .all_matched_ns <<<"$result")
discovery_s=$(awk -v a="$matched_ns" -v b="$last_start_ns" 'BEGIN { printf "%.2f", (a - b) / 1e9 }')
p99_us=$(jq -r .p99_us <<<"$result") p50_us=$(jq -r .p50_us <<<"$result")
n=$(jq -r .samples <<<"$result")

row "$agents agents + tracker + monitor + traffic: time until every agent matched every other (after the last start; ±0.25 s)" \
  "$discovery_s s" "—" "—" "≤ 5 s" "$(awk -v s="$discovery_s" 'BEGIN { print (s <= 5 ? "yes" : "no") }')" "$cmd"
row "CPU per agent process, $agents agents (mean / max, ${window_s} s window)" \
  "$cpu_mean / $cpu_max % of a core" "—" "—" "—" "—" "$cmd"
row "End-to-end latency p99 with $agents agents (default configuration: agents far from the obstacle use its track at their 20 Hz step, $n samples)" \
  "$(us_to_ms "$p99_us") ms" "—" "—" "—" "—" "$cmd"

cat >>"$out.notes" <<EOF
Many processes (tests/perf/many_agents.sh): $agents wellclear-agent processes
flying vehicles 1-$agents of the paper's super conflict, with wellclear-traffic
(one radar, one obstacle), wellclear-tracker, wellclear-monitor and the probe:
$((agents + 4)) participants on one host, below loopback.xml's
MaxAutoParticipantIndex of $max_index. Every agent's vehicle_state reader had
matched all $agents writers $discovery_s s after the last process started
(target ≤ 5 s; Cyclone's unicast discovery to 127.0.0.1 with loopback.xml's
writer heartbeats every 300 ms: at Cyclone's default 100 ms the heartbeats,
acknowledgements and repeated retransmissions of 44 processes discovering
each other on two cores took 3.3-4.9 s, at 20 ms 8-11 s; the agents' status
counters are published every 250 ms, which bounds the resolution). Each agent used
$cpu_mean % of a core on average (max $cpu_max %) in a ${window_s} s window: the 20 Hz
control loop taking the other $((agents - 1)) vehicles' states at 20 Hz each; the tracker
used $tracker_cpu % and the monitor $monitor_cpu %. The end-to-end latency from a
plot's stamp to a command, over $n new commands of all agents, had p50 $(us_to_ms "$p50_us") ms and p99
$(us_to_ms "$p99_us") ms: the tracker publishes the obstacle's track as its plot arrives,
but it wakes a step only in the agents within reach of it (tick_on_track's
r_a + r_k + (v_m + |v_k|) x 1 s); the others, far from it, use it at their
next 20 Hz step, 0-50 ms later.

EOF
log "rows appended to $out, notes to $out.notes"
