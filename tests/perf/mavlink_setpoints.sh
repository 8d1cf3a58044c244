#!/usr/bin/env bash
# The agent's MAVLink setpoint stream at 20 Hz (the MAVLink issue, speed
# section): one wellclear-agent with backend MAVLINK flying a fake PX4
# (tests/mavlink/fake_autopilot.js on npm's node-mavlink) over UDP on
# 127.0.0.1, measured from the agent's own send stamps.
#
#   mavlink_setpoints.sh --bin BIN_DIR --out ROWS_FILE [--seconds S]
#                        [--domain N] [--peer PEER_DIR]
#
#   --seconds S     how long to fly once the agent has OFFBOARD (default 30)
#   --domain N      DDS domain (default $WELLCLEAR_TEST_DOMAIN, else 59)
#   --peer DIR      node-mavlink's installation (default BIN_DIR/../mavlink-peer,
#                   installed there by tests/mavlink/peer/setup.sh when missing)
#
# The fake starts in POSCTL at its EKF origin, (1000, 1000) m in the airspace
# frame; the agent streams SET_POSITION_TARGET_LOCAL_NED at 20 Hz, gets
# OFFBOARD after about 1.2 s, flies 30 m east to its one waypoint (about 6 s)
# and holds there, the setpoints flowing on. S seconds after OFFBOARD the
# agent gets SIGTERM and logs its intervals (histogram of 0.1 ms bins: a
# quantile is its bin's upper edge); the rows are the interval p50 and p99
# and the jitter |interval - 50 ms| at p99 (target <= 5 ms on a quiet
# machine). The agent's DDS participant runs on deploy/cyclonedds/loopback.xml.
# Appends Markdown rows | figure | value | baseline | ratio | target | met? |
# command | to ROWS_FILE and a paragraph (with the load average) to
# ROWS_FILE.notes. Progress on stderr; exits 1 when the measurement fails
# (the target missed is a "no" in the table, not a failure), 2 for a usage
# error. About S + 5 s; every process it started is stopped on exit.
# shellcheck disable=SC2119  # check_alive is called without a PID to spare
set -euo pipefail

name=mavlink_setpoints
domain=${WELLCLEAR_TEST_DOMAIN:-59}
# shellcheck source=tests/perf/e2e_lib.sh
source "$(dirname "$0")/e2e_lib.sh"

usage() { sed -n '2,27p' "$0" | sed 's/^# \{0,1\}//'; }
usage_error() { echo "$name: $*" >&2; exit 2; }
seconds=30 peer=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --bin | --out | --seconds | --domain | --peer)
      [[ $# -ge 2 ]] || usage_error "$1 needs a value (see --help)" ;;&
    --bin) bin_dir=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --peer) peer=$2; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    *) usage_error "unknown option '$1' (see --help)" ;;
  esac
done
[[ -n $bin_dir && -n $out ]] || usage_error "--bin and --out are required (see --help)"
[[ $seconds =~ ^[0-9]+$ && $seconds -ge 1 && $seconds -le 3600 ]] ||
  usage_error "--seconds: not a whole number of seconds from 1 to 3600: '$seconds'"
[[ $domain =~ ^[0-9]+$ && $domain -le 230 ]] || usage_error "--domain: not a domain id: '$domain'"
[[ -x $bin_dir/wellclear-agent ]] || usage_error "not an executable: '$bin_dir/wellclear-agent'"
[[ -n $peer ]] || peer=$(dirname "$bin_dir")/mavlink-peer
node=$(command -v node) || die "needs node (Debian nodejs)"
command -v jq >/dev/null || die "needs jq"
fake_js=$source_dir/tests/mavlink/fake_autopilot.js
if [[ ! -f $peer/node_modules/node-mavlink/package.json ]]; then
  log "node-mavlink not in $peer: tests/mavlink/peer/setup.sh $(dirname "$peer")"
  [[ $(basename "$peer") == mavlink-peer ]] || die "--peer $peer: not a setup.sh installation"
  bash "$source_dir/tests/mavlink/peer/setup.sh" "$(dirname "$peer")" >&2 ||
    die "could not install node-mavlink into $peer"
fi
cmd="tests/perf/mavlink_setpoints.sh --bin $bin_dir --out ROWS --seconds $seconds"

