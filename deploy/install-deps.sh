#!/usr/bin/env bash
# Installs the Debian packages wellclear builds and tests with (DESIGN.md §6).
# Idempotent: when every package is present it runs no apt-get at all.
#
#   deploy/install-deps.sh            build + test packages
#   deploy/install-deps.sh --build    build packages only
#   deploy/install-deps.sh --list     print the packages and exit
set -euo pipefail

build_packages=(
  cmake g++ make pkgconf
  libeigen3-dev
  libprotobuf-dev protobuf-compiler
  libcli11-dev nlohmann-json3-dev
  cyclonedds-dev cyclonedds-tools libspdlog-dev
  libgeographiclib-dev
  libcpp-httplib-dev libssl-dev
  libsqlite3-dev libzstd-dev
)
test_packages=(
  libgtest-dev libgmock-dev libbenchmark-dev
  valgrind
  clang libclang-rt-14-dev
  chromium
  docker.io docker-compose debootstrap
  openssl iproute2
  python3 python3-protobuf curl
  nodejs npm
  dump1090-mutability
  tshark
)

mode=all
case "${1:-}" in
  --build) mode=build ;;
  --list) printf '%s\n' "${build_packages[@]}" "${test_packages[@]}"; exit 0 ;;
  -h|--help) sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  "") ;;
  *) echo "install-deps.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
esac

wanted=("${build_packages[@]}")
[[ $mode == all ]] && wanted+=("${test_packages[@]}")

missing=()
for pkg in "${wanted[@]}"; do
  # NodeSource's nodejs package ships npm itself (and conflicts with Debian's).
  [[ $pkg == npm ]] && command -v npm > /dev/null && continue
  status=$(dpkg-query -W -f='${db:Status-Status}' "$pkg" 2>/dev/null || true)
  [[ $status == installed ]] || missing+=("$pkg")
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#wanted[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo=()
[[ $(id -u) -eq 0 ]] || sudo=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -q
if printf '%s\n' "${missing[@]}" | grep -qx dump1090-mutability; then
  # An independent decoder the feed tests check ours against, not a station:
  # installed without starting its daemon.
  echo "dump1090-mutability dump1090-mutability/auto-start boolean false" |
    "${sudo[@]}" debconf-set-selections
fi
if printf '%s\n' "${missing[@]}" | grep -qx tshark; then
  # Wireshark's dissectors check our ASTERIX codec; no capture rights needed.
  echo "wireshark-common wireshark-common/install-setuid boolean false" |
    "${sudo[@]}" debconf-set-selections
fi
"${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
