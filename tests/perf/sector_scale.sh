#!/usr/bin/env bash
# Scale of the data path with airspace sectors (issue 23): 10, 20 and 40
# wellclear-agent processes at constant density (one vehicle per 60 m x 60 m,
# on a jittered grid, each hovering at its start), without sectors and with
# cells of 95 m (the fleets span 2 x 2, 3 x 3 and 4 x 4 cells; reach 40 m).
#
#   sector_scale.sh --bin BIN_DIR --out ROWS_FILE [--domain 64]
#
# Measures per agent, every process on deploy/cyclonedds/loopback.xml, in a
# 10 s window starting 10 s after the last agent started:
#   - vehicle_state samples received per second (the agents' own
#     vehicle_state.received counters, from their ServiceStatus at the start
#     and the end of the window);
#   - CPU (/proc/PID/stat utime + stime).
# Appends Markdown rows | figure | value | baseline | ratio | target | met? |
# command | to ROWS_FILE: per fleet and mode, and the growth from 10 to 40
# agents of each (the target: flat within 25 % with sectors). Then the model
# of a city's airspace (sector_model, by simulation, no DDS): per-agent
# samples per second for 2,500, 10,000 and 40,000 vehicles at 100 per km² on
# cells of 500 m, with and without sectors. About 3 min; every process it
# started is stopped on exit.
set -euo pipefail

name=sector_scale
usage_lines=2,22
domain=64
# shellcheck source=tests/perf/e2e_lib.sh
source "$(dirname "$0")/e2e_lib.sh"
parse_args "$@"
readonly spacing_m=60 side_m=95 reach_m=40 settle_s=10 window_s=10
cmd="tests/perf/sector_scale.sh --bin $bin_dir --out $out"
write_configs 0.1 "" ""
hz=$(getconf CLK_TCK)

# scenario N FILE: N hovering vehicles uav1..uavN on a jittered grid.
scenario() {
  awk -v n="$1" -v s="$spacing_m" 'BEGIN {
    srand(7); side = int(sqrt(n - 1)) + 1
    print "name: \"sector scale\"\nduration_s: 3600"
    for (i = 0; i < n; i++) {
      x = (i % side) * s + (rand() - 0.5) * s / 3; y = int(i / side) * s + (rand() - 0.5) * s / 3
      printf "vehicles {\n  id: \"uav%d\"\n  position { x: %.1f y: %.1f }\n", i + 1, x, y
      printf "  waypoints { x: %.1f y: %.1f }\n  max_speed_mps: 5\n  gain_l: 5\n", x, y
      print "  safety_radius_m: 5\n  avoidance_radius_m: 7.5\n}"
    }
  }' >"$2"
}

# mean_rate FILE T1 T2: per agent, the growth of its vehicle_state.received
# counter per second of its status stamps between its first status after T1
# and its last before T2 (ns); prints "mean agents".
mean_rate() {
  jq -r 'select(.kind == "agent") | [.service_id, .stamp_ns, ((.counters // [])[] |
    select(.name == "vehicle_state.received") | .value)] | @tsv' "$1" |
    awk -v t1="$2" -v t2="$3" 'NF == 3 && $2 >= t1 && $2 <= t2 {
        if (!($1 in s0)) { s0[$1] = $2; c0[$1] = $3 }
        s1[$1] = $2; c1[$1] = $3 }
      END { for (k in s0) if (s1[k] > s0[k]) { sum += (c1[k] - c0[k]) / ((s1[k] - s0[k]) / 1e9); n++ }
            if (n > 0) printf "%.0f %d\n", sum / n, n; else print "0 0" }'
}
cpu_ticks() { for pid in "$@"; do awk '{ print $14 + $15 }' "/proc/$pid/stat"; done; }

