#!/bin/bash
# Container healthcheck: healthy when the service's own ServiceStatus is on
# the bus in state RUNNING or DEGRADED (DEGRADED services still do their
# job, e.g. an agent holding in FAILSAFE). Uses wellclear-topic, so it tests
# what matters: the process is alive, its participant is discovered over the
# compose network and it publishes.
#
#   wellclear-healthcheck SERVICE_ID [TIMEOUT_S]
set -euo pipefail

if [[ $# -lt 1 || $# -gt 2 || $1 == -h || $1 == --help ]]; then
  sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
fi
id=$1
timeout_s=${2:-4}
# Status is reliable keep-last-1 and republished at least once a second, so
# a few seconds always hold one sample of a live service.
# (The output is read whole: grep -q on a pipe would end wellclear-topic by
# SIGPIPE and fail the check under pipefail.)
samples=$(wellclear-topic --log-level off echo status --timeout "$timeout_s")
grep -q -E "\"service_id\":\"$id\".*\"state\":\"(RUNNING|DEGRADED)\"" <<<"$samples"
