#!/usr/bin/env bash
# The network lab (issue 16): nine hosts, not one. Each program runs in a network
# namespace of its own (tests/lab/netns.sh: tracking server, master, replicas 0..7 on a
# bridge, addresses 192.0.2.0/24 that exist only inside the namespaces), from a config
# generated with those addresses, and the session must end with nine identical `final`
# lines equal to the in-process application of the master's command log.
#   lab.sh SCENARIO BIN_DIR LOGCHECK [FAULTPROXY]
# Scenarios (tests/lab/CMakeLists.txt registers each as a ctest):
#   multicast  the sync buffer to a multicast group across the bridge (thesis §3.6.2.2)
#   unicast    the sync buffer to the eight replicas' addresses ([network] sync_unicast)
#   rate       multicast, every link limited to LAB_RATE (default 100mbit) by tc tbf
# and the faults (issue 16), each ending in the same nine identical lines; `figure:`
# lines give what was measured:
#   kill       replica 3 SIGKILLed mid-session, restarted: its rejoin time
#   stop       replica 5 SIGSTOPped for 5 s, continued
#   link       replica 2 through imc-faultproxy: 50 +- 20 ms, partitioned 4 s..14 s
#   loss       sync buffer (unicast) with 1 % loss to replica 0, 10 % to replica 1
#   tracking   the tracking server killed, back after 5 s: the master's reconnect time
#   garbage    30 % of the tracking link's chunks garbled for 5 s: counted, skipped, logged
#   key        a session key ([network] key_file); intruders without it and with another
#              key are refused, the one with another key counted (refused_keys)
#   resync     replica 3 rejoins a 320k-face scene unlimited, over 1 Gbit/s and 100 Mbit/s
# Exits 77 (ctest: skipped) with the reason where namespaces cannot be made. Every
# process started is stopped by its pid and every namespace deleted on every exit path.
set -u
SCENARIO=$1
BIN=$2
LOGCHECK=$3
FAULTPROXY=${4:-$(dirname "$LOGCHECK")/imc-faultproxy}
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

start_tracksim() { start_tracksim_at 7700 "$1"; }  # on [tracking] server of lab.toml

