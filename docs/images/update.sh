#!/usr/bin/env bash
# Regenerates the figures in docs/images/ from what the tests run, so that
# no picture is made by hand. Only after a change that shows in them: review
# `git diff --stat docs/images` and say why in the commit.
#
#   docs/images/update.sh [--bin DIR] [--no-dashboard] [--compose]
#
#   - paper_*.{positions,distances}.svg: wellclear-sim on the paper's
#     scenarios (deploy/scenarios/paper_*.textproto, the ones sim_paper_test
#     checks), as `wellclear-sim run --trajectory-svg/--distance-svg` writes them;
#   - dashboard.png: the dashboard 40 s into the demo (`deploy/demo.sh
#     --duration 70 --headless`, the demo as a test), shot with Debian's
#     headless Chromium (installed by deploy/install-deps.sh with the tests).
#     About 80 s; --no-dashboard skips it.
#   - compose-dashboard.png (with --compose): the dashboard 45 s into the
#     compose demo, shot by tests/docker/compose_test.sh --screenshot (which
#     builds the image and runs the whole compose test; root, a Docker engine).
# --bin defaults to build/release/bin (what deploy/demo.sh builds).
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=build/release/bin
dashboard=1 compose=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --bin) [[ $# -ge 2 ]] || { echo "update.sh: --bin needs a directory (see --help)" >&2; exit 2; }
           bin=$2; shift 2 ;;
    --no-dashboard) dashboard=0; shift ;;
    --compose) compose=1; shift ;;
    -h|--help) sed -n '2,19p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "update.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ -x $bin/wellclear-sim ]] || { echo "update.sh: $bin/wellclear-sim not built" >&2; exit 1; }

for name in paper_converging paper_super_conflict paper_v_formation_combined; do
  "$bin/wellclear-sim" run "deploy/scenarios/$name.textproto" \
    --trajectory-svg "docs/images/$name.positions.svg" \
    --distance-svg "docs/images/$name.distances.svg" >/dev/null
  echo "wrote docs/images/$name.positions.svg, $name.distances.svg"
done

if [[ $compose == 1 ]]; then
  bash tests/docker/compose_test.sh --screenshot docs/images/compose-dashboard.png
fi

[[ $dashboard == 1 ]] || exit 0
chromium=$(command -v chromium || command -v chromium-browser || true)
[[ -n $chromium ]] || { echo "update.sh: chromium not installed (apt-get install chromium)" >&2; exit 1; }
export CYCLONEDDS_URI="file://$PWD/deploy/cyclonedds/loopback.xml"
run=$(mktemp -d /tmp/wellclear-images.XXXXXX)
port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')
deploy/demo.sh --duration 70 --headless --http-port "$port" --domain 57 --run-dir "$run/demo" \
  >"$run/demo.out" 2>&1 &
demo=$!
trap 'kill "$demo" 2>/dev/null; wait "$demo" 2>/dev/null; rm -rf "$run"' EXIT
echo "update.sh: demo started (log $run/demo.out); shooting the dashboard 40 s in"
for _ in $(seq 1 120); do  # the build, when there is one, comes first
  grep -q 'dashboard http' "$run/demo.out" 2>/dev/null && break
  kill -0 "$demo" 2>/dev/null || { cat "$run/demo.out" >&2; exit 1; }
  sleep 1
done
sleep 40
"$chromium" --headless --no-sandbox --disable-gpu --no-first-run \
  --disable-background-networking --disable-component-update --disable-sync \
  --user-data-dir="$run/profile" --window-size=1400,900 --virtual-time-budget=3000 \
  --screenshot="$PWD/docs/images/dashboard.png" "http://127.0.0.1:$port/?transport=poll" \
  >/dev/null 2>&1
echo "wrote docs/images/dashboard.png"