# A UDP port of 127.0.0.1 free a moment ago: the agent listens there, the fake
# sends to it from a port of its own.
port=$(python3 -c 'import socket
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.bind(("127.0.0.1", 0))
print(s.getsockname()[1])') || die "could not find a free UDP port"
cat >"$work/agent.textproto" <<EOF
id: "uav1"
route { x: 1030 y: 1000 }
max_speed_mps: 6
gain_l: 5
safety_radius_m: 5
avoidance_radius_m: 7.5
backend: MAVLINK
origin { latitude_deg: 48.3538 longitude_deg: 11.7861 height_m: 453 }
mavlink { udp_listen { port: $port } altitude_m: 20 }
EOF

log "fake PX4 and agent on UDP 127.0.0.1:$port, DDS domain $domain, $seconds s after OFFBOARD"
start fake "$node" "$fake_js" "$peer" "$port"
fake_pid=$started_pid
start agent "$bin_dir/wellclear-agent" --config "$work/agent.textproto" --domain "$domain"
agent_pid=$started_pid

# wait_for_log LOG_NAME TEXT TIMEOUT_S: until TEXT is in its stderr.
wait_for_log() {
  local i
  for i in $(seq $(($3 * 10))); do
    grep -qF -- "$2" "$work/$1.err" && return 0
    check_alive
    sleep 0.1
  done
  tail_err agent; tail_err fake
  die "no '$2' from $1 within $3 s"
}
wait_for_log agent "CONNECTING -> ACTIVE" 20
log "the agent has OFFBOARD; flying $seconds s"
sleep "$seconds"
check_alive
read -r load1 load5 load15 _ </proc/loadavg

# The agent's summary, then the fake's view (its mode, the setpoints it got),
# asked at once: it leaves OFFBOARD only 1 s after the last setpoint.
kill -TERM "$agent_pid"
agent_rc=0
wait "$agent_pid" || agent_rc=$?
[[ $agent_rc -eq 0 ]] || { tail_err agent; die "the agent exited $agent_rc after SIGTERM"; }
kill -USR2 "$fake_pid"
fake_stats=""
for _ in $(seq 20); do
  sleep 0.1
  fake_stats=$(grep '"mode"' "$work/fake.out" | tail -n 1 || true)
  [[ -n $fake_stats ]] && break
done
stop_all

num='[0-9.e+-]+'
line=$(grep -oE "mavlink: setpoints [0-9]+, interval p50 $num ms, p99 $num ms, max $num ms over [0-9]+; jitter \(\|interval - $num ms\|\) p50 $num ms, p99 $num ms" \
  "$work/agent.err" | tail -n 1 || true)
[[ -n $line ]] || { tail_err agent; die "no 'mavlink: setpoints ...' line in the agent's log"; }
log "agent: $line"
read -r sent p50 p99 max intervals period jit50 jit99 < <(
  sed -E "s/^mavlink: setpoints ([0-9]+), interval p50 ($num) ms, p99 ($num) ms, max ($num) ms over ([0-9]+); jitter \(\|interval - ($num) ms\|\) p50 ($num) ms, p99 ($num) ms$/\1 \2 \3 \4 \5 \6 \7 \8/" <<<"$line")
((intervals > 0)) || die "no setpoint interval measured: $line"
arrived=no
grep -qF "at the last waypoint" "$work/agent.err" && arrived=yes
[[ -n $fake_stats ]] || fake_stats='{}'
fake_mode=$(jq -r '.mode // "?"' <<<"$fake_stats" 2>/dev/null || echo "?")
fake_setpoints=$(jq -r '.setpoints // "?"' <<<"$fake_stats" 2>/dev/null || echo "?")
target=5
met=$(awk -v x="$jit99" -v t="$target" 'BEGIN { print (x <= t ? "yes" : "no") }')
f1() { awk -v x="$1" 'BEGIN { printf "%.1f", x }'; }

row "MAVLink setpoint interval p50, 20 Hz, the agent's send stamps (fake PX4 over UDP loopback, $intervals intervals, ${seconds} s after OFFBOARD)" \
  "$(f1 "$p50") ms" "—" "—" "—" "—" "\`$cmd\`"
row "MAVLink setpoint interval p99 (max $(f1 "$max") ms)" \
  "$(f1 "$p99") ms" "—" "—" "—" "—" "\`$cmd\`"
row "MAVLink setpoint jitter p99, \\|interval − $(f1 "$period") ms\\| (p50 $(f1 "$jit50") ms)" \
  "$(f1 "$jit99") ms" "—" "—" "≤ $target ms (quiet machine)" "$met" "\`$cmd\`"

cat >>"$out.notes" <<EOF
MAVLink setpoints (tests/perf/mavlink_setpoints.sh): one wellclear-agent
(backend MAVLINK, PX4) flying tests/mavlink/fake_autopilot.js over UDP on
127.0.0.1 for $seconds s after it got OFFBOARD (arrived at its waypoint 30 m
away: $arrived; then holding, the setpoints flowing on). From the agent's own
send stamps (monotonic clock, taken when a SET_POSITION_TARGET_LOCAL_NED is
handed to the socket) it sent $sent setpoints: $intervals intervals with p50 $(f1 "$p50") ms,
p99 $(f1 "$p99") ms and max $(f1 "$max") ms; the jitter |interval − $(f1 "$period") ms| had p50 $(f1 "$jit50") ms and
p99 $(f1 "$jit99") ms (target ≤ $target ms on a quiet machine: $met). The quantiles are the upper
edges of 0.1 ms bins. The fake autopilot had received $fake_setpoints of the $sent setpoints
(mode $fake_mode) once the agent had stopped. Load average (1, 5, 15 min) at
the end of the window: $load1 $load5 $load15, on $(nproc) CPUs.

EOF
log "rows appended to $out, notes to $out.notes"