TRACKSIM_STARTS=0
start_tracksim_at() {  # start_tracksim_at PORT SECONDS
  TRACKSIM_STARTS=$((TRACKSIM_STARTS + 1))
  lab_exec track "$BIN/imc-tracksim" --config "$WORK/lab.toml" --bind "${LAB_ADDR[track]}" --port "$1" \
    --script "$SESSION" --exit-after "$2" --from-first-request >>"$WORK/tracksim.out" 2>>"$WORK/tracksim.err" &
  TRACKSIM_PID=$!
  proc_track "$TRACKSIM_PID"
  wait_for_nth_line "$WORK/tracksim.out" "listening on ${LAB_ADDR[track]}:$1" "$TRACKSIM_STARTS" 30 "$TRACKSIM_PID" ||
    fail "imc-tracksim did not listen on ${LAB_ADDR[track]}:$1"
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

# start_replica INDEX SYNC_HOST:PORT [extra options...]: connects to [network] master_listen.
start_replica() {
  local i=$1 sync=$2 view=${SCREENS[$1]}
  shift 2
  lab_exec "r$i" "$BIN/imc-replica" --config "$WORK/lab.toml" --headless --screen "${view%%:*}" \
    --eye "${view##*:}" --sync "$sync" --json --exit-after 120 "$@" \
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

# start_cluster MODE SECONDS [master options...]: tracksim, the master (its tracking input starts once all
# eight joined) and the eight replicas, replica i with the options in REPLICA_EXTRA[i].
declare -a REPLICA_EXTRA REPLICA_SYNC
start_cluster() {
  local mode=$1 seconds=$2 i sync
  write_config "$mode"
  start_tracksim 60
  start_master "$seconds" "${@:3}"
  for i in "${ALL[@]}"; do
    sync=$LAB_GROUP:$SYNC_PORT
    [ "$mode" = multicast ] || sync=${LAB_ADDR[r$i]}:$SYNC_PORT
    sync=${REPLICA_SYNC[i]:-$sync}
    # shellcheck disable=SC2086  # REPLICA_EXTRA[i] is a list of options
    start_replica "$i" "$sync" ${REPLICA_EXTRA[i]:-}
  done
}

wait_started() {
  wait_for_line "$WORK/master.err" '8 replica\(s\) admitted; starting the tracking' 60 "$MASTER_PID" ||
    fail "the eight replicas never all joined"
}

# The end of every session: nine identical final lines, no command rejected, and each
# replica (but those in SYNC_EXEMPT) took >= MIN_SYNC sync buffers from its own host.
check_session() {  # check_session MODE MIN_SYNC
  local mode=$1 min_sync=$2 i
  finish
  check_identical
  for i in "${ALL[@]}"; do
    [ "$(json_field "$WORK/replica$i.out" rejected)" = 0 ] || fail "replica $i rejected commands"
    [[ " ${SYNC_EXEMPT:-} " == *" $i "* ]] || json_at_least "$WORK/replica$i.out" sync_accepted "$min_sync"
  done
  echo "sync buffer ($mode): master sent $(json_field "$WORK/master.out" sync_sent); replicas accepted" \
    "$(for i in "${ALL[@]}"; do printf '%s ' "$(json_field "$WORK/replica$i.out" sync_accepted)"; done)"
}

run_session() {  # run_session MODE SECONDS MIN_SYNC
  start_cluster "$1" "$2"
  check_session "$1" "$3"
  grep -q 'no session key (\[network\] key_file)' "$WORK/master.err" || fail "the master did not warn that it has no session key"
  [ "$(json_field "$WORK/master.out" admitted)" = 8 ] || fail "the master admitted $(json_field "$WORK/master.out" admitted), not 8"
}

now_ms() { echo $((${EPOCHREALTIME/./} / 1000)); }

# restored_count INDEX: how many snapshots the replica restored so far (all its starts).
restored_count() { grep -cE 'snapshot restored at seq [0-9]+' "$WORK/replica$1.err"; }

# wait_rejoined INDEX BEFORE SECONDS: the replica restored its snapshot number BEFORE+1.
wait_rejoined() {
  wait_for_nth_line "$WORK/replica$1.err" 'snapshot restored at seq [0-9]+' "$(($2 + 1))" "$3" \
    "${REPLICA_PID[$1]}" || fail "replica $1 did not rejoin"
}

# wait_all_restored SECONDS: every replica restored its first snapshot (joined).
wait_all_restored() {
  local i
  for i in "${ALL[@]}"; do
    wait_for_line "$WORK/replica$i.err" 'snapshot restored at seq [0-9]+' "$1" "${REPLICA_PID[i]}" || fail "replica $i never joined"
  done
}

# log_ms_between INDEX FIRST SECOND: ms between the replica's last log lines matching
# FIRST and SECOND, from their [HH:MM:SS.mmm] stamps.
log_ms_between() {
  local a b
  a=$(grep -E "$2" "$WORK/replica$1.err" | tail -n 1 | sed -nE 's/^\[([0-9]+):([0-9]+):([0-9]+)\.([0-9]+)\].*/\1 \2 \3 \4/p')
  b=$(grep -E "$3" "$WORK/replica$1.err" | tail -n 1 | sed -nE 's/^\[([0-9]+):([0-9]+):([0-9]+)\.([0-9]+)\].*/\1 \2 \3 \4/p')
  [ -n "$a" ] && [ -n "$b" ] || {
    echo "?"
    return
  }
  read -r ah am as ams <<<"$a"
  read -r bh bm bs bms <<<"$b"
  echo $(((10#$bh * 3600000 + 10#$bm * 60000 + 10#$bs * 1000 + 10#$bms) - (10#$ah * 3600000 + 10#$am * 60000 + 10#$as * 1000 + 10#$ams)))
}

client_of() {  # client_of INDEX: the replica's client number at the master (its last admission)
  grep -E 'admitted as client [0-9]+' "$WORK/replica$1.err" | tail -n 1 | sed -nE 's/.*admitted as client ([0-9]+).*/\1/p'
}

# kill: replica 3 is killed (SIGKILL) mid-session and started again; it rejoins by a
# snapshot. Figure: the time from its new start to its snapshot restored.
scenario_kill() {
  local client t0 t1 before
  start_cluster multicast 16
  wait_started
  wait_all_restored 30
  client=$(client_of 3)
  sleep 2  # into the session's edits
  kill -KILL "${REPLICA_PID[3]}"
  wait "${REPLICA_PID[3]}" 2>/dev/null
  wait_for_line "$WORK/master.err" "client $client: offline: " 20 "$MASTER_PID" || fail "the master never saw replica 3 go"
  before=$(restored_count 3)
  t0=$(now_ms)
  start_replica 3 "$LAB_GROUP:$SYNC_PORT"
  wait_rejoined 3 "$before" 30
  t1=$(now_ms)
  echo "figure: kill: replica 3 rejoined $((t1 - t0)) ms after its restart ($LINE)"
  SYNC_EXEMPT="3" check_session multicast 100
  json_at_least "$WORK/replica3.out" applied 2
}

# stop: replica 5 is stopped (SIGSTOP) for 5 s and continued. It is dropped (stuck) or
# catches up from its socket; either way it ends identical.
scenario_stop() {
  local client t0 t1 dropped=no
  start_cluster multicast 16
  wait_started
  wait_all_restored 30
  sleep 2
  client=$(client_of 5)
  kill -STOP "${REPLICA_PID[5]}"
  sleep 5
  kill -CONT "${REPLICA_PID[5]}"
  t0=$(now_ms)
  if grep -q "client $client: offline: " "$WORK/master.err"; then
    dropped=yes
    wait_rejoined 5 1 30
    t1=$(now_ms)
    echo "figure: stop: replica 5 dropped ($(grep -m1 "client $client: offline: " "$WORK/master.err" | sed 's/.*offline: //')), rejoined $((t1 - t0)) ms after SIGCONT"
  else
    echo "figure: stop: replica 5 not dropped, it caught up from its socket"
  fi
  SYNC_EXEMPT="5" check_session multicast 100
  echo "stop: dropped=$dropped"
}

# start_proxy NAME HOST MODE LISTEN UPSTREAM SCHEDULE...: imc-faultproxy in HOST's namespace.
start_proxy() {
  local name=$1 host=$2 mode=$3 listen=$4 upstream=$5
  shift 5
  local args=() f
  for f in "$@"; do args+=(--fault "$f"); done
  lab_exec "$host" "$FAULTPROXY" "--$mode" "$listen=$upstream" --seed 16 "${args[@]}" \
    >"$WORK/$name.out" 2>"$WORK/$name.err" &
  proc_track "$!"
  PROXY_PID[$name]=$!
  wait_for_line "$WORK/$name.out" 'listening on ' 20 "$!" || fail "imc-faultproxy $name did not start"
}
declare -A PROXY_PID

stop_proxy() {  # stop_proxy NAME: SIGTERM; PROXY_LINE = its counts line (call it directly)
  kill -TERM "${PROXY_PID[$1]}"
  wait_pid "${PROXY_PID[$1]}" 10 "imc-faultproxy $1" || fail "imc-faultproxy $1 did not exit cleanly"
  PROXY_LINE=$(tail -n 1 "$WORK/$1.out")
}

# link: replica 2 reaches the master through imc-faultproxy (in the master's namespace):
# 50 ms +- 20 ms each way from the start, and partitioned from 4 s to 14 s.
scenario_link() {
  local m=${LAB_ADDR[master]}
  start_proxy link master tcp "$m:7100" "$m:7000" "0 - delay 50 20" "4 14 partition"
  REPLICA_EXTRA[2]="--master $m:7100"
  start_cluster multicast 22
  wait_started
  SYNC_EXEMPT="" check_session multicast 100
  stop_proxy link
  echo "figure: link: $PROXY_LINE"
}

# loss: the sync buffer by unicast; replica 0's datagrams go through imc-faultproxy with
# 1 % loss, replica 1's with 10 % (each proxy in the replica's namespace, on its address,
# to the replica on 127.0.0.1).
scenario_loss() {
  local i
  for i in 0 1; do
    REPLICA_SYNC[i]="127.0.0.1:7002"
  done
  start_proxy loss1 r0 udp "${LAB_ADDR[r0]}:$SYNC_PORT" "127.0.0.1:7002" "0 - loss 1"
  start_proxy loss10 r1 udp "${LAB_ADDR[r1]}:$SYNC_PORT" "127.0.0.1:7002" "0 - loss 10"
  start_cluster unicast 14
  wait_started
  check_session unicast 100
  stop_proxy loss1
  echo "figure: loss 1 %: $PROXY_LINE"
  stop_proxy loss10
  echo "figure: loss 10 %: $PROXY_LINE"
}

# tracking: the tracking server is killed mid-session and started again 5 s later; the
# master keeps the last pose, reconnects by itself, and the session ends identical.
scenario_tracking() {
  start_cluster multicast 24  # the master's reconnect backoff may reach 6.4 s
  wait_started
  sleep 3
  kill -KILL "$TRACKSIM_PID"
  wait "$TRACKSIM_PID" 2>/dev/null
  # A FIN or, as the kill may land mid-reply, a reset.
  wait_for_line "$WORK/master.err" 'tracking: (server closed the connection|read error)' 10 "$MASTER_PID" ||
    fail "the master did not see the tracking server go"
  sleep 5
  local t0 t1
  start_tracksim 60
  t0=$(now_ms)
  wait_for_nth_line "$WORK/master.err" 'tracking: connected' 2 20 "$MASTER_PID" || fail "the master did not reconnect"
  t1=$(now_ms)
  check_session multicast 100
  json_at_least "$WORK/master.out" tracking_connections 2
  echo "figure: tracking: gone 5 s; the master reconnected $((t1 - t0)) ms after the server's restart;" \
    "connections=$(json_field "$WORK/master.out" tracking_connections) replies=$(json_field "$WORK/master.out" tracking_replies)" \
    "timeouts=$(json_field "$WORK/master.out" tracking_timeouts)"
}

# garbage: the master's tracking link goes through imc-faultproxy, which garbles 30 % of
# the chunks from 3 s to 8 s: the master counts the malformed replies and skips them.
scenario_garbage() {
  local t=${LAB_ADDR[track]}
  start_proxy garbage track tcp "$t:7701" "$t:7700" "3 8 corrupt 30"
  write_config multicast
  sed -i "s|^server = .*|server = \"$t:7701\"|" "$WORK/lab.toml"
  start_tracksim_at 7700 60
  start_master 16
  for i in "${ALL[@]}"; do start_replica "$i" "$LAB_GROUP:$SYNC_PORT"; done
  wait_started
  check_session multicast 100
  json_at_least "$WORK/master.out" tracking_malformed 1
  stop_proxy garbage
  echo "figure: garbage: malformed=$(json_field "$WORK/master.out" tracking_malformed)" \
    "timeouts=$(json_field "$WORK/master.out" tracking_timeouts) $PROXY_LINE"
  grep -m 2 -iE "malformed" "$WORK/master.err" || true
}

# resync: a still session on a sphere of LAB_FACES faces (default 320000); replica 3's
# link is limited to each of LAB_RESYNC_RATES (default "1gbit 100mbit") by tc tbf, and
# replica 3 is killed and restarted under each: the time from its new start to its
# snapshot restored (connect, HELLO, the snapshot over the limited link, restore).
scenario_resync() {
  local faces=${LAB_FACES:-320000} rate t0 t1 client before
  SESSION=$ROOT/tests/e2e/still.track
  start_cluster multicast 0 --test-sphere "$faces"
  wait_started
  wait_all_restored 60
  for rate in ${LAB_RESYNC_RATES:-none 1gbit 100mbit}; do
    [ "$rate" = none ] || lab_rate r3 "$rate" || fail "tc tbf on r3"
    client=$(client_of 3)
    kill -KILL "${REPLICA_PID[3]}"
    wait "${REPLICA_PID[3]}" 2>/dev/null
    wait_for_line "$WORK/master.err" "client $client: offline: " 20 "$MASTER_PID" || fail "the master never saw replica 3 go"
    before=$(restored_count 3)
    t0=$(now_ms)
    start_replica 3 "$LAB_GROUP:$SYNC_PORT"
    wait_rejoined 3 "$before" 60
    t1=$(now_ms)
    echo "figure: resync: $faces-face sphere, replica 3's link at $rate: rejoined $((t1 - t0)) ms after its" \
      "restart, $(log_ms_between 3 'admitted as client' 'snapshot restored') ms from admitted to restored;" \
      "$(grep 'snapshot sent' "$WORK/master.err" | tail -n 1 | sed -E 's/.*, ([0-9]+) bytes\)/\1/') bytes"
  done
  kill -TERM "$MASTER_PID"
  SYNC_EXEMPT="3" check_session multicast 10
}

# key: [network] key_file on the master and the eight replicas (a fresh key); two
# intruders on replica 7's host: one without a key (it sees the challenge and gives up,
# exit 3), one with another key (refused by the master and counted, exit 3). Neither is
# admitted, and the session ends in nine identical final lines.
new_key() { od -An -tx1 -N32 /dev/urandom | tr -d ' \n'; }
scenario_key() {
  local rc
  write_config multicast
  new_key >"$WORK/session.key"
  new_key >"$WORK/other.key"
  cp "$WORK/lab.toml" "$WORK/nokey.toml"
  sed -i "s|^replica_queue_limit_bytes = .*|&\nkey_file = \"$WORK/session.key\"|" "$WORK/lab.toml"
  grep -q '^key_file = ' "$WORK/lab.toml" || fail "no key_file in the lab's config"
  start_tracksim 60
  start_master 16
  grep -q 'no session key' "$WORK/master.err" && fail "the master warned of no session key although it has one"
  for i in "${ALL[@]}"; do start_replica "$i" "$LAB_GROUP:$SYNC_PORT"; done
  wait_started
  lab_exec r7 "$BIN/imc-replica" --config "$WORK/nokey.toml" --headless --screen front --eye left \
    >"$WORK/intruder_nokey.out" 2>"$WORK/intruder_nokey.err" &
  proc_track "$!"
  wait_pid "$!" 20 "the intruder without a key"
  rc=$?
  [ "$rc" = 3 ] || fail "the intruder without a key exited with $rc, not 3 (refused)"
  grep -q 'the master requires a session key' "$WORK/intruder_nokey.err" || fail "the intruder without a key did not say why"
  lab_exec r7 "$BIN/imc-replica" --config "$WORK/lab.toml" --key-file "$WORK/other.key" --headless --screen front \
    --eye left >"$WORK/intruder_other.out" 2>"$WORK/intruder_other.err" &
  proc_track "$!"
  wait_pid "$!" 20 "the intruder with another key"
  rc=$?
  [ "$rc" = 3 ] || fail "the intruder with another key exited with $rc, not 3 (refused)"
  grep -q 'after our session key answer' "$WORK/intruder_other.err" || fail "the intruder with another key did not say why"
  if grep -q 'admitted as client' "$WORK"/intruder_*.err; then fail "an intruder was admitted"; fi
  check_session multicast 100
  grep -q 'refused: its session key proof does not verify' "$WORK/master.err" || fail "the master did not log the refusal"
  json_at_least "$WORK/master.out" refused_keys 1
  [ "$(json_field "$WORK/master.out" admitted)" = 8 ] || fail "the master admitted $(json_field "$WORK/master.out" admitted), not 8"
  echo "figure: key: 8 admitted with the key; refused_keys=$(json_field "$WORK/master.out" refused_keys);" \
    "$(grep -m1 'the master requires' "$WORK/intruder_nokey.err" | sed 's/.*imc-replica [a-z:]*: //')"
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
  kill | stop | link | loss | tracking | garbage | resync | key) "scenario_$SCENARIO" ;;
  *) fail "unknown scenario '$SCENARIO'" ;;
esac
LAB_PASSED=1
echo "PASS: lab $SCENARIO"
