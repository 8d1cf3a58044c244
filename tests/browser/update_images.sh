#!/usr/bin/env bash
# Copies the screenshots that dashboard_map_browser_test and
# console_browser_test write into their build folder to docs/images/
# (referenced by docs/monitoring.md and docs/console.md), after running the
# tests so that they are the current page's. Only after a change that shows
# in them: review `git diff --stat docs/images` and say why in the commit.
#   tests/browser/update_images.sh [BUILD_DIR]     (default build/ci)
#   - map-labels.png:     20 vehicles in a 50 m square, the labels placed, the flock as "×5"
#   - map-details.png:    the details panel of the ADS-B aircraft (clicked)
#   - map-cluster.png:    the flock clicked: zoomed in, apart, tiles under it
#   - console-live.png:   the alert history panel and an acknowledged alert
#   - console-replay.png: a recording replayed in the page, seeked from the timeline
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build/ci}
[[ -d $build ]] || { echo "update_images.sh: $build: no build folder" >&2; exit 1; }
# ctest gives the tests their loopback CYCLONEDDS_URI and domains.
ctest --test-dir "$build" -R '^(dashboard_map|console)_browser_test$' --output-on-failure >/dev/null ||
  { echo "update_images.sh: a browser test failed (ctest --test-dir $build -R '(dashboard_map|console)_browser' --output-on-failure)" >&2; exit 1; }
for image in map-labels map-details map-cluster console-live console-replay; do
  cp "$build/tests/browser/$image.png" "docs/images/$image.png"
  echo "wrote docs/images/$image.png"
done
