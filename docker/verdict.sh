#!/bin/bash
# The demo's verdict from inside the compose network, as `deploy/demo.sh
# --duration` prints it: waits until the monitor's /api/verdict is final
# (every vehicle ARRIVED, or a CONFLICT/COLLISION sample) and prints its
# line. Exit 0 on PASS; 1 on FAIL or when no final verdict came within
# --timeout seconds (the last line printed says why).
#
#   docker-compose -f deploy/docker-compose.yml run --rm verdict
#   wellclear-verdict [--monitor HOST:PORT] [--timeout S]   (default monitor:8080, 300 s)
#
# The image has no curl: HTTP/1.0 by bash's /dev/tcp.
set -uo pipefail

monitor=monitor:8080 timeout_s=300
usage() { sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --monitor) [[ $# -ge 2 ]] || { echo "verdict: --monitor needs HOST:PORT" >&2; exit 2; }
               monitor=$2; shift 2 ;;
    --timeout) [[ $# -ge 2 && $2 =~ ^[0-9]+$ ]] || { echo "verdict: --timeout needs whole seconds" >&2; exit 2; }
               timeout_s=$2; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    *) echo "verdict: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ $monitor == *:* ]] || { echo "verdict: --monitor '$monitor': expected HOST:PORT" >&2; exit 2; }
host=${monitor%:*} port=${monitor##*:}

# The body of GET /api/verdict, or nothing.
fetch() {
  { exec 3<>"/dev/tcp/$host/$port"; } 2>/dev/null || return 1
  printf 'GET /api/verdict HTTP/1.0\r\nHost: %s\r\n\r\n' "$host" >&3
  local response
  response=$(timeout 5 cat <&3)
  exec 3<&-
  [[ $response == HTTP/1.[01]\ 200* ]] || return 1
  printf '%s' "${response#*$'\r\n\r\n'}"
}
field() { sed -n "s/.*\"$1\":\"\\([^\"]*\\)\".*/\\1/p" <<<"$2"; }

start=$SECONDS last_print=-10 line=""
while :; do
  body=$(fetch) || body=""
  verdict=$(field verdict "$body") line=$(field line "$body")
  case "$verdict" in
    PASS) echo "verdict: $line"; exit 0 ;;
    FAIL) echo "verdict: $line"; exit 1 ;;
  esac
  elapsed=$((SECONDS - start))
  if [[ $elapsed -ge $timeout_s ]]; then
    # e.g. "FAIL: not final after 313 s: 5/6 vehicles arrived (not: uav3), ..."
    if [[ -n $line ]]; then
      echo "verdict: FAIL: ${line/#PENDING/not final}"
    else
      echo "verdict: FAIL: the monitor at $monitor did not answer within $timeout_s s"
    fi
    exit 1
  fi
  if [[ $((elapsed - last_print)) -ge 10 ]]; then
    echo "verdict: waiting ($elapsed s): ${line:-the monitor at $monitor does not answer yet}"
    last_print=$elapsed
  fi
  sleep 1
done
