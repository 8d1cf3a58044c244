#!/usr/bin/env bash
# The README's test command: installs what is missing, configures and builds
# a preset, runs ctest and prints its summary. Exits non-zero on any failure.
#
#   tests/run.sh              the default run: every test of the ci preset but the
#                             soak (label soak), then the unit tests again under
#                             ASan + UBSan (asan preset)
#   tests/run.sh -L unit      only tests labelled unit (ctest -L, a regex), both presets
#   tests/run.sh --asan       only the asan preset: unit and integration tests under
#                             ASan + UBSan (every label but docker, browser, soak and
#                             faults, whose time bounds are not a sanitizer's)
#   tests/run.sh -L soak      the soak test (tests/soak/soak.sh, 10 minutes)
#   tests/run.sh --no-asan    only the ci preset
set -euo pipefail
cd "$(dirname "$0")/.."

mode=default
ctest_args=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    -L) [[ $# -ge 2 ]] || { echo "run.sh: -L needs a label" >&2; exit 2; }
        ctest_args+=(-L "$2"); shift 2 ;;
    --asan) mode=asan; shift ;;
    --no-asan) mode=ci; shift ;;
    -h|--help) sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "run.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done

bash deploy/install-deps.sh

configure_args=()
if command -v ccache >/dev/null 2>&1; then
  configure_args+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
# Every DDS participant the tests start uses the loopback configuration
# (DESIGN.md §3, network rule); ctest sets it on each DDS test as well.
export CYCLONEDDS_URI="file://$PWD/deploy/cyclonedds/loopback.xml"

# run_preset PRESET [BUILD_TARGET] CTEST_ARGS...
run_preset() {
  local preset=$1 target=$2
  shift 2
  echo "== configure ($preset)"
  cmake --preset "$preset" "${configure_args[@]}" >/dev/null
  echo "== build ($preset${target:+, target $target})"
  cmake --build --preset "$preset" -j "$(nproc)" ${target:+--target "$target"}
  echo "== test ($preset)"
  ctest --preset "$preset" "$@"
}

case "$mode" in
  default)
    if [[ ${#ctest_args[@]} -eq 0 ]]; then
      run_preset ci "" -LE soak
    else
      run_preset ci "" "${ctest_args[@]}"
    fi
    # Sanitizers on the unit tests (label unit), unless -L picked other labels.
    if [[ ${#ctest_args[@]} -eq 0 || "${ctest_args[1]}" == unit ]]; then
      run_preset asan unit_tests -L unit
    fi ;;
  ci)
    if [[ ${#ctest_args[@]} -eq 0 ]]; then ctest_args=(-LE soak); fi
    run_preset ci "" "${ctest_args[@]}" ;;
  asan)
    if [[ ${#ctest_args[@]} -eq 0 ]]; then ctest_args=(-LE 'docker|browser|soak|faults'); fi
    run_preset asan "" "${ctest_args[@]}" ;;
esac
