#!/usr/bin/env bash
# End-to-end latency over DDS on loopback (issue 11, item 5): the time from a
# plot's stamp_ns to the agent's command that used it, through
# wellclear-traffic -> wellclear-tracker -> wellclear-agent, as seen by
# e2e_probe (now - VehicleState.source_stamp_ns, one sample per new command),
# beside ddsperf's one-way latency measured in the same run.
#
#   e2e_latency.sh --bin BIN_DIR --out ROWS_FILE [--domain 61]
#
# Four measurements, one after the other, every process on
# deploy/cyclonedds/loopback.xml and domain 61 (--domain):
#   1. ddsperf ping/pong at 200 Hz for 10 s and at the radar's 10.67 Hz for
#      30 s: one-way = round trip / 2 (each chain beside its own rate).
#   2. the default configuration, 300 samples: the tracker uses plots as
#      they arrive and publishes the tracks they updated (publish_on_plot),
#      the agent steps on each track arrival at most every 10 ms
#      (tick_on_track, min_step_interval_s), both on Cyclone's receive
#      thread (receive_in_listener) — a 93.7 ms radar, so that the scans
#      sweep the phases of the tracker's 10 Hz scan and the agent's 20 Hz
#      period. Later, 300 and 3,000 samples with receive_in_listener false.
#   3. pure event-driven (min_step_interval_s 0), >= 10,000 samples at a
#      200 Hz radar: 3 DDS hops plus the processing; the probe reads the
#      states only. Then, 3,000 samples each, the same with the probe also
#      reading plots and tracks (the p50 by stage), and with a second agent
#      (every track wakes two agents, every state one more process).
#   4. the periodic chain (publish_on_plot and tick_on_track false: tracker
#      10 Hz, agents 20 Hz), 300 samples, the 93.7 ms radar: the same plus
#      the waits for the tracker cycle and agent tick.
# Appends Markdown rows | figure | value | baseline | ratio | target | met? |
# command | to ROWS_FILE and the decomposition to ROWS_FILE.notes. Progress
# on stderr; exits 1 when a measurement fails (the target missed is a "no"
# in the table, not a failure). About 2.5 minutes; every process it started is
# stopped on exit.
set -euo pipefail

name=e2e_latency
usage_lines=2,30
domain=61
# shellcheck source=tests/perf/e2e_lib.sh
source "$(dirname "$0")/e2e_lib.sh"
parse_args "$@"
command -v ddsperf >/dev/null || die "needs ddsperf (cyclonedds-tools)"
readonly samples=10000 side_samples=3000 periodic_samples=300
cmd="tests/perf/e2e_latency.sh --bin $bin_dir --out $out"

# 1. ddsperf at each chain's message rate: an idle process woken 10 times a
# second takes far longer per hop than one woken 200 times (caches, CPU idle
# states, the scheduler), so each chain is set beside ddsperf at its own rate.
# Per-second lines "... 50% 121.500us 90% ... 99% 586.975us ..."; the median
# over the seconds of each percentile, halved.
one_way_us() { # PERCENTILE_LABEL FILE: median of the per-second values / 2
  grep -o " $1 [0-9.]*us" "$2" | grep -o '[0-9.]*us' | tr -d 'us' | sort -g |
    awk '{ v[NR] = $1 } END { if (NR) printf "%.1f", v[int((NR + 1) / 2)] / 2 }'
}
# ddsperf_one_way LABEL RATE SECONDS: sets LABEL_p50 and LABEL_p99 (µs, one way).
ddsperf_one_way() {
  log "ddsperf ping/pong at $2, $3 s, domain $domain"
  start ddsperf_pong ddsperf -i "$domain" -D $(($3 + 3)) pong waitset
  sleep 1
  ddsperf -i "$domain" -D "$3" ping "$2" waitset >"$work/ping_$1.out" 2>&1 ||
    die "ddsperf ping failed: $(tail -n 3 "$work/ping_$1.out")"
  stop_all
  local p50 p99
  p50=$(one_way_us "50%" "$work/ping_$1.out") p99=$(one_way_us "99%" "$work/ping_$1.out")
  [[ -n $p50 && -n $p99 ]] || die "no latency lines in ddsperf's output: $(tail -n 3 "$work/ping_$1.out")"
  printf -v "$1_p50" '%s' "$p50"
  printf -v "$1_p99" '%s' "$p99"
  log "ddsperf at $2: one-way p50 $p50 us, p99 $p99 us"
}
readonly radar_period_s=0.0937
radar_hz=$(awk -v p="$radar_period_s" 'BEGIN { printf "%.2f", 1 / p }')
ddsperf_one_way dds 200Hz 10
# At the radar's rate a second holds ~10 round trips: 30 s of them; the
# per-second "99%" is then nearly that second's maximum, and their median
# about the p90-p95 of the whole (a low p99 baseline: a strict ratio).
ddsperf_one_way slow "${radar_hz}Hz" 30

