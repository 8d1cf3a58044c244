# shellcheck shell=bash
# Process helpers shared by the scripts that start wellclear processes
# (deploy/demo.sh, tests/integration/netns_test.sh, tests/perf/e2e_lib.sh);
# sourced, not run.

# terminate_all TENTHS PID...: SIGTERM to every PID, up to TENTHS × 0.1 s for
# all of them to exit, then SIGKILL to any still there, and reap them, so that
# a script leaves no orphan behind, even when one of its children hangs.
terminate_all() {
  local tenths=$1 pid
  shift
  [[ $# -gt 0 ]] || return 0
  for pid in "$@"; do kill -TERM "$pid" 2>/dev/null || true; done
  for _ in $(seq "$tenths"); do
    local alive=0
    for pid in "$@"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [[ $alive -eq 0 ]] && break
    sleep 0.1
  done
  for pid in "$@"; do kill -KILL "$pid" 2>/dev/null || true; done
  wait "$@" 2>/dev/null || true
}
