#!/bin/bash
# The image's ENTRYPOINT: the first argument names the service, the rest are
# its own arguments (each executable's --help lists them).
#
#   docker run --rm wellclear tracker --config /etc/wellclear/configs/tracker.textproto
#   docker run --rm wellclear topic echo status --count 1 --timeout 5
#   docker run --rm wellclear help
set -euo pipefail

usage() {
  cat <<'USAGE'
usage: wellclear-entrypoint SERVICE [ARGS...]

SERVICE   executable         what
agent     wellclear-agent    one vehicle flying its route with the avoidance law
traffic   wellclear-traffic  simulated obstacles and radars
tracker   wellclear-tracker  plots into tracks
monitor   wellclear-monitor  conflict monitor and dashboard
record    wellclear-record   records the topics to a file
replay    wellclear-replay   plays a recording back onto the bus
topic     wellclear-topic    list, echo and publish topics
sim       wellclear-sim      the offline simulator

Configuration: /etc/wellclear/{configs,scenarios,cyclonedds};
CYCLONEDDS_URI=file:///etc/wellclear/cyclonedds/compose.xml by default.
USAGE
}

service=${1:-help}
case "$service" in
  agent | traffic | tracker | monitor | record | replay | topic | sim) exe=wellclear-$service ;;
  help | -h | --help) usage; exit 0 ;;
  *) echo "wellclear-entrypoint: unknown service '$service'" >&2; usage >&2; exit 2 ;;
esac
shift
if ! command -v "$exe" >/dev/null; then
  echo "wellclear-entrypoint: $exe is not in this image" >&2
  exit 2
fi
# exec: the service is PID 1's only child of interest and gets SIGTERM from
# `docker stop` directly (compose runs it with init: true to reap others).
exec "$exe" "$@"
