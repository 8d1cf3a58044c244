#!/usr/bin/env bash
# The docker compose deployment end to end (issue 9): builds the image from
# this tree, starts deploy/docker-compose.yml under a project name of its own,
# waits (bounded) until every vehicle is ARRIVED, and checks that no vehicle
# came into conflict and that every container is healthy; then `down -v`.
# On failure it prints each container's last log lines. Always cleans up.
#
#   tests/docker/compose_test.sh                 build the image, then test it
#   tests/docker/compose_test.sh --image IMAGE   test an image built before
#
# Installs what is missing (deploy/install-deps.sh), starts dockerd when it is
# not running, and builds debian:bookworm-slim without a registry
# (tests/docker/base-image.sh). Needs root.
set -euo pipefail
cd "$(dirname "$0")/../.."

readonly arrive_timeout_s=120
readonly vehicles=(uav1 uav2 uav3)
image=wellclear:test
build_image=true
case "${1:-}" in
  --image) [[ $# -eq 2 ]] || { echo "compose_test: --image needs an image" >&2; exit 2; }
           image=$2; build_image=false ;;
  -h | --help) sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  "") ;;
  *) echo "compose_test: unknown option '$1' (see --help)" >&2; exit 2 ;;
esac
project="wellclear-test-$$"
work=$(mktemp -d /tmp/wellclear-compose.XXXXXX)

log() { echo "compose_test: $* ($SECONDS s)"; }
fail() { echo "compose_test: FAIL: $*" >&2; exit 1; }

bash deploy/install-deps.sh
if ! docker info >/dev/null 2>&1; then
  log "starting dockerd (log /tmp/wellclear-dockerd.log)"
  setsid dockerd >/tmp/wellclear-dockerd.log 2>&1 </dev/null &
  for _ in $(seq 60); do docker info >/dev/null 2>&1 && break; sleep 0.5; done
  docker info >/dev/null 2>&1 || { tail -n 20 /tmp/wellclear-dockerd.log >&2; fail "dockerd did not start"; }
fi
if docker compose version >/dev/null 2>&1; then
  compose=(docker compose)
else
  compose=(docker-compose)
fi
compose+=(-p "$project" -f deploy/docker-compose.yml)
export WELLCLEAR_IMAGE=$image

cleanup() {
  local rc=$?
  trap - EXIT
  if [[ $rc -ne 0 ]]; then
    for c in $("${compose[@]}" ps -q 2>/dev/null); do
      echo "---- $(docker inspect -f '{{.Name}} {{.State.Status}} health={{if .State.Health}}{{.State.Health.Status}}{{end}}' "$c")"
      docker logs --tail 25 "$c" 2>&1
    done
  fi
  "${compose[@]}" down -v --remove-orphans >"$work/down.log" 2>&1 || cat "$work/down.log" >&2
  rm -rf "$work"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

if $build_image; then
  bash tests/docker/base-image.sh
  log "building $image"
  docker build -f docker/Dockerfile -t "$image" . >"$work/build.log" 2>&1 ||
    { tail -n 40 "$work/build.log" >&2; fail "docker build"; }
  log "built $image ($(docker image inspect -f '{{.Size}}' "$image" | numfmt --to=iec))"
fi

"${compose[@]}" up -d --no-build >"$work/up.log" 2>&1 || { cat "$work/up.log" >&2; fail "compose up"; }
log "up: $("${compose[@]}" ps --services | paste -sd' ')"

# Every vehicle state from here on, one JSON object per sample, read inside
# the compose network (DDS stays there).
"${compose[@]}" exec -T tracker wellclear-topic --log-level off echo vehicle_state \
  >"$work/states.jsonl" 2>"$work/observer.log" &
observer=$!

deadline=$((SECONDS + arrive_timeout_s))
while :; do
  # The newest mode of each vehicle, e.g. "uav1=ARRIVED uav2=EN_ROUTE".
  modes=$(jq -r -s 'map({(.vehicle_id): .mode}) | add // {} | to_entries |
    map("\(.key)=\(.value)") | join(" ")' "$work/states.jsonl" 2>/dev/null || true)
  arrived=0
  for v in "${vehicles[@]}"; do [[ " $modes " == *" $v=ARRIVED "* ]] && arrived=$((arrived + 1)); done
  [[ $arrived -eq ${#vehicles[@]} ]] && break
  kill -0 "$observer" 2>/dev/null || { cat "$work/observer.log" >&2; fail "the observer exited"; }
  [[ $SECONDS -lt $deadline ]] || fail "not every vehicle ARRIVED within ${arrive_timeout_s} s: $modes"
  sleep 1
done
kill "$observer" 2>/dev/null || true
wait "$observer" 2>/dev/null || true
log "every vehicle ARRIVED: $modes"

# No conflict: nearest_clearance_m (distance minus both radii) never reached
# 0 while an obstacle was near, in any sample seen.
worst=$(jq -r -s 'map(select(.nearest_obstacle_id != "")) | min_by(.nearest_clearance_m) // {} |
  "\(.vehicle_id // "-") \(.nearest_obstacle_id // "-") \(.nearest_clearance_m // "none")"' "$work/states.jsonl")
log "smallest clearance seen (vehicle obstacle metres): $worst"
read -r _ _ clearance <<<"$worst"
[[ $clearance == none ]] || awk -v c="$clearance" 'BEGIN { exit !(c > 0) }' ||
  fail "a vehicle came into conflict: $worst"

for c in $("${compose[@]}" ps -q); do
  health=$(docker inspect -f '{{.Name}} {{.State.Status}} {{if .State.Health}}{{.State.Health.Status}}{{else}}no-healthcheck{{end}} restarts={{.RestartCount}}' "$c")
  [[ $health == *" running healthy restarts=0" ]] || fail "container not healthy: $health"
done
log "every container running and healthy, none restarted; PASS"
