# Shell helpers for the end-to-end tests (sourced by run.sh): start real imc-tracksim,
# imc-master and imc-replica processes on loopback with ephemeral ports, wait for them
# with bounded timeouts, and compare their `final seq=... hash=...` lines. Every process
# started here is killed by its pid on exit; nothing else is touched.

E2E_PIDS=()
E2E_SCREENS=(front:left front:right left:left left:right right:left right:right floor:left floor:right)

e2e_cleanup() {
  local pid
  for pid in "${E2E_PIDS[@]}"; do kill -KILL "$pid" 2>/dev/null || true; done
}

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

# alive PID: running (a child that exited stays a zombie until waited for: not alive).
alive() {
  local stat
  stat=$(cat "/proc/$1/stat" 2>/dev/null) || return 1
  stat=${stat##*) }
  [ "${stat%% *}" != Z ]
}

# wait_for_line FILE REGEX SECONDS [PID]: prints the first matching line; fails early
# when PID (the process writing FILE) has exited without printing it.
wait_for_line() {
  local file=$1 regex=$2 limit=$3 pid=${4:-} line
  local deadline=$((SECONDS + limit))
  while [ "$SECONDS" -lt "$deadline" ]; do
    line=$(grep -m1 -E "$regex" "$file" 2>/dev/null || true)
    if [ -n "$line" ]; then
      echo "$line"
      return 0
    fi
    if [ -n "$pid" ] && ! alive "$pid"; then
      line=$(grep -m1 -E "$regex" "$file" 2>/dev/null || true)
      [ -n "$line" ] && { echo "$line"; return 0; }
      return 1
    fi
    sleep 0.05
  done
  return 1
}

# wait_pid PID SECONDS: waits for a child to exit; 124 when it did not in time.
wait_pid() {
  local pid=$1 limit=$2
  local deadline=$((SECONDS + limit))
  while [ "$SECONDS" -lt "$deadline" ]; do
    if ! alive "$pid"; then
      wait "$pid"
      return $?
    fi
    sleep 0.05
  done
  return 124
}

start_tracksim() {  # start_tracksim SCRIPT SECONDS -> sets TRACK_PORT
  "$BIN/imc-tracksim" --port 0 --bind 127.0.0.1 --script "$1" --exit-after "$2" \
    >"$WORK/tracksim.out" 2>"$WORK/tracksim.err" &
  E2E_PIDS+=($!)
  TRACKSIM_PID=$!
  local line
  line=$(wait_for_line "$WORK/tracksim.out" 'listening on' 20 "$TRACKSIM_PID") || fail "imc-tracksim did not start"
  TRACK_PORT=${line##*:}
}

start_master() {  # start_master SECONDS [extra options...] -> MASTER_PID, MASTER_PORT
  local seconds=$1
  shift
  # shellcheck disable=SC2086  # MASTER_SYNC is a list of options
  "$BIN/imc-master" --headless --tracking "127.0.0.1:${TRACK_PORT:-9}" --listen 127.0.0.1:0 ${MASTER_SYNC:---no-sync} \
    --exit-after "$seconds" --command-log "$WORK/master.clog" --record "$WORK/master.capture" --json "$@" \
    >"$WORK/master.out" 2>"$WORK/master.err" &
  E2E_PIDS+=($!)
  MASTER_PID=$!
  local line
  line=$(wait_for_line "$WORK/master.out" 'listening on' 20 "$MASTER_PID") || fail "imc-master did not start"
  MASTER_PORT=${line##*:}
}

start_replica() {  # start_replica INDEX [extra options...] -> REPLICA_PID[INDEX]
  local i=$1 view
  shift
  view=${E2E_SCREENS[$i]}
  "$BIN/imc-replica" --headless --master "127.0.0.1:$MASTER_PORT" --screen "${view%%:*}" --eye "${view##*:}" \
    --json --exit-after 120 "$@" >"$WORK/replica$i.out" 2>>"$WORK/replica$i.err" &
  E2E_PIDS+=($!)
  REPLICA_PID[$i]=$!
}

# Waits for the master and the replicas given (indices) to finish; checks exit codes.
finish_cluster() {
  local rc i
  wait_pid "$MASTER_PID" 90
  rc=$?
  [ "$rc" -eq 0 ] || fail "imc-master exited with $rc"
  for i in "$@"; do
    wait_pid "${REPLICA_PID[$i]}" 20
    rc=$?
    [ "$rc" -eq 0 ] || fail "replica $i exited with $rc"
  done
}

final_line() { grep -m1 '^final ' "$1"; }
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
  "$LOGCHECK" "$WORK/master.clog" >"$WORK/logcheck.out" 2>"$WORK/logcheck.err" || fail "command log check failed"
  local reference
  reference=$(final_line "$WORK/logcheck.out")
  [ "$reference" = "$unique" ] || fail "in-process replay of the command log gives '$reference', the cluster '$unique'"
  echo "identical: $unique ($# replicas + master + in-process log)"
}
