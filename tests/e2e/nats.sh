#!/usr/bin/env bash
# The session log on NATS JetStream (docs/nats.md), end to end on loopback:
#   nats.sh SCENARIO BIN_DIR LOGCHECK
# follow  | one nats-server -js (temporary store, a free port); imc-master publishing
#         | ([publish] nats in its config, a keyframe every second) with its eight local
#         | replicas, and four followers: one from the start, one started late (from a
#         | keyframe), one killed (SIGKILL) and restarted, one fed a corrupted keyframe
#         | (refused: it follows from the stream's first command). Every follower's final
#         | line equals the nine local ones and the in-process replay of the command log;
#         | imc-replay chain/run of nats://.../SESSION equal those of the capture file.
# down    | the server is down when the master starts and comes up seconds later: the
#         | master says so, holds its backlog and publishes it; a follower gets it all.
# window  | a follower in a window (screen left, eye right) and imc-viewer (free camera)
#         | end on the master's final line and write their last frames (under xvfb-run).
# cluster | three nats-servers in a JetStream cluster, the stream with three replicas
#         | (R3); one server is killed mid-session: no command is lost, the followers
#         | (connected to the other two) carry on to the same final line.
set -u
SCENARIO=$1
BIN=$2
LOGCHECK=$3
HERE=$(cd "$(dirname "$0")" && pwd)
WORK=$(mktemp -d "${TMPDIR:-/tmp}/imc-e2e-nats-$SCENARIO.XXXXXX")
export XDG_DATA_HOME="$WORK/data"  # the mesh library of this run only (README "The mesh library")
# shellcheck source=cluster.sh
source "$HERE/cluster.sh"
SESSION=$HERE/session.track
ALL=(0 1 2 3 4 5 6 7)
declare -a REPLICA_PID
declare -a NATS_PID NATS_PORT

command -v nats-server >/dev/null || { echo "nats-server not installed: skipped"; exit 77; }

# start_nats INDEX [extra options...] -> NATS_PID[INDEX], NATS_PORT[INDEX] (client port)
start_nats() {
  local i=$1
  shift
  mkdir -p "$WORK/store$i"
  nats-server -js -a 127.0.0.1 -p "${NATS_FIXED_PORT:--1}" -sd "$WORK/store$i" "$@" >"$WORK/nats$i.out" 2>&1 &
  NATS_PID[i]=$!
  proc_track "${NATS_PID[i]}"
  wait_for_line "$WORK/nats$i.out" 'Listening for client connections on .*:[0-9]+$' 20 "${NATS_PID[i]}" ||
    fail "nats-server $i did not start"
  NATS_PORT[i]=${LINE##*:}
}

# start_follower NAME URL [extra options...] -> FOLLOWER_PID (output NAME.out / NAME.err)
start_follower() {
  local name=$1 url=$2
  shift 2
  "$BIN/imc-replica" --headless --follow "$url" --json --exit-after 120 "$@" >"$WORK/$name.out" 2>"$WORK/$name.err" &
  FOLLOWER_PID=$!
  proc_track "$FOLLOWER_PID"
}

finish_follower() {  # finish_follower NAME PID
  local rc
  wait_pid "$2" 60 "follower $1"
  rc=$?
  [ "$rc" -eq 0 ] || fail "follower $1 exited with $rc"
  [ "$(final_line "$WORK/$1.out")" = "$(final_line "$WORK/master.out")" ] ||
    fail "follower $1: '$(final_line "$WORK/$1.out")', the master: '$(final_line "$WORK/master.out")'"
  [ "$(json_field "$WORK/$1.out" shut_down)" = true ] || fail "follower $1 did not see SERVER_SHUTDOWN"
  echo "follower $1: $(final_line "$WORK/$1.out") $(grep -m1 '^{' "$WORK/$1.out")"
}

free_port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }

room_config() {  # room_config URL -> $WORK/room.toml: a keyframe every second, publishing to URL
  sed -e "s|^nats = \"\"|nats = \"$1\"|" -e 's|^keyframe_interval_s = .*|keyframe_interval_s = 1.0|' \
    "$HERE/../../config/default.toml" >"$WORK/room.toml"
  grep -q "^nats = \"$1\"" "$WORK/room.toml" || fail "config/default.toml has no [publish] nats line"
}

