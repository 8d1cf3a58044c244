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
missions  wellclear-missions publishes a scenario's routes as Missions (compose)
verdict   wellclear-verdict  waits for the monitor's verdict of the run (compose)

Configuration: /etc/wellclear/{configs,scenarios,cyclonedds};
CYCLONEDDS_URI=file:///etc/wellclear/cyclonedds/compose.xml by default.
USAGE
}

service=${1:-help}
case "$service" in
  agent | traffic | tracker | monitor | record | replay | topic | sim | missions | verdict)
    exe=wellclear-$service ;;
  help | -h | --help) usage; exit 0 ;;
  *) echo "wellclear-entrypoint: unknown service '$service'" >&2; usage >&2; exit 2 ;;
esac
shift
# deploy/docker-compose.yml: the agent of the scenario's K-th vehicle
# (WELLCLEAR_VEHICLE_INDEX) stays on the ground when WELLCLEAR_AGENTS picks
# fewer vehicles; exit 0, which its restart policy (on-failure) leaves be.
agents=${WELLCLEAR_AGENTS:-0} index=${WELLCLEAR_VEHICLE_INDEX:-0}
if [[ $service == agent && $agents =~ ^[1-9][0-9]*$ && $index =~ ^[0-9]+$ && $index -gt $agents ]]; then
  echo "wellclear-entrypoint: vehicle $index not flown (WELLCLEAR_AGENTS=$agents)"
  exit 0
fi
if ! command -v "$exe" >/dev/null; then
  echo "wellclear-entrypoint: $exe is not in this image" >&2
  exit 2
fi
# exec: the service is PID 1's only child of interest and gets SIGTERM from
# `docker stop` directly (compose runs it with init: true to reap others).
exec "$exe" "$@"
