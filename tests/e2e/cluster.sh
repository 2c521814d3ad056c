# shellcheck shell=bash disable=SC2034  # sourced by run.sh and render_live.sh, which read JOINED_SEQ and CLIENT_ID
# Shell helpers for the end-to-end tests (sourced by run.sh and render_live.sh): start
# real imc-tracksim, imc-master and imc-replica processes on loopback with ephemeral
# ports (each program's `listening on HOST:PORT` line gives its port), wait for them with
# bounded timeouts (scripts/lib/processes.sh: no fixed sleeps), and compare their
# `final seq=... hash=...` lines. Every process started here is stopped by its pid on
# every exit path; nothing else is touched.

# shellcheck source=../../scripts/lib/processes.sh
source "$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/scripts/lib/processes.sh"

E2E_SCREENS=(front:left front:right left:left left:right right:left right:right floor:left floor:right)

# Every exit path (the end, fail, a signal from ctest's timeout) stops what was started.
trap proc_stop_all EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
trap 'exit 129' HUP

fail() {
  echo "FAIL: $*" >&2
  echo "---- logs in $WORK ----" >&2
  local f
  for f in "$WORK"/*.err "$WORK"/*.out; do
    [ -s "$f" ] || continue
    echo "== $f" >&2
    tail -n 25 "$f" >&2
  done
  exit 1
}

# start_tracksim SCRIPT SECONDS -> TRACKSIM_PID, TRACK_PORT. The script's time 0 is the
# master's first request (--from-first-request), not the tracksim's start: a master that
# a loaded machine starts slowly (a window under llvmpipe) still gets the whole script.
# It logs `the motion's end (N s) served` once the script's end went out.
start_tracksim() {
  "$BIN/imc-tracksim" --port 0 --bind 127.0.0.1 --script "$1" --exit-after "$2" --from-first-request \
    >"$WORK/tracksim.out" 2>"$WORK/tracksim.err" &
  TRACKSIM_PID=$!
  proc_track "$TRACKSIM_PID"
  wait_for_line "$WORK/tracksim.out" 'listening on .*:[0-9]+$' 30 "$TRACKSIM_PID" || fail "imc-tracksim did not start"
  TRACK_PORT=${LINE##*:}
}

# The master's tracking input: MASTER_INPUT (options), by default the tracksim's server.
start_master() {  # start_master SECONDS [extra options...] -> MASTER_PID, MASTER_PORT
  local seconds=$1
  shift
  # shellcheck disable=SC2086  # MASTER_SYNC and MASTER_INPUT are lists of options
  "$BIN/imc-master" --headless ${MASTER_INPUT:---tracking 127.0.0.1:${TRACK_PORT:-9}} --listen 127.0.0.1:0 ${MASTER_SYNC:---no-sync} \
    --exit-after "$seconds" --command-log "$WORK/master.clog" --record "$WORK/master.capture" \
    --session-dir "$WORK/sessions" --json "$@" \
    >"$WORK/master.out" 2>"$WORK/master.err" &
  MASTER_PID=$!
  proc_track "$MASTER_PID"
  wait_master_port
}

# wait_dtrack_port: DTRACK_PORT from the `imc-master: dtrack on HOST:PORT` line (its
# second stdout line with --dtrack).
wait_dtrack_port() {
  wait_for_line "$WORK/master.out" 'dtrack on .*:[0-9]+$' 30 "$MASTER_PID" || fail "imc-master opened no DTrack port"
  DTRACK_PORT=${LINE##*:}
}

# start_tracksim_dtrack HOST SCRIPT SECONDS [extra options...] -> TRACKSIM_PID: the
# script as DTrack datagrams to HOST:DTRACK_PORT. It logs `the motion's end (N s) served`
# once the script's end went out.
start_tracksim_dtrack() {
  local host=$1 script=$2 seconds=$3
  shift 3
  "$BIN/imc-tracksim" --dtrack "$host:$DTRACK_PORT" --script "$script" --exit-after "$seconds" "$@" \
    >"$WORK/tracksim.out" 2>"$WORK/tracksim.err" &
  TRACKSIM_PID=$!
  proc_track "$TRACKSIM_PID"
  wait_for_line "$WORK/tracksim.out" 'dtrack to .*:[0-9]+$' 30 "$TRACKSIM_PID" || fail "imc-tracksim --dtrack did not start"
}

# wait_master_port: MASTER_PORT from the `imc-master: listening on HOST:PORT` line.
wait_master_port() {
  wait_for_line "$WORK/master.out" 'listening on .*:[0-9]+$' 30 "$MASTER_PID" || fail "imc-master did not start"
  MASTER_PORT=${LINE##*:}
}

start_replica() {  # start_replica INDEX [extra options...] -> REPLICA_PID[INDEX]
  local i=$1 view
  shift
  view=${E2E_SCREENS[$i]}
  "$BIN/imc-replica" --headless --master "127.0.0.1:$MASTER_PORT" --screen "${view%%:*}" --eye "${view##*:}" \
    --json --exit-after 120 "$@" >"$WORK/replica$i.out" 2>>"$WORK/replica$i.err" &
  REPLICA_PID[$i]=$!
  proc_track "$!"
  REPLICA_STARTS[i]=$((${REPLICA_STARTS[i]:-0} + 1))
}

# wait_joined INDEX... : each replica given has joined (admitted, and its snapshot
# restored: `snapshot restored at seq N`, on its stderr). Sets JOINED_SEQ[INDEX] to N and
# CLIENT_ID[INDEX] to its client number at the master (`admitted as client C`). Counts
# only the lines of the replica's latest start (its .err is appended to across restarts).
declare -a JOINED_SEQ CLIENT_ID REPLICA_STARTS
wait_joined() {
  local i n
  for i in "$@"; do
    n=${REPLICA_STARTS[$i]:-1}
    wait_for_nth_line "$WORK/replica$i.err" 'snapshot restored at seq [0-9]+' "$n" 30 "${REPLICA_PID[$i]}" ||
      fail "replica $i did not join (start $n)"
    JOINED_SEQ[i]=$(sed -nE 's/.*snapshot restored at seq ([0-9]+).*/\1/p' <<<"$LINE")
    CLIENT_ID[i]=$(grep -E 'admitted as client [0-9]+' "$WORK/replica$i.err" | sed -n "${n}p" |
      sed -nE 's/.*admitted as client ([0-9]+).*/\1/p')
    [ -n "${CLIENT_ID[i]}" ] || fail "replica $i joined without an 'admitted as client' line"
  done
}

