#!/usr/bin/env bash
# The wellclear demo on this machine: traffic (simulated obstacles, a radar,
# an SBS-1 feed), tracker, monitor with the live dashboard, a recorder and
# one agent per vehicle of the scenario, all on the loopback DDS
# configuration. Installs what is missing and builds the release preset first.
#
#   deploy/demo.sh                      run until Ctrl-C
#   deploy/demo.sh --duration 120       stop after 120 s; exit 0 if every vehicle
#                                       arrived and no CONFLICT/COLLISION happened
#   deploy/demo.sh --scenario FILE      another scenario (default deploy/scenarios/demo.textproto)
#   deploy/demo.sh --agents N           only the first N vehicles of the scenario
#   deploy/demo.sh --headless           no browser hints
#   deploy/demo.sh --http-port P        dashboard port (default 8080)
#   deploy/demo.sh --domain D           DDS domain (default 0)
#   deploy/demo.sh --run-dir DIR        logs, recording and alert history here (default runs/demo-<time>)
#   deploy/demo.sh --secure             DDS Security: each process with its identity from
#                                       $WELLCLEAR_PKI_DIR (default deploy/security/pki, made if missing)
#   deploy/demo.sh --feeds asterix      surveillance as ASTERIX (radar CAT048/CAT034, ADS-B
#                                       CAT021) and Remote ID over UDP instead of DDS plots
#                                       and SBS-1 (default: --feeds plots)
#   deploy/demo.sh --sectors SIDE       airspace sectors of SIDE m (docs/sectors.md): tracks and
#                                       vehicle states in the cells around each object
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
# shellcheck source=deploy/lib.sh
source deploy/lib.sh

scenario=deploy/scenarios/demo.textproto
agents=0 headless=0 secure=0 duration=0 http_port=8080 domain=0 run_dir="" feeds=plots sectors=0
usage() { sed -n '2,22p' "$0" | sed 's/^# \{0,1\}//'; }
need() { [[ $# -ge 2 && -n $2 ]] || { echo "demo.sh: $1 needs a value (see --help)" >&2; exit 2; }; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --scenario) need "$@"; scenario=$2; shift 2 ;;
    --agents) need "$@"; agents=$2; shift 2 ;;
    --headless) headless=1; shift ;;
    --secure) secure=1; shift ;;
    --duration) need "$@"; duration=$2; shift 2 ;;
    --http-port) need "$@"; http_port=$2; shift 2 ;;
    --domain) need "$@"; domain=$2; shift 2 ;;
    --run-dir) need "$@"; run_dir=$2; shift 2 ;;
    --feeds) need "$@"; feeds=$2; shift 2 ;;
    --sectors) need "$@"; sectors=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "demo.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
for n in agents duration http_port domain sectors; do
  [[ ${!n} =~ ^[0-9]+$ ]] || { echo "demo.sh: --${n//_/-} '${!n}': expected a whole number" >&2; exit 2; }
done
[[ -f $scenario ]] || { echo "demo.sh: --scenario '$scenario': no such file" >&2; exit 2; }
case "$feeds" in
  plots) traffic_config=deploy/configs/traffic_demo.textproto
         tracker_config=deploy/configs/tracker_demo.textproto ;;
  asterix) traffic_config=deploy/configs/traffic_demo_asterix.textproto
           tracker_config=deploy/configs/tracker_demo_asterix.textproto ;;
  *) echo "demo.sh: --feeds '$feeds': expected plots or asterix" >&2; exit 2 ;;
esac
scenario=$(cd "$(dirname "$scenario")" && pwd)/$(basename "$scenario")

# 1. Packages and binaries. cmake --build is the staleness check: it rebuilds
#    what changed and nothing else.
bash deploy/install-deps.sh --build
bin=build/release/bin
targets=(wellclear-traffic wellclear-tracker wellclear-monitor wellclear-record wellclear-replay wellclear-agent
         wellclear-topic wellclear-sim)
launcher=()
command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
if [[ ! -f build/release/CMakeCache.txt ]]; then
  echo "demo: configuring the release preset"
  cmake --preset release "${launcher[@]}" >/dev/null
