#!/usr/bin/env bash
# The docker compose demo end to end (issues 9 and 27): builds the image from
# this tree and starts deploy/docker-compose.yml under a project name of its
# own — the demo scenario, one agent container per vehicle — then asserts
# what `deploy/demo.sh --duration` asserts, through `run --rm verdict` (the
# monitor's /api/verdict): every vehicle ARRIVED and no CONFLICT or
# COLLISION sample; and, from the monitor and the recorder, that at least
# three alert lifecycles began and ended, that the recording holds every
# arrival and that every container is running, healthy and never
# restarted. `down -v` must leave no container, network or volume of the
# project. Then WELLCLEAR_AGENTS=2: two vehicles fly, the others' containers
# exit 0, the verdict counts two.
# On failure it prints each container's last log lines. Always cleans up.
#
#   tests/docker/compose_test.sh                   build the image, then test it
#   tests/docker/compose_test.sh --image IMAGE     test an image built before
#   tests/docker/compose_test.sh --screenshot PNG  also shoot the dashboard 45 s
#                                                  in (headless Chromium; docs/images/update.sh)
#
# Installs what is missing (deploy/install-deps.sh), starts dockerd when it is
# not running, and builds debian:bookworm-slim without a registry
# (tests/docker/base-image.sh). Needs root.
set -euo pipefail
cd "$(dirname "$0")/../.."

readonly verdict_timeout_s=360
image=wellclear:test
build_image=true
screenshot=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --image) [[ $# -ge 2 ]] || { echo "compose_test: --image needs an image" >&2; exit 2; }
             image=$2; build_image=false; shift 2 ;;
    --screenshot) [[ $# -ge 2 ]] || { echo "compose_test: --screenshot needs a file" >&2; exit 2; }
                  screenshot=$(realpath -m "$2"); shift 2 ;;
    -h | --help) awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "$0"; exit 0 ;;
    *) echo "compose_test: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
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
  timeout 1800 docker build -f docker/Dockerfile -t "$image" . >"$work/build.log" 2>&1 ||
    { tail -n 40 "$work/build.log" >&2; fail "docker build (or longer than 1800 s)"; }
  log "built $image ($(docker image inspect -f '{{.Size}}' "$image" | numfmt --to=iec))"
fi

# up_and_judge N: `up -d` with WELLCLEAR_AGENTS=N (0 = every vehicle), then
# the verdict container's line, which must be PASS with N vehicles arrived.
up_and_judge() {
  WELLCLEAR_AGENTS=$1 "${compose[@]}" up -d --no-build >"$work/up.log" 2>&1 ||
    { cat "$work/up.log" >&2; fail "compose up"; }
  log "up (WELLCLEAR_AGENTS=$1): $("${compose[@]}" ps -q | wc -l) containers"
  url="http://$("${compose[@]}" port monitor 8080)"
  log "dashboard at $url"
  # Its own pid: a bare `wait` would also wait for the dockerd this script
  # may have started above, which never ends.
  local shooter=""
  if [[ -n $screenshot && $1 -eq 0 ]]; then shoot "$url" & shooter=$!; fi
  local expect=$2
  timeout "$verdict_timeout_s" "${compose[@]}" run --rm -T verdict >"$work/verdict.out" 2>&1 || true
  sed 's/^/  /' "$work/verdict.out"
  [[ -z $shooter ]] || wait "$shooter"
  line=$(grep '^verdict: ' "$work/verdict.out" | tail -n 1)
  [[ $line == "verdict: PASS "*" $expect/$expect vehicles arrived,"* ]] ||
    fail "the verdict is not PASS with $expect/$expect vehicles: ${line:-none within $verdict_timeout_s s}"
}

# shoot URL: the dashboard 45 s in, with Debian's headless Chromium.
shoot() {
  local chromium
  chromium=$(command -v chromium || command -v chromium-browser || true)
  [[ -n $chromium ]] || { echo "compose_test: --screenshot: chromium not installed" >&2; return 1; }
  sleep 45
  "$chromium" --headless --no-sandbox --disable-gpu --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --user-data-dir="$work/chromium" --window-size=1400,900 --virtual-time-budget=3000 \
    --screenshot="$screenshot" "$1/?transport=poll" >/dev/null 2>&1
  log "wrote $screenshot"
}

# Nothing of the project left behind: containers, networks, volumes.
leftovers() {
  local filter=label=com.docker.compose.project=$project
  { docker ps -aq --filter "$filter"; docker network ls -q --filter "$filter"
    docker volume ls -q --filter "$filter"; } | paste -sd' '
}

vehicles=($(docker run --rm --entrypoint wellclear-sim "$image" vehicles /etc/wellclear/scenarios/demo.textproto))
log "the demo scenario's vehicles: ${vehicles[*]}"

# ---- the whole demo
up_and_judge 0 "${#vehicles[@]}"

# At least three alert lifecycles began and ended, none at CONFLICT or
# COLLISION (the monitor's lifecycle events of the run).
curl -fsS -m 5 "$url/api/alerts?since=0" >"$work/alerts.json" || fail "GET /api/alerts?since=0"
levels=$(jq -r '[.events[] | select(.event == "END") | .worst_level] | group_by(.) | map("\(.[0]):\(length)") | join(" ")' "$work/alerts.json")
lifecycles=$(jq '[.events[] | select(.event == "BEGIN") | [.alert.first_id, .alert.second_id, .begin_ns]] as $b
                 | [.events[] | select(.event == "END") | [.alert.first_id, .alert.second_id, .begin_ns]]
                 | map(select(. as $e | $b | index([$e]))) | length' "$work/alerts.json")
log "alert lifecycles begun and ended: $lifecycles (ended, by worst level: ${levels:-none})"
[[ $lifecycles -ge 3 ]] || fail "fewer than three alert lifecycles began and ended: $lifecycles"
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

# Every container running and healthy (the missions have no healthcheck:
# running), none restarted.
for c in $("${compose[@]}" ps -q); do
  health=$(docker inspect -f '{{.Name}} {{.State.Status}} {{if .State.Health}}{{.State.Health.Status}}{{else}}no-healthcheck{{end}} restarts={{.RestartCount}}' "$c")
  case "$health" in
    *" running healthy restarts=0" | *_missions_*" running no-healthcheck restarts=0" | *-missions-*" running no-healthcheck restarts=0") ;;
    *) fail "container not healthy: $health" ;;
  esac
done
log "every container running and healthy, none restarted"

"${compose[@]}" down -v >"$work/down.log" 2>&1 || { cat "$work/down.log" >&2; fail "down -v"; }
left=$(leftovers)
[[ -z $left ]] || fail "down -v left containers, networks or volumes: $left"
log "down -v left nothing of $project"

# ---- fewer vehicles: WELLCLEAR_AGENTS=2
up_and_judge 2 2
for v in "${vehicles[@]:2}"; do
  # (`docker compose` v2's ps lists running containers only.)
  c=$(docker ps -aq --filter "label=com.docker.compose.project=$project" \
    --filter "label=com.docker.compose.service=$v")
  state=$(docker inspect -f '{{.State.Status}} {{.State.ExitCode}} restarts={{.RestartCount}}' "$c")
  [[ $state == "exited 0 restarts=0" ]] || fail "$v with WELLCLEAR_AGENTS=2: $state, expected exited 0"
done
log "WELLCLEAR_AGENTS=2: ${vehicles[*]:0:2} flew, ${vehicles[*]:2} exited 0; PASS"