# Waits for the master and the replicas given (indices) to finish; checks exit codes.
# The master ends by its --exit-after (or a signal); the replicas at its SERVER_SHUTDOWN.
finish_cluster() {
  local rc i
  wait_pid "$MASTER_PID" 90 imc-master
  rc=$?
  [ "$rc" -eq 0 ] || fail "imc-master exited with $rc"
  for i in "$@"; do
    wait_pid "${REPLICA_PID[$i]}" 20 "replica $i"
    rc=$?
    [ "$rc" -eq 0 ] || fail "replica $i exited with $rc"
  done
}

final_line() { grep -m1 '^final ' "$1"; }

# check_session DIR: `imc-replay session DIR` (when built) checks the session folder's
# log and replays its capture identically; its final line is the master's.
check_session() {
  [ -x "$BIN/imc-replay" ] || return 0
  "$BIN/imc-replay" session "$1" >"$WORK/session.out" 2>"$WORK/session.err" ||
    fail "imc-replay session $1: $(cat "$WORK/session.out" "$WORK/session.err" | tail -5)"
  grep -q '^session.capture: [0-9]* commands replayed, identical to the log' "$WORK/session.out" ||
    fail "imc-replay session: $(cat "$WORK/session.out")"
  [ "$(final_line "$WORK/session.out")" = "$(final_line "$WORK/master.out")" ] ||
    fail "imc-replay session gives '$(final_line "$WORK/session.out")'"
  grep '^session.capture' "$WORK/session.out"
}
json_field() { grep -m1 '^{' "$1" | sed -E "s/.*\"$2\":(\"[^\"]*\"|[^,}]*).*/\1/"; }

# All nine (master + the replicas given) print one identical final line, equal to
# the in-process application of the master's command log.
check_identical() {
  local lines i
  lines=$(final_line "$WORK/master.out")
  for i in "$@"; do lines+=$'\n'$(final_line "$WORK/replica$i.out"); done
  local count unique
  count=$(printf '%s\n' "$lines" | grep -c '^final ')
  unique=$(printf '%s\n' "$lines" | sort -u)
  [ "$count" -eq $(($# + 1)) ] || fail "expected $(($# + 1)) final lines, got $count: $lines"
  [ "$(printf '%s\n' "$unique" | wc -l)" -eq 1 ] || fail "final lines differ:"$'\n'"$lines"
  "$LOGCHECK" "${CHECK_LOG:-$WORK/master.clog}" >"$WORK/logcheck.out" 2>"$WORK/logcheck.err" || fail "command log check failed"
  local reference
  reference=$(final_line "$WORK/logcheck.out")
  [ "$reference" = "$unique" ] || fail "in-process replay of the command log gives '$reference', the cluster '$unique'"
  echo "identical: $unique ($# replicas + master + in-process log)"
}
