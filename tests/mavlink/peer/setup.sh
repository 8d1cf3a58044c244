#!/usr/bin/env bash
# Test set-up of mavlink_peer_test: installs npm's node-mavlink, at the exact
# version of package-lock.json here, into BUILD_DIR/mavlink-peer with `npm ci`
# and the machine's node/npm (Debian's nodejs and npm on a fresh machine,
# deploy/install-deps.sh). Skipped when that folder already holds this lock's
# installation.
#   tests/mavlink/peer/setup.sh BUILD_DIR
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="${1:?usage: setup.sh BUILD_DIR}"
dest="$build/mavlink-peer"

for tool in node npm; do
  if ! command -v "$tool" > /dev/null; then
    echo "mavlink peer setup: '$tool' not found; run deploy/install-deps.sh (Debian nodejs, npm)" >&2
    exit 1
  fi
done

if [[ -f "$dest/node_modules/node-mavlink/package.json" ]] &&
   cmp -s "$here/package-lock.json" "$dest/package-lock.json"; then
  echo "mavlink peer setup: node-mavlink already in $dest"
  exit 0
fi

mkdir -p "$dest"
cp "$here/package.json" "$here/package-lock.json" "$dest/"
log="$dest/npm-ci.log"
if ! npm ci --prefix "$dest" --no-audit --no-fund > "$log" 2>&1; then
  tail -n 20 "$log" >&2
  echo "mavlink peer setup: 'npm ci' failed (log: $log). Is the npm registry reachable" \
       "($(npm config get registry))?" >&2
  exit 1
fi
echo "mavlink peer setup: node-mavlink $(node -p "require('$dest/node_modules/node-mavlink/package.json').version") in $dest"
