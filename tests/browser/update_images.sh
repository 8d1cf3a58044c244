#!/usr/bin/env bash
# Copies the map's screenshots that dashboard_map_browser_test writes into
# its build folder to docs/images/ (referenced by docs/monitoring.md), after
# running the test so that they are the current page's. Only after a change
# that shows in them: review `git diff --stat docs/images` and say why in the
# commit.
#   tests/browser/update_images.sh [BUILD_DIR]     (default build/ci)
#   - map-labels.png:  20 vehicles in a 50 m square, the labels placed, the flock as "×5"
#   - map-details.png: the details panel of the ADS-B aircraft (clicked)
#   - map-cluster.png: the flock clicked: zoomed in, apart, tiles under it
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build/ci}
[[ -d $build ]] || { echo "update_images.sh: $build: no build folder" >&2; exit 1; }
# ctest gives the test its loopback CYCLONEDDS_URI and domain.
ctest --test-dir "$build" -R '^dashboard_map_browser_test$' --output-on-failure >/dev/null ||
  { echo "update_images.sh: dashboard_map_browser_test failed (ctest --test-dir $build -R dashboard_map --output-on-failure)" >&2; exit 1; }
for view in labels details cluster; do
  cp "$build/tests/browser/map-$view.png" "docs/images/map-$view.png"
  echo "wrote docs/images/map-$view.png"
done
