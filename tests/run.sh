#!/usr/bin/env bash
# The README's test command: installs what is missing, configures and builds
# a preset (ci by default), runs ctest and prints its summary. Exits non-zero
# on any failure.
#
#   tests/run.sh              everything in the default run
#   tests/run.sh -L unit      only tests labelled unit (ctest -L, a regex)
#   tests/run.sh --asan       build the asan preset (ASan + UBSan) and run there
set -euo pipefail
cd "$(dirname "$0")/.."

preset=ci
ctest_args=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    -L) [[ $# -ge 2 ]] || { echo "run.sh: -L needs a label" >&2; exit 2; }
        ctest_args+=(-L "$2"); shift 2 ;;
    --asan) preset=asan; shift ;;
    -h|--help) sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "run.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done

bash deploy/install-deps.sh

configure_args=()
if command -v ccache >/dev/null 2>&1; then
  configure_args+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi

echo "== configure ($preset)"
cmake --preset "$preset" "${configure_args[@]}" >/dev/null
echo "== build ($preset)"
cmake --build --preset "$preset" -j "$(nproc)"
# Every DDS participant the tests start uses the loopback configuration
# (DESIGN.md §3, network rule); ctest sets it on each DDS test as well.
export CYCLONEDDS_URI="file://$PWD/deploy/cyclonedds/loopback.xml"
echo "== test ($preset)"
ctest --preset "$preset" "${ctest_args[@]}"
