#!/usr/bin/env bash
# The network lab (issue 16): nine hosts, not one. Each program runs in a network
# namespace of its own (tests/lab/netns.sh: tracking server, master, replicas 0..7 on a
# bridge, addresses 192.0.2.0/24 that exist only inside the namespaces), from a config
# generated with those addresses, and the session must end with nine identical `final`
# lines equal to the in-process application of the master's command log.
#   lab.sh SCENARIO BIN_DIR LOGCHECK
# Scenarios (tests/lab/CMakeLists.txt registers each as a ctest):
#   multicast  the sync buffer to a multicast group across the bridge (thesis §3.6.2.2)
#   unicast    the sync buffer to the eight replicas' addresses ([network] sync_unicast)
#   rate       multicast, every link limited to LAB_RATE (default 100mbit) by tc tbf
# Exits 77 (ctest: skipped) with the reason where namespaces cannot be made. Every
# process started is stopped by its pid and every namespace deleted on every exit path.
set -u
SCENARIO=$1
BIN=$2
LOGCHECK=$3
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
# shellcheck source=../../scripts/lib/processes.sh
source "$ROOT/scripts/lib/processes.sh"
# shellcheck source=netns.sh
source "$HERE/netns.sh"

if ! why=$(lab_can_run); then
  echo "SKIP: the network lab needs network namespaces: $why"
  exit 77
fi

WORK=$(mktemp -d "${TMPDIR:-/tmp}/imc-lab-$SCENARIO.XXXXXX")
LAB_PASSED=0
lab_cleanup() {
  proc_stop_all
  lab_down
  if [ "$LAB_PASSED" = 1 ]; then rm -rf "$WORK"; fi  # a failure keeps its logs
}
trap lab_cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
trap 'exit 129' HUP

SCREENS=(front:left front:right left:left left:right right:left right:right floor:left floor:right)
ALL=(0 1 2 3 4 5 6 7)
SESSION=$ROOT/tests/e2e/session.track
SYNC_PORT=7001
declare -a REPLICA_PID REPLICA_STARTS