# run_chain LABEL RADAR_PERIOD_S TRACKER_EXTRA AGENT_EXTRA SAMPLES MAX_RUN_S AGENTS [PROBE_ARGS]:
# probe, AGENTS (1 or 2) hovering agents, tracker, traffic; the probe's JSON
# line in $work/LABEL.json.
run_chain() {
  write_configs "$2" "$3" "$4"
  start probe "$bin_dir/e2e_probe" --domain "$domain" --samples "$5" --warmup 3 --max-run "$6" ${8:-}
  local probe_pid=$started_pid
  start agent1 "$bin_dir/wellclear-agent" --config "$work/agent.textproto" --id uav1 \
    --start 0,0 --route 0,0 --domain "$domain" --log-level warn
  if [[ $7 -ge 2 ]]; then
    start agent2 "$bin_dir/wellclear-agent" --config "$work/agent.textproto" --id uav2 \
      --start 100,0 --route 100,0 --domain "$domain" --log-level warn
  fi
  start tracker "$bin_dir/wellclear-tracker" --config "$work/tracker.textproto" \
    --domain "$domain" --log-level warn
  start traffic "$bin_dir/wellclear-traffic" --config "$work/traffic.textproto" \
    --domain "$domain" --log-level warn
  if ! wait "$probe_pid"; then
    tail_err probe; tail_err tracker; tail_err agent1; tail_err traffic
    die "$1: the probe did not get $5 samples within $6 s: $(cat "$work/probe.out")"
  fi
  stop_all
  cp "$work/probe.out" "$work/$1.json"
}

# measure LABEL DESCRIPTION RUN_CHAIN_ARGS...: one run_chain; its JSON line
# into the variable LABEL.
measure() {
  local label=$1
  log "$2"
  shift 2
  run_chain "$label" "$@"
  printf -v "$label" '%s' "$(cat "$work/$label.json")"
  log "$label: ${!label}"
}
readonly pure="min_step_interval_s: 0" listener="receive_in_listener: false"
measure default "default configuration: 93.7 ms radar, $periodic_samples samples" \
  "$radar_period_s" "" "" "$periodic_samples" 60 1 --no-stages
measure event "event-driven chain: 200 Hz radar, $pure, $samples samples" \
  0.005 "" "$pure" "$samples" 100 1 --no-stages
measure stages "event-driven chain, the probe reading plots and tracks too, $side_samples samples" \
  0.005 "" "$pure" "$side_samples" 60 1
measure event2 "event-driven chain with a second agent, $side_samples samples" \
  0.005 "" "$pure" "$side_samples" 60 2 --no-stages
measure default_listener "default configuration with $listener on tracker and agent, $periodic_samples samples" \
  "$radar_period_s" "$listener" "$listener" "$periodic_samples" 60 1 --no-stages
measure event_listener "event-driven chain with $listener, $side_samples samples" \
  0.005 "$listener" "$pure
$listener" "$side_samples" 60 1 --no-stages
measure periodic "periodic chain: tracker 10 Hz, agents 20 Hz, $periodic_samples samples" \
  "$radar_period_s" "publish_on_plot: false" "tick_on_track: false" "$periodic_samples" 60 1 --no-stages

field() { jq -r ".$2" <<<"$1"; }
ev_p50=$(field "$event" p50_us) ev_p99=$(field "$event" p99_us) ev_max=$(field "$event" max_us)
ev_mean=$(field "$event" mean_us) ev_n=$(field "$event" samples)
st_plot=$(field "$stages" plot.p50_us) st_track=$(field "$stages" track.p50_us)
st_p50=$(field "$stages" p50_us) st_n=$(field "$stages" samples)
pe_p50=$(field "$periodic" p50_us) pe_p99=$(field "$periodic" p99_us)
pe_max=$(field "$periodic" max_us) pe_mean=$(field "$periodic" mean_us)
pe_n=$(field "$periodic" samples)
e2_p50=$(field "$event2" p50_us) e2_p99=$(field "$event2" p99_us) e2_n=$(field "$event2" samples)
hops_p50=$(awk -v x="$dds_p50" 'BEGIN { printf "%.1f", 3 * x }')
hops_p99=$(awk -v x="$dds_p99" 'BEGIN { printf "%.1f", 3 * x }')
df_p50=$(field "$default" p50_us) df_p99=$(field "$default" p99_us) df_max=$(field "$default" max_us)
df_n=$(field "$default" samples)
# at_most RATIO BOUND: yes when RATIO <= BOUND.
at_most() { awk -v r="$1" -v b="$2" 'BEGIN { print (r <= b ? "yes" : "no") }'; }
p50_ratio=$(ratio "$ev_p50" "$hops_p50")
met=$(at_most "$p50_ratio" 1.5)
slow_hops_p50=$(awk -v x="$slow_p50" 'BEGIN { printf "%.1f", 3 * x }')
slow_hops_p99=$(awk -v x="$slow_p99" 'BEGIN { printf "%.1f", 3 * x }')
df_ratio=$(ratio "$df_p50" "$slow_hops_p50")
df99_ratio=$(ratio "$df_p99" "$slow_hops_p99")
df_fast_ratio=$(ratio "$df_p50" "$hops_p50")
f1() { awk -v x="$1" 'BEGIN { printf "%.1f", x }'; }

