#!/bin/bash
# Container healthcheck: healthy when the service's own ServiceStatus is on
# the bus in state RUNNING or DEGRADED (DEGRADED services still do their
# job, e.g. an agent holding in FAILSAFE) and, with --http, when its HTTP
# server answers GET /api/snapshot with 200. Uses wellclear-topic, so it tests
# what matters: the process is alive, its participant is discovered over the
# compose network and it publishes. The image has no curl: HTTP by bash's
# /dev/tcp.
#
#   wellclear-healthcheck SERVICE_ID [--http PORT]
#
# SERVICE_ID is an extended regular expression, e.g. 'recorder-[0-9]+'.
set -euo pipefail

usage() { sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
[[ $# -eq 1 || ($# -eq 3 && $2 == --http) ]] || usage
[[ $1 != -h && $1 != --help ]] || usage
id=$1
port=${3:-}

# Status is reliable keep-last-1 and republished at least once a second, so
# 4 s always hold one sample of a live service. (The output is read whole:
# grep -q on a pipe would end wellclear-topic by SIGPIPE and fail the check
# under pipefail.)
samples=$(wellclear-topic --log-level off echo status --timeout 4)
grep -q -E "\"service_id\":\"$id\".*\"state\":\"(RUNNING|DEGRADED)\"" <<<"$samples"

if [[ -n $port ]]; then
  exec 3<>"/dev/tcp/127.0.0.1/$port"
  printf 'GET /api/snapshot HTTP/1.0\r\nHost: localhost\r\n\r\n' >&3
  read -r -t 5 status_line <&3
  [[ $status_line == HTTP/1.[01]\ 200* ]]
fi
