#!/usr/bin/env bash
# The docker compose deployment end to end (issue 9): builds the image from
# this tree, starts deploy/docker-compose.yml under a project name of its own,
# waits (bounded) until the monitor's /api/snapshot shows every vehicle
# ARRIVED, and checks that no alert of the run reached CONFLICT or COLLISION,
# that the recording holds every arrival and that every container is
# healthy; then `down -v`.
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
  -h | --help) awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "$0"; exit 0 ;;
  "") ;;
  *) echo "compose_test: unknown option '$1' (see --help)" >&2; exit 2 ;;
esac
readonly project_prefix=wellclear-test-
project="$project_prefix$$"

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
export WELLCLEAR_IMAGE=$image WELLCLEAR_DASHBOARD_PORT=

# Projects of runs killed before their cleanup (ctest's timeout): their
# containers would restart forever. Their pid is gone.
for stale in $(docker ps -a --filter "label=com.docker.compose.project" \
  --format '{{.Label "com.docker.compose.project"}}' | grep -E "^$project_prefix[0-9]+$" | sort -u); do
  kill -0 "${stale#"$project_prefix"}" 2>/dev/null && continue
  log "removing $stale, left by a killed run"
  "${compose[@]}" -p "$stale" -f deploy/docker-compose.yml down -v --remove-orphans >/dev/null 2>&1 || true
done

compose+=(-p "$project" -f deploy/docker-compose.yml)
work=$(mktemp -d /tmp/wellclear-compose.XXXXXX)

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
  # Bounded below ctest's TIMEOUT so that the cleanup still runs.
  timeout 1500 docker build -f docker/Dockerfile -t "$image" . >"$work/build.log" 2>&1 ||
    { tail -n 40 "$work/build.log" >&2; fail "docker build (or longer than 1500 s)"; }
  log "built $image ($(docker image inspect -f '{{.Size}}' "$image" | numfmt --to=iec))"
fi

"${compose[@]}" up -d --no-build >"$work/up.log" 2>&1 || { cat "$work/up.log" >&2; fail "compose up"; }
log "up: $("${compose[@]}" ps --services | paste -sd' ')"

# The dashboard on a free port of the host's 127.0.0.1 (an empty
# WELLCLEAR_DASHBOARD_PORT lets Docker choose).
url="http://$("${compose[@]}" port monitor 8080)"
log "dashboard at $url"

deadline=$((SECONDS + arrive_timeout_s))
while :; do
  curl -fsS -m 2 "$url/api/snapshot" >"$work/snapshot.json" 2>/dev/null || : >"$work/snapshot.json"
  # Each vehicle's mode as the monitor sees it, e.g. "uav1=ARRIVED uav2=EN_ROUTE".
  modes=$(jq -r '[.vehicles[] | "\(.vehicle_id)=\(.mode)"] | join(" ")' "$work/snapshot.json" 2>/dev/null || true)
  arrived=0
  for v in "${vehicles[@]}"; do [[ " $modes " == *" $v=ARRIVED "* ]] && arrived=$((arrived + 1)); done
  [[ $arrived -eq ${#vehicles[@]} ]] && break
  [[ $SECONDS -lt $deadline ]] || fail "not every vehicle ARRIVED within ${arrive_timeout_s} s: ${modes:-no snapshot}"
  sleep 1
done
log "every vehicle ARRIVED: $modes"
log "monitor: $(jq -c '.separation' "$work/snapshot.json")"

# No CONFLICT or COLLISION in any alert of the run (the monitor's history).
curl -fsS -m 5 "$url/api/alerts?since=0" >"$work/alerts.json" || fail "GET /api/alerts?since=0"
levels=$(jq -r '[.events[].worst_level] | group_by(.) | map("\(.[0]):\(length)") | join(" ")' "$work/alerts.json")
log "alert events by worst level: ${levels:-none}"
bad=$(jq -c '[.events[] | select(.worst_level == "CONFLICT" or .worst_level == "COLLISION")]' "$work/alerts.json")
[[ $bad == "[]" ]] || fail "CONFLICT or COLLISION alerts: $bad"

# The recorder's file holds every vehicle's states up to its arrival.
"${compose[@]}" exec -T recorder wellclear-replay --log-level off --print --topics vehicle_state \
  /var/lib/wellclear/recordings/compose.wclog >"$work/recorded.jsonl" || fail "wellclear-replay --print"
recorded=$(jq -r -s '[.[].sample | select(.mode == "ARRIVED") | .vehicle_id] | unique | join(" ")' \
  "$work/recorded.jsonl")
log "recording: $(wc -l <"$work/recorded.jsonl") vehicle states, ARRIVED: $recorded"
[[ $recorded == "$(printf '%s\n' "${vehicles[@]}" | sort | paste -sd' ')" ]] ||
  fail "the recording lacks the arrival of some vehicle: '$recorded'"

for c in $("${compose[@]}" ps -q); do
  health=$(docker inspect -f '{{.Name}} {{.State.Status}} {{if .State.Health}}{{.State.Health.Status}}{{else}}no-healthcheck{{end}} restarts={{.RestartCount}}' "$c")
  [[ $health == *" running healthy restarts=0" ]] || fail "container not healthy: $health"
done
log "every container running and healthy, none restarted; PASS"