row "ddsperf one-way latency p50 / p99 (ping/pong 200 Hz, round trip / 2, loopback.xml)" \
  "$dds_p50 / $dds_p99 µs" "—" "—" "—" "—" "$cmd"
row "ddsperf one-way latency p50 / p99 at the radar's rate (ping/pong $radar_hz Hz, 30 s, round trip / 2, loopback.xml)" \
  "$slow_p50 / $slow_p99 µs" "—" "—" "—" "—" "$cmd"
row "End-to-end latency p50, default configuration (plot stamp → agent command → probe, $radar_hz Hz radar, $df_n samples)" \
  "$(f1 "$df_p50") µs" "3 hops of ddsperf p50 at $radar_hz Hz: $slow_hops_p50 µs" "$df_ratio" "≤ 2" "$(at_most "$df_ratio" 2)" "$cmd"
row "End-to-end latency p99 / max, default configuration" "$(f1 "$df_p99") / $(f1 "$df_max") µs" \
  "3 hops of ddsperf p99 at $radar_hz Hz: $slow_hops_p99 µs" "$df99_ratio" "≤ 3" "$(at_most "$df99_ratio" 3)" "$cmd"
row "End-to-end latency p50, default configuration, beside ddsperf at 200 Hz instead of its own rate" \
  "$(f1 "$df_p50") µs" "3 hops of ddsperf p50 at 200 Hz: $hops_p50 µs" "$df_fast_ratio" "—" "—" "$cmd"
row "End-to-end latency p50, pure event-driven (min_step_interval_s 0, 200 Hz radar, $ev_n samples)" \
  "$(f1 "$ev_p50") µs" "3 hops of ddsperf p50: $hops_p50 µs" "$p50_ratio" "≤ 1.5" "$met" "$cmd"
dl_p50=$(field "$default_listener" p50_us) dl_p99=$(field "$default_listener" p99_us)
el_p50=$(field "$event_listener" p50_us) el_p99=$(field "$event_listener" p99_us)
el_n=$(field "$event_listener" samples)
row "End-to-end latency p50 / p99, default configuration but receive_in_listener false (tracker and agent wake their own thread for data)" \
  "$(f1 "$dl_p50") / $(f1 "$dl_p99") µs" "3 hops of ddsperf p50: $hops_p50 µs" "$(ratio "$dl_p50" "$hops_p50")" "—" "—" "$cmd"
row "End-to-end latency p50 / p99, pure event-driven but receive_in_listener false ($el_n samples)" \
  "$(f1 "$el_p50") / $(f1 "$el_p99") µs" "3 hops of ddsperf p50: $hops_p50 µs" "$(ratio "$el_p50" "$hops_p50")" "—" "—" "$cmd"
row "End-to-end latency p99 / max (event-driven)" "$(f1 "$ev_p99") / $(f1 "$ev_max") µs" \
  "3 hops of ddsperf p99: $hops_p99 µs" "$(ratio "$ev_p99" "$hops_p99")" "—" "—" "$cmd"
row "Event-driven p50 by stage, the probe also reading plots and tracks ($st_n samples): plot at the probe / track / command (one more hop each)" \
  "$(f1 "$st_plot") / $(f1 "$st_track") / $(f1 "$st_p50") µs" "1 / 2 / 3 hops of ddsperf p50: $(f1 "$dds_p50") / $(awk -v x="$dds_p50" 'BEGIN { printf "%.1f", 2 * x }') / $hops_p50 µs" \
  "$(ratio "$st_plot" "$dds_p50") / $(ratio "$st_track" "$(awk -v x="$dds_p50" 'BEGIN { print 2 * x }')") / $(ratio "$st_p50" "$hops_p50")" "—" "—" "$cmd"
row "End-to-end latency p50 / p99 with a second agent (event-driven, $e2_n samples)" \
  "$(f1 "$e2_p50") / $(f1 "$e2_p99") µs" "3 hops of ddsperf p50: $hops_p50 µs" "$(ratio "$e2_p50" "$hops_p50")" "—" "—" "$cmd"
