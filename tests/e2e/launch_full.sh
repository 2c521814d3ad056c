#!/usr/bin/env bash
# `scripts/launch full` under Xvfb (tests/e2e/CMakeLists.txt runs it through xvfb-run):
#   launch_full.sh ROOT BIN_DIR [VIEWS]
# Runs the whole local DAVE (tracksim, the windowed master, eight replicas: with VIEWS=4
# the left eyes' four windows joined into one image and the right eyes headless, with
# VIEWS=8 all eight windows, the right eyes' set beside the left's) on a copy of the
# bundled config with free ports (the master's: port 0, the replicas connect to the
# address it printed), and checks that it lays the windows out as render/view_layout
# full_layout says (0.25 scale: 350x263 cells; left, front, right in a row, floor under
# front, the master beside the floor), that all nine end with the same final line, and
# that launch exits 0 with nothing left running.
# scripts/launch itself waits on the programs' `listening on` lines. The session lasts
# until every window is up and every replica joined (their log lines: a loaded machine
# opens eight llvmpipe windows in 10 s or more); then the master is stopped (SIGTERM, as
# closing it would) and launch must end with it, its replicas following at its
# SERVER_SHUTDOWN.
set -u
ROOT=$1
BIN=$2
VIEWS=${3:-4}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/imc-e2e-launch.XXXXXX")  # kept on failure
export XDG_DATA_HOME="$WORK/data"  # the mesh library of this run only (README "The mesh library")
# shellcheck source=../../scripts/lib/processes.sh
source "$ROOT/scripts/lib/processes.sh"
trap proc_stop_all EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
fail() {
  echo "FAIL: $*" >&2
  show_log "$WORK/launch.out" 20
  show_log "$WORK/launch.err" 40
  exit 1
}
# Free-ish ports: a random base, checked against what is listening now.
base=$(port_base)
sed -e "s/127.0.0.1:7000/127.0.0.1:0/" -e "s/127.0.0.1:7001/127.0.0.1:$((base + 1))/" \
    -e "s/127.0.0.1:7700/127.0.0.1:$((base + 2))/" "$ROOT/config/default.toml" >"$WORK/room.toml"
grep -q "127.0.0.1:$((base + 2))" "$WORK/room.toml" || fail "could not rewrite the ports of the config"

start=$SECONDS
# In the background, so that a signal to this script stops launch too (its own trap then
# stops what it started). --exit-after and timeout only bound it.
IMC_BIN=$BIN IMC_CONFIG=$WORK/room.toml IMC_VIEWS=$VIEWS timeout 120 "$ROOT/scripts/launch" full --exit-after 90 \
  >"$WORK/launch.out" 2>"$WORK/launch.err" &
launch_pid=$!
proc_track "$launch_pid"

# session_up: every window logged its place and every replica joined (or launch ended).
session_up() {
  ! alive "$launch_pid" && return 0
  [ "$(grep -c ': window [0-9]*x[0-9]* at' "$WORK/launch.err")" -ge $((VIEWS + 1)) ] &&
    [ "$(grep -c 'snapshot restored at seq' "$WORK/launch.err")" -ge 8 ]
}
wait_until 80 "$((VIEWS + 1)) windows and 8 joined replicas in the log" session_up ||
  fail "the session did not come up"
alive "$launch_pid" || fail "scripts/launch full ended before the session was up"
master=$(pgrep -f -- "/imc-master --config $WORK/room.toml")
[ "$(printf '%s\n' "$master" | grep -c .)" -eq 1 ] || fail "not one imc-master of this run: '$master'"
kill -TERM "$master"
wait "$launch_pid"
rc=$?
[ "$rc" -eq 0 ] || fail "scripts/launch full exited with $rc after the master's SIGTERM"
echo "launch full: $((SECONDS - start)) s (until all were up, then SIGTERM to the master)"

finals=$(grep -c '^final ' "$WORK/launch.out")
[ "$finals" -eq 9 ] || fail "expected 9 final lines (master + 8 replicas), got $finals"
unique=$(grep '^final ' "$WORK/launch.out" | sort -u)
[ "$(printf '%s\n' "$unique" | wc -l)" -eq 1 ] || fail "final lines differ: $(grep '^final ' "$WORK/launch.out")"
echo "identical: $unique"

expect() {  # expect WHO GEOMETRY: the program's log says where its window is
  grep -qF "$1: window $2" "$WORK/launch.err" || fail "no '$1: window $2' in the log"
}
expect "imc-replica left:left" "350x263 at (0, 0)"
expect "imc-replica front:left" "350x263 at (350, 0)"
expect "imc-replica right:left" "350x263 at (700, 0)"
expect "imc-replica floor:left" "350x263 at (350, 263)"
if [ "$VIEWS" = 8 ]; then
  expect "imc-replica left:right" "350x263 at (1050, 0)"
  expect "imc-replica front:right" "350x263 at (1400, 0)"
  expect "imc-replica right:right" "350x263 at (1750, 0)"
  expect "imc-replica floor:right" "350x263 at (1400, 263)"
  expect "imc-master" "350x263 at (1750, 263)"
else
  expect "imc-master" "350x263 at (700, 263)"
fi
windows=$(grep -c ': window [0-9]*x[0-9]* at' "$WORK/launch.err")
[ "$windows" -eq $((VIEWS + 1)) ] || fail "expected $((VIEWS + 1)) windows ($VIEWS views + master), got $windows"
echo "layout: $VIEWS views + master at their full_layout places"
# Nothing this run started is left (processes name their config file on the command
# line). launch reaps every child before it exits, so this looks at once.
if pgrep -f -- "$WORK/room.toml" >/dev/null; then fail "processes left running: $(pgrep -af -- "$WORK/room.toml")"; fi
echo "clean exit"
rm -rf "$WORK"
