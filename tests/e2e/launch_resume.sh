#!/usr/bin/env bash
# scripts/launch supervises the master (headless):
#   launch_resume.sh ROOT BIN_DIR
# `scripts/launch full` on a copy of the bundled config with free ports and a session
# root of its own; once the eight replicas joined, the master is killed (SIGKILL, found
# by its config file's path on its command line). launch must say it restarts it with
# --resume, the new master must resume the session (`resume: ... rebuilt at seq N`) and
# all eight replicas rejoin it; then the new master is stopped (SIGTERM), launch exits 0
# and the nine final lines (the resumed master and the eight replicas) are identical.
set -u
ROOT=$1
BIN=$2
WORK=$(mktemp -d "${TMPDIR:-/tmp}/imc-e2e-launch-resume.XXXXXX")  # kept on failure
export XDG_DATA_HOME="$WORK/data"  # the mesh library of this run only (README "The mesh library")
# shellcheck source=../../scripts/lib/processes.sh
source "$ROOT/scripts/lib/processes.sh"
trap proc_stop_all EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
fail() {
  echo "FAIL: $*" >&2
  show_log "$WORK/launch.out" 20
  show_log "$WORK/launch.err" 60
  exit 1
}
base=$(port_base)
# The master's port is fixed here (a restart listens where the first one did).
sed -e "s/127.0.0.1:7000/127.0.0.1:$base/" -e "s/127.0.0.1:7001/127.0.0.1:$((base + 1))/" \
    -e "s/127.0.0.1:7700/127.0.0.1:$((base + 2))/" "$ROOT/config/default.toml" >"$WORK/room.toml"
sed -i "s|^\[session\]\$|[session]\ndir = \"$WORK/sessions\"|" "$WORK/room.toml"
grep -q "127.0.0.1:$((base + 2))" "$WORK/room.toml" || fail "could not rewrite the ports of the config"
grep -q "^dir = \"$WORK/sessions\"" "$WORK/room.toml" || fail "could not set [session] dir"

IMC_BIN=$BIN IMC_CONFIG=$WORK/room.toml IMC_HEADLESS=1 timeout 150 "$ROOT/scripts/launch" full --exit-after 120 \
  >"$WORK/launch.out" 2>"$WORK/launch.err" &
launch_pid=$!
proc_track "$launch_pid"
joined() { ! alive "$launch_pid" || [ "$(grep -c 'snapshot restored at seq' "$WORK/launch.err")" -ge "$1" ]; }
wait_until 60 "8 joined replicas" joined 8 || fail "the session did not come up"
alive "$launch_pid" || fail "scripts/launch full ended before the session was up"
master=$(pgrep -f -- "/imc-master --config $WORK/room.toml")
[ "$(printf '%s\n' "$master" | grep -c .)" -eq 1 ] || fail "not one imc-master of this run: '$master'"
kill -KILL "$master"
restarted() { grep -q 'restarting it with --resume' "$WORK/launch.err"; }
wait_until 20 "launch restarting the master" restarted || fail "launch did not restart the master"
resumed() { grep -q 'resume: .* rebuilt at seq [0-9]*' "$WORK/launch.err"; }
wait_until 30 "the new master resuming" resumed || fail "the new master did not resume"
grep -m1 -o 'resume: .* rebuilt at seq [0-9]*.*' "$WORK/launch.err"
wait_until 30 "8 replicas rejoined" joined 16 || fail "the replicas did not rejoin the resumed master"
master=$(pgrep -f -- "/imc-master --config $WORK/room.toml")
[ "$(printf '%s\n' "$master" | grep -c .)" -eq 1 ] || fail "not one resumed imc-master: '$master'"
kill -TERM "$master"
wait "$launch_pid"
rc=$?
[ "$rc" -eq 0 ] || fail "scripts/launch full exited with $rc after the resumed master's SIGTERM"
finals=$(grep -c '^final ' "$WORK/launch.out")
[ "$finals" -eq 9 ] || fail "expected 9 final lines (resumed master + 8 replicas), got $finals"
unique=$(grep '^final ' "$WORK/launch.out" | sort -u)
[ "$(printf '%s\n' "$unique" | wc -l)" -eq 1 ] || fail "final lines differ: $(grep '^final ' "$WORK/launch.out")"
echo "identical after a supervised restart: $unique"
if pgrep -f -- "$WORK/room.toml" >/dev/null; then fail "processes left running: $(pgrep -af -- "$WORK/room.toml")"; fi
rm -rf "$WORK"
