#!/usr/bin/env bash
# Makes sure the image debian:bookworm-slim exists for docker/Dockerfile.
# No registry is reachable from our machines, so when the image is missing it
# is built locally: debootstrap --variant=minbase bookworm from the Debian
# mirror the host's apt uses, then docker import. Takes about 30 s.
#
#   tests/docker/base-image.sh            build debian:bookworm-slim if missing
#   tests/docker/base-image.sh --force    rebuild it even if present
#
# Needs root (debootstrap) and a running dockerd (compose_test.sh starts one).
set -euo pipefail

image=debian:bookworm-slim
force=false
case "${1:-}" in
  --force) force=true ;;
  -h|--help) sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  "") ;;
  *) echo "base-image.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
esac

if ! $force && docker image inspect "$image" >/dev/null 2>&1; then
  echo "base-image: $image present"
  exit 0
fi

# The first Debian archive URI the host's apt sources name (deb822 "URIs:" or
# a one-line "deb URI suite ..." entry); deb.debian.org when there is none.
mirror=$(cat /etc/apt/sources.list /etc/apt/sources.list.d/*.list /etc/apt/sources.list.d/*.sources 2>/dev/null |
  awk '/^URIs:/ { for (i = 2; i <= NF; i++) print $i } /^deb / { for (i = 2; i <= NF; i++) if ($i !~ /^\[/) { print $i; break } }' |
  grep -E '/debian/?$' | head -n 1 || true)
mirror=${mirror:-http://deb.debian.org/debian}

root=$(mktemp -d /tmp/wellclear-bookworm.XXXXXX)
trap 'rm -rf "$root"' EXIT
echo "base-image: debootstrap bookworm from $mirror into $root"
debootstrap --variant=minbase bookworm "$root" "$mirror" >"$root.log" 2>&1 || {
  tail -n 30 "$root.log" >&2; rm -f "$root.log"; exit 1; }
rm -f "$root.log"
# What the official slim image does: no apt caches, lists or docs in layers.
rm -rf "$root"/var/cache/apt/archives/*.deb "$root"/var/lib/apt/lists/* \
  "$root"/usr/share/doc/* "$root"/usr/share/man/*
tar -C "$root" -c . | docker import - "$image" >/dev/null
echo "base-image: imported $image ($(docker image inspect -f '{{.Size}}' "$image" | numfmt --to=iec))"