declare -A rate cpu
for mode in plain sectors; do
  for n in 10 20 40; do
    stop_all
    scenario "$n" "$work/fleet.textproto"
    cp "$work/agent.textproto" "$work/agent_$mode.textproto"
    [[ $mode == sectors ]] &&
      echo "sectors { side_m: $side_m reach_m: $reach_m }" >>"$work/agent_$mode.textproto"
    log "$n agents, $mode"
    # One status reader for the whole run: discovery of 40 participants
    # takes seconds, longer than a short echo would listen.
    start status "$bin_dir/wellclear-topic" --domain "$domain" --log-level warn echo status
    agent_pids=()
    for i in $(seq "$n"); do
      start "agent$i" "$bin_dir/wellclear-agent" --config "$work/agent_$mode.textproto" \
        --scenario "$work/fleet.textproto" --id "uav$i" --domain "$domain" --log-level warn
      agent_pids+=("$started_pid")
    done
    sleep "$settle_s"
    check_alive
    t1=$(date +%s%N)
    mapfile -t before < <(cpu_ticks "${agent_pids[@]}")
    sleep "$window_s"
    mapfile -t after < <(cpu_ticks "${agent_pids[@]}")
    t2=$(date +%s%N)
    check_alive
    read -r mean_rate agents_seen < <(mean_rate "$work/status.out" "$t1" "$t2")
    ((agents_seen >= n * 9 / 10)) || die "$n agents, $mode: only $agents_seen agents' statuses heard"
    c=0
    for i in "${!before[@]}"; do
      c=$(awk -v c="$c" -v a="${before[$i]}" -v b="${after[$i]}" -v hz="$hz" -v ns=$((t2 - t1)) \
        'BEGIN { printf "%.3f", c + (b - a) / hz / (ns / 1e9) * 100 }')
    done
    cpu[$mode,$n]=$(awk -v c="$c" -v n="$n" 'BEGIN { printf "%.2f", c / n }')
    rate[$mode,$n]=$mean_rate
    log "$n agents, $mode: ${rate[$mode,$n]} vehicle_state samples/s and ${cpu[$mode,$n]} % of a core per agent"
  done
done
stop_all

for mode in plain sectors; do
  label=$([[ $mode == plain ]] && echo "without sectors" || echo "with sectors of $side_m m")
  for n in 10 20 40; do
    row "$n agents at constant density, $label: vehicle_state samples received per agent per second / CPU per agent" \
      "${rate[$mode,$n]} /s / ${cpu[$mode,$n]} % of a core" "—" "—" "—" "—" "$cmd"
  done
done
growth_plain=$(ratio "${rate[plain,40]}" "${rate[plain,10]}")
growth_sectors=$(ratio "${rate[sectors,40]}" "${rate[sectors,10]}")
met=$(awk -v g="$growth_sectors" 'BEGIN { print (g <= 1.25 ? "yes" : "no") }')
row "Samples per agent per second, 40 agents over 10, with sectors (without: $growth_plain)" \
  "${rate[sectors,40]} / ${rate[sectors,10]}" "${rate[sectors,10]} /s" "$growth_sectors" "≤ 1.25" "$met" "$cmd"
log "growth 10 -> 40 agents: without sectors $growth_plain, with sectors $growth_sectors"

# The model of a city (assumptions in tests/perf/sector_model.cpp).
[[ -x $bin_dir/sector_model ]] || die "not an executable: '$bin_dir/sector_model'"
declare -A modelled
for fleet in "2500 5" "10000 10" "40000 20"; do
  read -r nv km <<<"$fleet"
  m=$("$bin_dir/sector_model" --vehicles "$nv" --area-km "$km" --side-m 500 --seconds 20)
  log "model: $m"
  with=$(jq -r '.per_agent_samples_per_s.sectors_mean | round' <<<"$m")
  without=$(jq -r '.per_agent_samples_per_s.without_sectors | round' <<<"$m")
  p99=$(jq -r '.per_agent_samples_per_s.sectors_p99 | round' <<<"$m")
  modelled[$nv]=$with
  row "Model (sector_model, no DDS): $nv vehicles at 100 per km², cells of 500 m, reach 200 m, states at 20 Hz: samples per agent per second with sectors (mean; p99 $p99) vs without" \
    "$with /s" "$without /s" "$(ratio "$without" "$with")" "—" "—" \
    "$bin_dir/sector_model --vehicles $nv --area-km $km --side-m 500 --seconds 20"
done
growth_model=$(ratio "${modelled[40000]}" "${modelled[2500]}")
met=$(awk -v g="$growth_model" 'BEGIN { print (g <= 1.25 ? "yes" : "no") }')
row "Model: samples per agent per second, 40,000 vehicles over 2,500 (constant density), with sectors" \
  "${modelled[40000]} / ${modelled[2500]}" "${modelled[2500]} /s" "$growth_model" "≤ 1.25" "$met" "$cmd"
log "rows appended to $out"
