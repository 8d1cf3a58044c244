# shellcheck shell=bash disable=SC2154,SC2034 # test_name, usage_lines: set by the sourcing script; pid_of: read by it
# Separate "hosts" for a test (sourced by netns_test.sh and
# netns_sectors_test.sh): network namespaces on one bridge that lives in a
# switch namespace of its own, so nothing is added to the host's namespace
# (no interface, route or firewall rule). Needs root. Everything is removed
# on exit, also on failure; namespaces left by a killed run are removed by
# the next one. The sourcing script sets `test_name` and `usage_lines` (its
# --help) first, then calls netns_parse_args "$@" and netns_up HOST=ADDRESS...
#
#   netns_parse_args ARGS...               --agent --traffic --tracker --monitor
#                                          --topic EXE, [--source-dir DIR]: into
#                                          agent_exe ... topic_exe, source_dir
#   netns_up trk=10.77.0.1 agt=10.77.0.2   the namespaces, the bridge, the veths
#   start HOST NAME EXE ARGS...            EXE in HOST's namespace with
#                                          deploy/cyclonedds/netns.xml; stdout to
#                                          WORK/NAME.out, stderr to WORK/NAME.log
#   link HOST up|down                      HOST's cable at the switch
#   wait_for_line FILE REGEX SECONDS WHAT  or fail
#   fail MESSAGE / log MESSAGE
source_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
# shellcheck source=deploy/lib.sh
source "$source_dir/deploy/lib.sh"
agent_exe="" traffic_exe="" tracker_exe="" monitor_exe="" topic_exe=""
readonly netns_prefix=wcnt
netns_tag="$netns_prefix$$"
ns_sw="$netns_tag-switch"  # (a host may be called "sw")
declare -A ns=() address=()
declare -A pid_of=()
pids=()
work=""

log() { echo "$test_name: $*"; }
fail() { echo "$test_name: FAIL: $*" >&2; exit 1; }

netns_parse_args() {
  while [[ $# -gt 0 ]]; do
    case "$1" in
      --agent) agent_exe=$2; shift 2 ;;
      --traffic) traffic_exe=$2; shift 2 ;;
      --tracker) tracker_exe=$2; shift 2 ;;
      --monitor) monitor_exe=$2; shift 2 ;;
      --topic) topic_exe=$2; shift 2 ;;
      --source-dir) source_dir=$2; shift 2 ;;
      -h | --help) sed -n "${usage_lines}p" "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
      *) echo "$test_name: unknown option '$1' (see --help)" >&2; exit 2 ;;
    esac
  done
  local exe tool
  for exe in "$agent_exe" "$traffic_exe" "$tracker_exe" "$monitor_exe" "$topic_exe"; do
    [[ -x $exe ]] || { echo "$test_name: not an executable: '$exe' (see --help)" >&2; exit 2; }
  done
  [[ $(id -u) -eq 0 ]] || { echo "$test_name: needs root (ip netns)" >&2; exit 1; }
  for tool in ip curl jq; do
    command -v "$tool" >/dev/null || { echo "$test_name: needs $tool" >&2; exit 1; }
  done
}

netns_cleanup() {
  local rc=$?
  trap - EXIT
  terminate_all 50 "${pids[@]}"
  wait 2>/dev/null || true
  # Deleting a namespace deletes the veth ends and the bridge inside it.
  for n in "${ns[@]}" "$ns_sw"; do ip netns delete "$n" 2>/dev/null || true; done
  if [[ $rc -ne 0 ]]; then
    for f in "$work"/*.log; do
      [[ -e $f ]] || continue
      echo "---- last lines of $(basename "$f")"
      tail -n 25 "$f"
    done
  fi
  rm -rf "$work"
  exit "$rc"
}

netns_up() {
  local spec host stale stale_pid
  work=$(mktemp -d "/tmp/wellclear-$test_name.XXXXXX")
  trap netns_cleanup EXIT
  trap 'exit 130' INT TERM
  # Namespaces of a run that was killed before its cleanup (its pid is gone).
  for stale in $(ip netns list | awk '{print $1}' | grep -E "^${netns_prefix}[0-9]+-" || true); do
    stale_pid=${stale#"$netns_prefix"}
    stale_pid=${stale_pid%%-*}
    kill -0 "$stale_pid" 2>/dev/null || ip netns delete "$stale" 2>/dev/null || true
  done
  ip netns add "$ns_sw"
  ip -n "$ns_sw" link add br0 type bridge
  ip -n "$ns_sw" link set br0 up
  for spec in "$@"; do
    host=${spec%%=*}
    ns[$host]="$netns_tag-$host"
    address[$host]=${spec#*=}
    ip netns add "${ns[$host]}"
    ip -n "$ns_sw" link add "v-$host" type veth peer name eth0 netns "${ns[$host]}"
    ip -n "$ns_sw" link set "v-$host" master br0 up
    ip -n "${ns[$host]}" addr add "${address[$host]}/24" dev eth0
    ip -n "${ns[$host]}" link set eth0 up
    ip -n "${ns[$host]}" link set lo up
  done
  log "namespaces ${ns[*]} on $ns_sw/br0 (${address[*]})"
}

start() {
  local host=$1 name=$2
  shift 2
  ip netns exec "${ns[$host]}" env CYCLONEDDS_URI="file://$source_dir/deploy/cyclonedds/netns.xml" \
    "$@" >"$work/$name.out" 2>"$work/$name.log" &
  pids+=($!)
  pid_of[$name]=$!
}

link() { ip -n "$ns_sw" link set "v-$1" "$2"; }

# Waits until FILE has a line matching the extended regex, at most S seconds.
wait_for_line() {
  local file=$1 regex=$2 seconds=$3 what=$4
  local deadline=$((SECONDS + seconds))
  until grep -q -E "$regex" "$file" 2>/dev/null; do
    [[ $SECONDS -lt $deadline ]] || fail "no $what within ${seconds} s ($(basename "$file"))"
    sleep 0.2
  done
}

now_ms() { echo $(($(date +%s%N) / 1000000)); }