case "$SCENARIO" in
  follow)
    start_nats 0
    url=nats://127.0.0.1:${NATS_PORT[0]}
    room_config "$url/e2e"
    start_tracksim "$SESSION" 40
    start_master 18 --config "$WORK/room.toml"
    for i in "${ALL[@]}"; do start_replica "$i"; done
    start_follower first "$url/e2e"
    first=$FOLLOWER_PID
    start_follower killed "$url/e2e"
    killed=$FOLLOWER_PID
    wait_for_nth_line "$WORK/master.err" 'publish: keyframe at seq [1-9]' 3 30 "$MASTER_PID" ||
      fail "the master published no third keyframe"
    kill -KILL "$killed"
    wait "$killed" 2>/dev/null
    start_follower restarted "$url/e2e"
    restarted=$FOLLOWER_PID
    start_follower late "$url/e2e"
    late=$FOLLOWER_PID
    start_follower corrupt "$url/e2e" --corrupt-keyframe
    corrupt=$FOLLOWER_PID
    finish_cluster "${ALL[@]}"
    check_identical "${ALL[@]}"
    finish_follower first "$first"
    finish_follower restarted "$restarted"
    finish_follower late "$late"
    finish_follower corrupt "$corrupt"
    [ "$(json_field "$WORK/late.out" keyframe_starts)" = 1 ] || fail "the late follower did not start from a keyframe"
    [ "$(json_field "$WORK/restarted.out" keyframe_starts)" = 1 ] || fail "the restarted follower did not start from a keyframe"
    [ "$(json_field "$WORK/corrupt.out" keyframes_refused)" = 1 ] || fail "the corrupted keyframe was not refused"
    [ "$(json_field "$WORK/corrupt.out" stream_starts)" = 1 ] || fail "the corrupt follower did not go to the stream's start"
    grep -q 'publish: stream IMC_e2e: .* dropped 0 command(s), 0 keyframe(s); .* 0 left unpublished' "$WORK/master.err" ||
      fail "the master's publish summary: $(grep 'publish: stream' "$WORK/master.err")"
    # The archive: imc-replay reads the session from the stream as from the capture file.
    "$BIN/imc-replay" chain "$url/e2e" >"$WORK/stream_chain.out" 2>"$WORK/stream_chain.err" ||
      fail "imc-replay chain $url/e2e failed"
    "$BIN/imc-replay" chain "$WORK/master.capture" >"$WORK/file_chain.out" 2>"$WORK/file_chain.err" ||
      fail "imc-replay chain master.capture failed"
    cmp -s "$WORK/stream_chain.out" "$WORK/file_chain.out" || fail "the stream's chain differs from the capture file's"
    [ "$(final_line "$WORK/stream_chain.out")" = "$(final_line "$WORK/master.out")" ] ||
      fail "the stream replays to '$(final_line "$WORK/stream_chain.out")'"
    "$BIN/imc-replay" run "$url/e2e" >"$WORK/stream_run.out" 2>"$WORK/stream_run.err" || fail "imc-replay run $url/e2e failed"
    master_final=$(final_line "$WORK/master.out")
    grep -q "^  master  *${master_final#final }$" "$WORK/stream_run.out" &&
      grep -q '^identical: yes (9/9 instances)$' "$WORK/stream_run.out" ||
      fail "imc-replay run of the stream: $(cat "$WORK/stream_run.out")"
    echo "the stream replays identically (chain = the capture file's chain; run: 9/9 at ${master_final#final })"
    ;;
  down)
    port=$(free_port)
    start_tracksim "$SESSION" 40
    start_master 14 --publish "nats://127.0.0.1:$port/down"
    for i in "${ALL[@]}"; do start_replica "$i"; done
    wait_for_line "$WORK/master.err" 'publish: .*holding [0-9]+ message\(s\)' 20 "$MASTER_PID" ||
      fail "the master did not say that the server is down"
    NATS_FIXED_PORT=$port start_nats 0
    wait_for_line "$WORK/master.err" 'publish: the server takes messages again' 30 "$MASTER_PID" ||
      fail "the master did not catch up"
    start_follower follower "nats://127.0.0.1:$port/down"
    follower=$FOLLOWER_PID
    finish_cluster "${ALL[@]}"
    check_identical "${ALL[@]}"
    finish_follower follower "$follower"
    grep -q 'publish: stream IMC_down: .* dropped 0 command(s), 0 keyframe(s); .* 0 left unpublished' "$WORK/master.err" ||
      fail "the master's publish summary: $(grep 'publish: stream' "$WORK/master.err")"
    ;;
  cluster)
    # Three servers, each with a fixed client and cluster port (routes need them known).
    for i in 0 1 2; do CPORT[i]=$(free_port); RPORT[i]=$(free_port); done
    routes="nats-route://127.0.0.1:${RPORT[0]},nats-route://127.0.0.1:${RPORT[1]},nats-route://127.0.0.1:${RPORT[2]}"
    for i in 0 1 2; do
      NATS_FIXED_PORT=${CPORT[i]} start_nats "$i" --server_name "n$i" --cluster_name imc \
        --cluster "nats://127.0.0.1:${RPORT[i]}" --routes "$routes"
    done
    # One of them logs the metadata leader's election (the others need not).
    has_leader() { cat "$WORK"/nats[012].out | grep -q 'JetStream cluster new metadata leader'; }
    wait_until 30 "a JetStream metadata leader" has_leader || fail "the servers elected no JetStream leader"
    servers="nats://127.0.0.1:${CPORT[0]},nats://127.0.0.1:${CPORT[1]},nats://127.0.0.1:${CPORT[2]}"
    sed -e 's|^replicas = 1|replicas = 3|' -e 's|^keyframe_interval_s = .*|keyframe_interval_s = 1.0|' \
      "$HERE/../../config/default.toml" >"$WORK/room.toml"
    start_tracksim "$SESSION" 40
    start_master 18 --config "$WORK/room.toml" --publish "$servers/r3"
    for i in "${ALL[@]}"; do start_replica "$i"; done
    start_follower a "nats://127.0.0.1:${CPORT[1]}/r3"
    fa=$FOLLOWER_PID
    start_follower b "nats://127.0.0.1:${CPORT[2]},nats://127.0.0.1:${CPORT[1]}/r3"
    fb=$FOLLOWER_PID
    wait_for_nth_line "$WORK/master.err" 'publish: keyframe at seq [1-9]' 3 30 "$MASTER_PID" ||
      fail "the master published no third keyframe"
    kill -KILL "${NATS_PID[0]}"
    wait "${NATS_PID[0]}" 2>/dev/null
    echo "nats-server 0 killed"
    finish_cluster "${ALL[@]}"
    check_identical "${ALL[@]}"
    finish_follower a "$fa"
    finish_follower b "$fb"
    summary=$(grep 'publish: stream IMC_r3' "$WORK/master.err")
    echo "$summary"
    [[ "$summary" == *"dropped 0 command(s), 0 keyframe(s);"*"0 left unpublished"* ]] || fail "the master lost commands: $summary"
    published=$(sed -E 's/.*: ([0-9]+) command\(s\).*/\1/' <<<"$summary")
    [ "$published" = "$(json_field "$WORK/master.out" commands_sent)" ] ||
      fail "published $published commands, sent $(json_field "$WORK/master.out" commands_sent)"
    ;;
  window)
    # A follower in the replica's window (under xvfb-run, tests/e2e/CMakeLists.txt): any
    # screen and eye of the configuration, here left:right; its last frame as a PNG.
    start_nats 0
    url=nats://127.0.0.1:${NATS_PORT[0]}/win
    start_tracksim "$SESSION" 40
    start_master 10 --publish "$url"
    "$BIN/imc-replica" --follow "$url" --screen left --eye right --screenshot "$WORK/follower.png" \
      --json --exit-after 120 >"$WORK/window.out" 2>"$WORK/window.err" &
    window=$!
    proc_track "$window"
    "$BIN/imc-viewer" --follow "$url" --width 640 --height 400 --screenshot "$WORK/viewer.png" \
      --json --exit-after 120 >"$WORK/viewer.out" 2>"$WORK/viewer.err" &
    viewer=$!
    proc_track "$viewer"
    finish_cluster
    finish_follower window "$window"
    finish_follower viewer "$viewer"
    [ -s "$WORK/follower.png" ] || fail "the follower's window wrote no screenshot"
    [ -s "$WORK/viewer.png" ] || fail "imc-viewer wrote no screenshot"
    echo "follower window: $(final_line "$WORK/window.out"), screenshot $(stat -c %s "$WORK/follower.png") bytes"
    echo "imc-viewer: $(final_line "$WORK/viewer.out"), screenshot $(stat -c %s "$WORK/viewer.png") bytes"
    ;;
  *)
    fail "unknown scenario $SCENARIO"
    ;;
esac
echo "PASS nats $SCENARIO"
