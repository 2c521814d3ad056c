#!/usr/bin/env bash
# `scripts/launch sim` under Xvfb (tests/e2e/CMakeLists.txt runs it through xvfb-run):
#   launch_sim.sh ROOT BIN_DIR
# The thesis's default launch: the keyboard-driven simulator window (imc-tracksim
# --window, no keys pressed here), the windowed master and eight replicas, on a copy of
# the bundled config with free ports. Checks that the simulator serves, the windows come
# up and every replica joins, that the master's SIGTERM ends launch with exit 0, the
# nine final lines identical, and nothing of the run left (the simulator included).
set -u
ROOT=$1
BIN=$2
WORK=$(mktemp -d "${TMPDIR:-/tmp}/imc-e2e-launch-sim.XXXXXX")  # kept on failure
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
IMC_BIN=$BIN IMC_CONFIG=$WORK/room.toml timeout 120 "$ROOT/scripts/launch" sim --exit-after 90 \
  >"$WORK/launch.out" 2>"$WORK/launch.err" &
launch_pid=$!
proc_track "$launch_pid"

# session_up: the simulator serves, the master and the four left-eye windows are up
# and every replica joined (or launch ended).
session_up() {
  ! alive "$launch_pid" && return 0
  grep -q 'imc-tracksim: listening on' "$WORK/launch.out" &&
    [ "$(grep -c ': window [0-9]*x[0-9]* at' "$WORK/launch.err")" -ge 5 ] &&
    [ "$(grep -c 'snapshot restored at seq' "$WORK/launch.err")" -ge 8 ]
}
wait_until 80 "the simulator, 5 windows and 8 joined replicas in the log" session_up ||
  fail "the session did not come up"
alive "$launch_pid" || fail "scripts/launch sim ended before the session was up"
pgrep -f -- "/imc-tracksim --config $WORK/room.toml --window" >/dev/null ||
  fail "no imc-tracksim --window of this run"
master=$(pgrep -f -- "/imc-master --config $WORK/room.toml")
[ "$(printf '%s\n' "$master" | grep -c .)" -eq 1 ] || fail "not one imc-master of this run: '$master'"
kill -TERM "$master"
wait "$launch_pid"
rc=$?
[ "$rc" -eq 0 ] || fail "scripts/launch sim exited with $rc after the master's SIGTERM"
echo "launch sim: $((SECONDS - start)) s (until all were up, then SIGTERM to the master)"
finals=$(grep -c '^final ' "$WORK/launch.out")
[ "$finals" -eq 9 ] || fail "expected 9 final lines (master + 8 replicas), got $finals"
unique=$(grep '^final ' "$WORK/launch.out" | sort -u)
[ "$(printf '%s\n' "$unique" | wc -l)" -eq 1 ] || fail "final lines differ: $(grep '^final ' "$WORK/launch.out")"
echo "identical: $unique"
if pgrep -f -- "$WORK/room.toml" >/dev/null; then fail "processes left running: $(pgrep -af -- "$WORK/room.toml")"; fi
echo "clean exit (the simulator window stopped with the session)"
rm -rf "$WORK"