row "End-to-end latency p50 / p99 / max, the periodic loops (publish_on_plot and tick_on_track false: tracker 10 Hz, agents 20 Hz), $pe_n samples" \
  "$(us_to_ms "$pe_p50") / $(us_to_ms "$pe_p99") / $(us_to_ms "$pe_max") ms" \
  "default configuration p50 $(f1 "$df_p50") µs" "$(ratio "$pe_p50" "$df_p50")" "reported separately" "—" "$cmd"

waits_ms=$(awk -v a="$pe_mean" -v b="$ev_mean" 'BEGIN { printf "%.1f", (a - b) / 1000 }')
# stage STAGE_P50 PREVIOUS_P50: the p50 added by one stage, µs.
stage() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.0f", a - b }'; }
cat >>"$out.notes" <<EOF
End-to-end latency (tests/perf/e2e_latency.sh): the time from a radar plot's
stamp_ns to the probe's reception of the first VehicleState whose command
used it, through wellclear-traffic → wellclear-tracker → wellclear-agent → the
probe: three DDS hops on loopback.xml. ddsperf ping/pong at 200 Hz in the same
run gives $dds_p50 µs one way at p50 ($dds_p99 µs at p99), so three hops take
$hops_p50 µs ($hops_p99 µs at p99); at the radar's $radar_hz Hz, the default
configuration's message rate, ddsperf gives $slow_p50 µs one way at p50 ($slow_p99 µs
at p99): three hops $slow_hops_p50 µs ($slow_hops_p99 µs). A process woken ten times a
second starts each hop cold (caches, CPU idle states, the scheduler's
wake-up), which a 200 Hz ping-pong never does, so each chain is set beside
ddsperf at its own rate: the default configuration beside the $radar_hz Hz figure,
the event-driven 200 Hz chains beside the 200 Hz one.
With the default configuration — the tracker uses each plot as it arrives and
publishes the track it updated (publish_on_plot), the agent steps as soon as
a track that may matter arrives, at most every 10 ms (tick_on_track,
min_step_interval_s), its 20 Hz period a bound on the time between steps —
the p50 is $(f1 "$df_p50") µs ($df_ratio × the three hops at $radar_hz Hz, target ≤ 2:
$(at_most "$df_ratio" 2); $df_fast_ratio × the 200 Hz ones) and the p99 $(f1 "$df_p99") µs ($df99_ratio × their p99, target ≤ 3:
$(at_most "$df99_ratio" 3)), max $(f1 "$df_max") µs over $df_n commands (93.7 ms radar: the scans
sweep the phases of the tracker's 10 Hz scan and of the agent's period).
Tracker and agent handle their data on Cyclone's receive thread
(receive_in_listener); with receive_in_listener false, each waking its own
thread for the data, the default's p50 is $(f1 "$dl_p50") µs (p99 $(f1 "$dl_p99") µs) and
the pure event-driven p50 $(f1 "$el_p50") µs (p99 $(f1 "$el_p99") µs, $el_n commands).
Pure event-driven (min_step_interval_s 0, a 200 Hz radar, in listeners) the chain's p50
is $(f1 "$ev_p50") µs: $p50_ratio × the three hops (target ≤ 1.5: $met); p99 $(f1 "$ev_p99") µs,
max $(f1 "$ev_max") µs over $ev_n commands, the probe reading the states only. In a second
run the probe also reads the plots and the tracks ($st_n samples, p50 $(f1 "$st_p50") µs: two
more readers), which decomposes the p50 by stage: the plot reaches the probe $(f1 "$st_plot") µs after its
stamp (the traffic simulator stamps a scan when it takes it, just before
writing: one hop), the track $(stage "$st_track" "$st_plot") µs later (the tracker's wake-up, take, one
Kalman update, publication and a hop) and the command $(stage "$st_p50" "$st_track") µs after the track
(the agent's wake-up, take, one control step and a hop). Each stage costs a
process wake-up on a 2-core machine; every write also goes to more readers
than ddsperf's one (the tracker reads the states too; in the stage run the
probe reads everything), and their processes wake on the same two cores; in
this virtual machine each wake-up is mostly kernel time (perf: pvm_irq_enable
in the receive and main threads), not our code. With a
second agent the p50 is $(f1 "$e2_p50") µs: each track then wakes two agents
and each of their states two more processes.
With the periodic loops instead (publish_on_plot: false, tick_on_track: false;
tracker 10 Hz, agents 20 Hz) the p50 is
$(us_to_ms "$pe_p50") ms and the mean $(us_to_ms "$pe_mean") ms over $pe_n commands: $waits_ms ms more than the
event-driven mean, which is the wait for the tracker's next publish cycle
(uniform over 0–100 ms, mean 50 ms) plus the wait for the agent's next
control tick (0–50 ms, mean 25 ms); the DDS hops are a fraction of a
millisecond of it.

EOF
log "rows appended to $out, notes to $out.notes"