fail() {
  echo "FAIL: $*" >&2
  echo "---- logs in $WORK ----" >&2
  local f
  for f in "$WORK"/*.err "$WORK"/*.out; do
    [ -s "$f" ] || continue
    echo "== $f" >&2
    tail -n 20 "$f" >&2
  done
  exit 1
}

# write_config MODE: the default room with the lab's addresses; MODE multicast or unicast.
write_config() {
  local sync unicast="" i
  if [ "$1" = multicast ]; then
    sync="$LAB_GROUP:$SYNC_PORT"
  else
    sync="${LAB_ADDR[r0]}:$SYNC_PORT"
    for i in 1 2 3 4 5 6 7; do unicast+="${unicast:+, }\"${LAB_ADDR[r$i]}:$SYNC_PORT\""; done
  fi
  sed -e "s|^master_listen = .*|master_listen = \"${LAB_ADDR[master]}:7000\"|" \
    -e "s|^sync_udp = .*|sync_udp = \"$sync\"${unicast:+\nsync_unicast = [$unicast]}|" \
    -e "s|^server = \"127.0.0.1:7700\"|server = \"${LAB_ADDR[track]}:7700\"|" \
    "$ROOT/config/default.toml" >"$WORK/lab.toml"
  grep -q "${LAB_ADDR[master]}:7000" "$WORK/lab.toml" && grep -q "${LAB_ADDR[track]}:7700" "$WORK/lab.toml" ||
    fail "could not write the lab's config from config/default.toml"
}

start_tracksim() {  # start_tracksim SECONDS: serves [tracking] server of lab.toml
  lab_exec track "$BIN/imc-tracksim" --config "$WORK/lab.toml" --script "$SESSION" --exit-after "$1" \
    --from-first-request >"$WORK/tracksim.out" 2>"$WORK/tracksim.err" &
  TRACKSIM_PID=$!
  proc_track "$TRACKSIM_PID"
  wait_for_line "$WORK/tracksim.out" "listening on ${LAB_ADDR[track]}:7700" 30 "$TRACKSIM_PID" ||
    fail "imc-tracksim did not listen on ${LAB_ADDR[track]}:7700"
}

start_master() {  # start_master SECONDS [extra options...]: listens on [network] master_listen
  local seconds=$1
  shift
  lab_exec master "$BIN/imc-master" --config "$WORK/lab.toml" --headless --exit-after "$seconds" \
    --wait-replicas 8 --command-log "$WORK/master.clog" --json "$@" >"$WORK/master.out" 2>"$WORK/master.err" &
  MASTER_PID=$!
  proc_track "$MASTER_PID"
  wait_for_line "$WORK/master.out" "listening on ${LAB_ADDR[master]}:7000" 30 "$MASTER_PID" ||
    fail "imc-master did not listen on ${LAB_ADDR[master]}:7000"
}

# start_replica INDEX SYNC_HOST [extra options...]: connects to [network] master_listen.
start_replica() {
  local i=$1 sync=$2 view=${SCREENS[$1]}
  shift 2
  lab_exec "r$i" "$BIN/imc-replica" --config "$WORK/lab.toml" --headless --screen "${view%%:*}" \
    --eye "${view##*:}" --sync "$sync:$SYNC_PORT" --json --exit-after 120 "$@" \
    >"$WORK/replica$i.out" 2>>"$WORK/replica$i.err" &
  REPLICA_PID[i]=$!
  proc_track "$!"
  REPLICA_STARTS[i]=$((${REPLICA_STARTS[i]:-0} + 1))
}

finish() {  # the master ends by --exit-after, the replicas at its SERVER_SHUTDOWN
  local rc i
  wait_pid "$MASTER_PID" 90 imc-master
  rc=$?
  [ "$rc" -eq 0 ] || fail "imc-master exited with $rc"
  for i in "${ALL[@]}"; do
    wait_pid "${REPLICA_PID[i]}" 20 "replica $i"
    rc=$?
    [ "$rc" -eq 0 ] || fail "replica $i exited with $rc"
  done
}

final_line() { grep -m1 '^final ' "$1"; }
json_field() { grep -m1 '^{' "$1" | sed -E "s/.*\"$2\":(\"[^\"]*\"|[^,}]*).*/\1/"; }
json_at_least() {  # json_at_least FILE FIELD MIN
  local v
  v=$(json_field "$1" "$2")
  [ -n "$v" ] && [ "$v" -ge "$3" ] 2>/dev/null || fail "$1: $2=$v, expected >= $3"
}

# Nine identical final lines, equal to the in-process application of the command log.
check_identical() {
  local lines i count unique reference
  lines=$(final_line "$WORK/master.out")
  for i in "${ALL[@]}"; do lines+=$'\n'$(final_line "$WORK/replica$i.out"); done
  echo "$lines"
  count=$(printf '%s\n' "$lines" | grep -c '^final ')
  unique=$(printf '%s\n' "$lines" | sort -u)
  [ "$count" -eq 9 ] || fail "expected 9 final lines, got $count"
  [ "$(printf '%s\n' "$unique" | wc -l)" -eq 1 ] || fail "the final lines differ"
  "$LOGCHECK" "$WORK/master.clog" >"$WORK/logcheck.out" 2>"$WORK/logcheck.err" || fail "command log check failed"
  reference=$(final_line "$WORK/logcheck.out")
  [ "$reference" = "$unique" ] || fail "in-process replay of the command log gives '$reference'"
  echo "identical: $unique (master + 8 replicas on 10 hosts + in-process log)"
}

# The session: the master starts its tracking input once all eight joined, runs SECONDS.
# Each replica must take the sync buffer (>= MIN_SYNC datagrams) from its own host.
run_session() {  # run_session MODE SECONDS MIN_SYNC
  local mode=$1 seconds=$2 min_sync=$3 i sync
  write_config "$mode"
  start_tracksim 60
  start_master "$seconds"
  for i in "${ALL[@]}"; do
    sync=$LAB_GROUP
    [ "$mode" = multicast ] || sync=${LAB_ADDR[r$i]}
    start_replica "$i" "$sync"
  done
  finish
  check_identical
  for i in "${ALL[@]}"; do
    [ "$(json_field "$WORK/replica$i.out" rejected)" = 0 ] || fail "replica $i rejected commands"
    json_at_least "$WORK/replica$i.out" sync_accepted "$min_sync"
  done
  [ "$(json_field "$WORK/master.out" admitted)" = 8 ] || fail "the master admitted $(json_field "$WORK/master.out" admitted), not 8"
  echo "sync buffer ($mode): master sent $(json_field "$WORK/master.out" sync_sent); replicas accepted" \
    "$(for i in "${ALL[@]}"; do printf '%s ' "$(json_field "$WORK/replica$i.out" sync_accepted)"; done)"
}

lab_up || fail "could not make the lab's namespaces"
echo "lab: ${#LAB_MADE[@]} namespaces ($LAB_PREFIX-*), bridge br0, hosts ${LAB_NET}.0/24"
case "$SCENARIO" in
  multicast) run_session multicast 14 100 ;;
  unicast) run_session unicast 14 100 ;;
  rate)
    for host in "${LAB_HOSTS[@]}"; do lab_rate "$host" "${LAB_RATE:-100mbit}" || fail "tc tbf on $host"; done
    echo "every link limited to ${LAB_RATE:-100mbit} (tc tbf)"
    run_session multicast 14 100
    ;;
  *) fail "unknown scenario '$SCENARIO'" ;;
esac
LAB_PASSED=1
echo "PASS: lab $SCENARIO"
