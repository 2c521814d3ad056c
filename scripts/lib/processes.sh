# shellcheck shell=bash disable=SC2034  # LINE is set for the callers
# Shell helpers for scripts that start IMC programs and wait on them: scripts/launch and
# the end-to-end tests (tests/e2e/*.sh, tests/replay/processes_check.sh) source this file.
#
# A script waits on what the programs print (docs/live_session.md "What each program
# prints": the `listening on HOST:PORT` lines, the `final seq=N hash=0x...` lines, the
# JSON, the log lines), never on a fixed `sleep`: every wait here polls its condition
# every 50 ms up to a deadline and, when the deadline passes or the process it waits on
# exits first, says on stderr what it waited for and shows the last lines of the log.
#
# Child processes: proc_track PID... records children (started with `cmd &` by this
# shell); proc_stop_all stops and reaps every recorded child still running, by its pid
# only (a pid is signalled only while it is still a child of this shell, so a recycled
# pid is never hit). Install it in a trap for every exit path, e.g.
#   trap proc_stop_all EXIT; trap 'exit 130' INT; trap 'exit 143' TERM
# Deadlines are whole seconds (bash's $SECONDS); PROC_POLL (default 0.05) is the period.

PROC_PIDS=()
PROC_POLL=${PROC_POLL:-0.05}

proc_track() { PROC_PIDS+=("$@"); }

# alive PID: the process runs (one that exited is a zombie until waited for: not alive).
alive() {
  local stat
  stat=$(cat "/proc/$1/stat" 2>/dev/null) || return 1
  stat=${stat##*) }
  [ "${stat%% *}" != Z ]
}

# is_child PID: PID is a process this shell started (its parent is this shell).
is_child() {
  local stat fields
  stat=$(cat "/proc/$1/stat" 2>/dev/null) || return 1
  read -r -a fields <<<"${stat##*) }"
  [ "${fields[1]}" = "$$" ]
}

# show_log FILE [LINES]: the last lines of FILE on stderr, under its name.
show_log() {
  [ -s "$1" ] || return 0
  echo "---- last ${2:-15} lines of $1:" >&2
  tail -n "${2:-15}" "$1" >&2
}

# wait_for_line FILE REGEX SECONDS [PID]: waits until a line of FILE matches the
# extended REGEX and sets LINE to the first such line (no subshell: call it directly,
# not in $(...)). Fails (status 1) after SECONDS, or as soon as PID (the process writing
# FILE) has exited without printing it; then it says so on stderr with the last lines
# of FILE and of FILE's .err sibling (NAME.out -> NAME.err), if there is one.
wait_for_line() { wait_for_nth_line "$1" "$2" 1 "$3" "${4:-}"; }

# wait_for_nth_line FILE REGEX N SECONDS [PID]: the same for the N-th matching line
# (a log appended to by a restarted program).
wait_for_nth_line() {
  local file=$1 regex=$2 nth=$3 limit=$4 pid=${5:-} why
  local deadline=$((SECONDS + limit))
  while :; do
    proc_nth_match "$file" "$regex" "$nth" && return 0
    if [ -n "$pid" ] && ! alive "$pid"; then
      # It may have printed the line just before it exited.
      proc_nth_match "$file" "$regex" "$nth" && return 0
      why="pid $pid exited first"
      break
    fi
    if [ "$SECONDS" -ge "$deadline" ]; then
      why="timed out${pid:+ (pid $pid still running)}"
      break
    fi
    sleep "$PROC_POLL"
  done
  LINE=
  local which=
  [ "$nth" = 1 ] || which=" (match number $nth)"
  echo "wait_for_line: no line matching /$regex/$which in $file within $limit s: $why" >&2
  show_log "$file"
  if [ "${file%.out}" != "$file" ]; then show_log "${file%.out}.err"; fi
  return 1
}

# proc_nth_match FILE REGEX N: LINE = the N-th line of FILE matching REGEX, if there is
# one. Only whole lines count: a line still being written (no newline yet) could match
# `:[0-9]+$` with half its port.
proc_nth_match() {
  local whole
  [ -f "$1" ] || return 1
  whole=$(wc -l <"$1") || return 1
  LINE=$(head -n "$whole" "$1" | grep -m "$3" -E -- "$2" | sed -n "$3p") || true
  [ -n "$LINE" ]
}

# wait_until SECONDS WHAT COMMAND...: runs COMMAND every 50 ms until it succeeds; fails
# after SECONDS with "timed out after SECONDS s waiting for WHAT" on stderr.
wait_until() {
  local limit=$1 what=$2
  shift 2
  local deadline=$((SECONDS + limit))
  until "$@"; do
    if [ "$SECONDS" -ge "$deadline" ]; then
      echo "wait_until: timed out after $limit s waiting for $what" >&2
      return 1
    fi
    sleep "$PROC_POLL"
  done
}

# wait_pid PID SECONDS [NAME]: waits for the child PID to exit and returns its exit
# status; 124 (and a line on stderr naming NAME) when it still runs after SECONDS.
wait_pid() {
  local pid=$1 limit=$2 name=${3:-pid $1}
  local deadline=$((SECONDS + limit))
  while alive "$pid"; do
    if [ "$SECONDS" -ge "$deadline" ]; then
      echo "wait_pid: $name still running after $limit s" >&2
      return 124
    fi
    sleep "$PROC_POLL"
  done
  wait "$pid"
}

# wait_gone SECONDS PID...: waits until none of the PIDs runs; fails after SECONDS
# naming those still running.
wait_gone() {
  local limit=$1 pid running
  shift
  local deadline=$((SECONDS + limit))
  while :; do
    running=()
    for pid in "$@"; do alive "$pid" && running+=("$pid"); done
    [ ${#running[@]} -eq 0 ] && return 0
    if [ "$SECONDS" -ge "$deadline" ]; then
      echo "wait_gone: still running after $limit s: pid ${running[*]}" >&2
      return 1
    fi
    sleep "$PROC_POLL"
  done
}

# proc_stop_all [GRACE]: SIGTERM to every tracked child still running, SIGKILL to those
# left after GRACE seconds (default 2), then reaps them all. Safe to call twice, and
# under `set -e`.
proc_stop_all() {
  local grace=${1:-2} pid live=()
  for pid in "${PROC_PIDS[@]}"; do
    if is_child "$pid" && alive "$pid" && kill -TERM "$pid" 2>/dev/null; then live+=("$pid"); fi
  done
  if [ ${#live[@]} -gt 0 ] && ! wait_gone "$grace" "${live[@]}" 2>/dev/null; then
    for pid in "${live[@]}"; do
      if is_child "$pid" && alive "$pid"; then kill -KILL "$pid" 2>/dev/null || true; fi
    done
  fi
  for pid in "${PROC_PIDS[@]}"; do
    if is_child "$pid"; then wait "$pid" 2>/dev/null || true; fi
  done
  return 0
}

# port_base: prints a port P with P, P+1 and P+2 free to listen on now, for configs that
# need fixed ports. Below the ephemeral range (32768-60999), so no client socket of
# another test takes one of them meanwhile; checked against what is listening (8 tries).
port_base() {
  local base
  for _ in 1 2 3 4 5 6 7 8; do
    base=$((20000 + RANDOM % 12000))
    ss -ltnu 2>/dev/null | grep -qE ":($base|$((base + 1))|$((base + 2)))\b" || break
  done
  echo "$base"
}
