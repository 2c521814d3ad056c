#!/usr/bin/env bash
# processes_check.sh EXPECTED_RC REGEX IMC-REPLAY ARGS...: runs `imc-replay run
# --processes ... --keep-logs`, checks its exit status and that its output matches REGEX,
# and that no program it started is left running (each one's command line names the
# run's log directory, which imc-replay prints as "logs kept in DIR"). imc-replay reaps
# every child before it exits, so the check looks at once: nothing to wait for.
set -u
# shellcheck source=../../scripts/lib/processes.sh
source "$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/scripts/lib/processes.sh"
expected_rc=$1
regex=$2
shift 2
out=$(mktemp "${TMPDIR:-/tmp}/imc-processes-check.XXXXXX")
# In the background, so that a signal (ctest's timeout) stops it too (trap below).
"$@" --keep-logs >"$out" 2>&1 &
run_pid=$!
proc_track "$run_pid"
trap proc_stop_all EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
wait "$run_pid"
rc=$?
cat "$out"
fail() {
  echo "FAIL: $*" >&2
  rm -f "$out"
  exit 1
}
dir=$(sed -n 's/.*logs kept in \(\/[^ ]*\).*/\1/p' "$out" | head -n1)
[ -n "$dir" ] || fail "imc-replay printed no 'logs kept in DIR'"
for p in /proc/[0-9]*; do
  cmd=$(tr '\0' ' ' <"$p/cmdline" 2>/dev/null) || continue
  case "$cmd" in
    *"$dir/"*) fail "left running: pid ${p#/proc/}: $cmd" ;;
  esac
done
[ "$rc" = "$expected_rc" ] || fail "exit status $rc, expected $expected_rc"
grep -qE "$regex" "$out" || fail "the output does not match: $regex"
rm -rf "$dir" "$out"
echo "PASS: exit status $rc, output matches, no program left running"