fi
echo "demo: building ${targets[*]} (release; only what changed)"
# Progress: one line per 10 % of the build, and every error.
cmake --build --preset release -j "$(nproc)" --target "${targets[@]}" 2>&1 |
  awk '/error|Error/ { print; next }
       match($0, /^\[ *[0-9]+%\]/) { p = substr($0, 2, index($0, "%") - 2) + 0
                                     if (p >= last + 10) { print "demo: build " p "%"; last = p; fflush() } }' ||
  true
for t in "${targets[@]}"; do
  [[ -x $bin/$t ]] || { echo "demo: the build did not produce $bin/$t" >&2; exit 1; }
done

# 2. The vehicles, the ports, the run folder.
mapfile -t vehicles < <("$bin/wellclear-sim" vehicles "$scenario")
[[ ${#vehicles[@]} -gt 0 ]] || { echo "demo: $scenario has no vehicles" >&2; exit 2; }
if [[ $agents -gt 0 ]]; then
  [[ $agents -le ${#vehicles[@]} ]] ||
    { echo "demo: --agents $agents: the scenario has ${#vehicles[@]} vehicles" >&2; exit 2; }
  vehicles=("${vehicles[@]:0:$agents}")
fi
port_busy() { (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
sbs_port=$(sed -n 's/.*sbs_server.*port: *\([0-9]*\).*/\1/p' "$traffic_config")
for p in "$http_port" $sbs_port; do
  if port_busy "$p"; then
    echo "demo: port $p on 127.0.0.1 is in use (another demo running?); stop it or pick --http-port" >&2
    exit 1
  fi
done
# The UDP ports the tracker listens on (ASTERIX, Remote ID).
for p in $(sed -n 's/.*listen.*port: *\([0-9]*\).*/\1/p' "$tracker_config"); do
  if ss -Hlun "sport = :$p" 2>/dev/null | grep -q .; then
    echo "demo: udp port $p is in use (another demo running?); stop it first" >&2
    exit 1
  fi
done
run_dir=${run_dir:-runs/demo-$(date +%Y%m%d-%H%M%S)}
mkdir -p "$run_dir"
run_dir=$(cd "$run_dir" && pwd)

# Every DDS participant of the demo uses the loopback configuration
# (DESIGN.md §3, network rule).
export CYCLONEDDS_URI="file://$root/deploy/cyclonedds/loopback.xml"
if [[ $secure -eq 1 ]]; then
  # DDS Security (deploy/cyclonedds/secure.xml): the PKI is made when an
  # identity is missing, and must pass check-pki.sh (two separate CAs).
  export WELLCLEAR_PKI_DIR=${WELLCLEAR_PKI_DIR:-$root/deploy/security/pki}
  ids=(traffic tracker monitor recorder operator "${vehicles[@]}")
  # make-pki.sh keeps what exists and signs again only the documents whose
  # text changed (a newer make-pki.sh's permissions, e.g. sector partitions).
  bash deploy/security/make-pki.sh --out "$WELLCLEAR_PKI_DIR" --scenario "$scenario" >/dev/null
  bash deploy/security/check-pki.sh --pki "$WELLCLEAR_PKI_DIR" "${ids[@]}" | sed 's/^check-pki/demo/'
  CYCLONEDDS_URI+=",file://$root/deploy/cyclonedds/secure.xml"
fi
# The DDS Security identity of a process started as NAME (used with --secure).
identity() {
  case "$1" in
    agent-*) echo "${1#agent-}" ;;
    conflicts | mission-*) echo operator ;;
    *) echo "$1" ;;
  esac
}

# 3. The services. Each child's pid is kept; on exit every one still alive
#    gets SIGTERM, then SIGKILL after 10 s — no orphans, even when one died.
pids=() names=()
start() {  # start NAME CMD...: logs to RUN/NAME.log
  local name=$1; shift
  WELLCLEAR_DDS_IDENTITY=$(identity "$name") "$@" >"$run_dir/$name.log" 2>&1 &
  pids+=($!) names+=("$name")
}
stopping=0
stop_all() {
  [[ $stopping -eq 1 ]] && return
  stopping=1
  local alive=() pid
  for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null && alive+=("$pid"); done
  terminate_all 100 "${alive[@]}"
  wait "${pids[@]}" 2>/dev/null || true
}
trap 'stop_all' EXIT
trap 'echo; echo "demo: stopping"; exit 130' INT TERM

# With --sectors, each service's config with the sectors block, in the run
# folder (the scenario named by its absolute path).
monitor_config=deploy/configs/monitor.textproto agent_config=deploy/configs/agent_demo.textproto
record_flags=()
if [[ $sectors -gt 0 ]]; then
  mkdir -p "$run_dir/configs"
  sectored() {  # sectored FILE: its copy with the sectors block, printed
    local copy=$run_dir/configs/$(basename "$1")
    sed "s|^scenario: .*|scenario: \"$scenario\"|" "$1" >"$copy"
    echo "sectors { side_m: $sectors }" >>"$copy"
    echo "$copy"
  }
  traffic_config=$(sectored "$traffic_config") tracker_config=$(sectored "$tracker_config")
  monitor_config=$(sectored "$monitor_config") agent_config=$(sectored "$agent_config")
  record_flags=(--sectors)
fi

common=(--domain "$domain")
start traffic "$bin/wellclear-traffic" --config "$traffic_config" \
  --scenario "$scenario" "${common[@]}"
start tracker "$bin/wellclear-tracker" --config "$tracker_config" "${common[@]}"
start monitor "$bin/wellclear-monitor" --config "$monitor_config" \
  --http-port "$http_port" --history "$run_dir/alerts.sqlite" "${common[@]}"
start recorder "$bin/wellclear-record" --out "$run_dir/demo.wcr" "${record_flags[@]}" "${common[@]}"
# Every ConflictAlert sample on the bus, for the record (conflicts.log).
start conflicts "$bin/wellclear-topic" "${common[@]}" echo conflict
# The routes as Missions (transient local): the dashboard draws them, and a
# monitor started later still gets them. demo.sh is the scenario's operator.
while IFS= read -r mission; do
  id=$(sed 's/^{"vehicle_id":"\([^"]*\)".*/\1/' <<<"$mission")
  [[ " ${vehicles[*]} " == *" $id "* ]] || continue
  start "mission-$id" "$bin/wellclear-topic" "${common[@]}" pub mission --json "$mission" \
    --count 1 --linger -1
done < <("$bin/wellclear-sim" vehicles --missions "$scenario")
for id in "${vehicles[@]}"; do
  start "agent-$id" "$bin/wellclear-agent" --config "$agent_config" \
    --scenario "$scenario" --id "$id" "${common[@]}"
done

# The monitor's alert lines, as they happen (tail ends with this script).
touch "$run_dir/monitor.log"
tail -n +1 -F --pid=$$ "$run_dir/monitor.log" 2>/dev/null |
  grep --line-buffered -E 'alert (begin|end)' | sed -u 's/^.*\] \[info\] /demo: /' &

echo "demo: ${#vehicles[@]} agents (${vehicles[*]}), scenario $(basename "$scenario"), feeds $feeds, DDS domain $domain$([[ $sectors -gt 0 ]] && echo ", sectors of $sectors m")"
echo "demo: logs and recording in $run_dir"
echo "demo: dashboard http://127.0.0.1:$http_port/"
if [[ $headless -eq 0 ]]; then
  echo "demo: open the dashboard in a browser on this machine; Ctrl-C stops everything"
fi

# 4. Run: until Ctrl-C, or for --duration seconds. A service that dies ends
#    the demo with its log.
started=$SECONDS
died=""
while [[ $duration -eq 0 || $((SECONDS - started)) -lt $duration ]]; do
  for i in "${!pids[@]}"; do
    if ! kill -0 "${pids[$i]}" 2>/dev/null; then died=${names[$i]}; break 2; fi
  done
  sleep 1
done
# 5. The verdict (--duration), the monitor's own (GET /api/verdict, asked
#    by the script the compose demo's verdict container runs): every
#    vehicle ARRIVED and no ConflictAlert sample was CONFLICT or COLLISION.
verdict=""
if [[ -z $died && $duration -gt 0 ]]; then
  verdict=$(bash docker/verdict.sh --monitor "127.0.0.1:$http_port" --timeout 0) && passed=1 || passed=0
fi
stop_all
if [[ -n $died ]]; then
  echo "demo: $died stopped unexpectedly after $((SECONDS - started)) s; its last lines:" >&2
  tail -n 20 "$run_dir/$died.log" >&2
  exit 1
fi

[[ $duration -gt 0 ]] || exit 0
echo "demo: ${verdict#verdict: }; logs in $run_dir"
[[ $passed -eq 1 ]]
