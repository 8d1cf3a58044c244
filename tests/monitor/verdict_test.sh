#!/usr/bin/env bash
# The run's verdict end to end (issue 27): a real wellclear-monitor on the
# loopback DDS configuration, vehicle states and a mission published by
# wellclear-topic, judged by docker/verdict.sh — the script the compose
# demo's verdict container and deploy/demo.sh --duration run — through
# GET /api/verdict:
#   nothing heard             -> not final: exit 1 at its timeout, 0/0 arrived
#   a mission, uav1 EN_ROUTE  -> not final: 0/1 (not: uav1)
#   uav1 ARRIVED              -> PASS, 1/1, exit 0
#   uav2 on top of uav1       -> FAIL at once (COLLISION samples), exit 1
#
#   tests/monitor/verdict_test.sh BIN_DIR
set -euo pipefail
cd "$(dirname "$0")/../.."
[[ $# -eq 1 && -x $1/wellclear-monitor ]] || { echo "usage: $0 BIN_DIR" >&2; exit 2; }
bin=$1
domain=${WELLCLEAR_TEST_DOMAIN:-66}
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$PWD/deploy/cyclonedds/loopback.xml}
# shellcheck source=deploy/lib.sh
source deploy/lib.sh
work=$(mktemp -d /tmp/wellclear-verdict.XXXXXX)
pids=()
trap 'terminate_all 50 "${pids[@]}"; rm -rf "$work"' EXIT
fail() { echo "verdict_test: FAIL: $*" >&2; tail -n 20 "$work/monitor.log" >&2; exit 1; }

port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')
"$bin/wellclear-monitor" --config deploy/configs/monitor.textproto --domain "$domain" \
  --http-port "$port" --history "" >"$work/monitor.log" 2>&1 &
pids+=($!)
verdict() {  # verdict TIMEOUT: the script's last line in $line, its exit code in $rc
  rc=0
  bash docker/verdict.sh --monitor "127.0.0.1:$port" --timeout "$1" >"$work/verdict.out" || rc=$?
  line=$(tail -n 1 "$work/verdict.out")
}
# pub NAME ARGS...: a publisher until the end of the test (or kill_pub NAME).
declare -A publisher
pub() { local name=$1; shift; "$bin/wellclear-topic" --log-level warn --domain "$domain" pub "$@" >/dev/null 2>&1 &
        pids+=($!); publisher[$name]=$!; }
kill_pub() { kill "${publisher[$1]}"; wait "${publisher[$1]}" 2>/dev/null || true; }
state() {  # state ID X MODE: VehicleState JSON
  echo "{\"vehicle_id\":\"$1\",\"position\":{\"x\":$2,\"y\":0},\"mode\":\"$3\"}"
}

verdict 6
echo "nothing heard: $line"
[[ $rc -eq 1 && $line == "verdict: FAIL: not final after "*" s: 0/0 vehicles arrived, "* ]] || fail "$line (exit $rc)"

pub mission mission --json '{"vehicle_id":"uav1","waypoints":[{"x":100,"y":0}]}' --count 1 --linger -1
pub en_route vehicle_state --json "$(state uav1 0 EN_ROUTE)" --rate 10 --count 0
sleep 1.5
verdict 2
echo "uav1 en route: $line"
[[ $rc -eq 1 && $line == *" 0/1 vehicles arrived (not: uav1), "* ]] || fail "$line (exit $rc)"

kill_pub en_route
pub arrived vehicle_state --json "$(state uav1 0 ARRIVED)" --rate 10 --count 0
verdict 10
echo "uav1 arrived: $line"
[[ $rc -eq 0 && $line == "verdict: PASS after "*" s: 1/1 vehicles arrived, "*"; CONFLICT samples 0, COLLISION samples 0" ]] ||
  fail "$line (exit $rc)"

pub collision vehicle_state --json "$(state uav2 0.3 ARRIVED)" --rate 10 --count 0
sleep 1.5  # PASS is final for the script: let the monitor hear uav2 first
verdict 10
echo "uav2 on uav1: $line"
[[ $rc -eq 1 && $line == "verdict: FAIL after "*" s: 2/2 vehicles arrived, "*", COLLISION samples "[1-9]* ]] ||
  fail "$line (exit $rc)"
echo "verdict_test: PASS"
