#!/usr/bin/env bash
# One end-to-end scenario over loopback (tests/e2e/CMakeLists.txt registers each):
#   run.sh SCENARIO BIN_DIR LOGCHECK
# nine | rejoin | corrupt | stuck | server_only | version | signal | dtrack | resume | resume_torn |
# dtrack_multicast | library | tracking. Bounded: every wait has a
# timeout, and each one waits on what the programs print (never a fixed sleep): the
# `listening on` lines for the ports, the replicas' `admitted as client C` and
# `snapshot restored at seq N` lines for "joined", the master's `client C: offline:` line,
# the exits and the `final` lines and JSON (docs/live_session.md).
set -u
SCENARIO=$1
BIN=$2
LOGCHECK=$3
HERE=$(cd "$(dirname "$0")" && pwd)
WORK=$(mktemp -d "${TMPDIR:-/tmp}/imc-e2e-$SCENARIO.XXXXXX")
export XDG_DATA_HOME="$WORK/data"  # the mesh library of this run only (README "The mesh library")
# shellcheck source=cluster.sh
source "$HERE/cluster.sh"
SESSION=$HERE/session.track
ALL=(0 1 2 3 4 5 6 7)
declare -a REPLICA_PID

json_at_least() {  # json_at_least FILE FIELD MIN
  local v
  v=$(json_field "$1" "$2")
  [ -n "$v" ] && [ "$v" -ge "$3" ] 2>/dev/null || fail "$1: $2=$v, expected >= $3"
}

case "$SCENARIO" in
  library)
    # The mesh library (README "The mesh library"). Session 1 saves (save.track) into a
    # directory that cannot be made: the log names the reason and no MESH_SAVED is sent.
    # Session 2 saves into a real one. Session 3, with eight replicas, starts with that
    # save in its load slots and in the gallery of every replica (the Scene hash).
    echo x >"$WORK/file"
    start_tracksim "$HERE/save.track" 40
    start_master 12 --mesh-dir "$WORK/file/meshes"
    finish_cluster
    kill "$TRACKSIM_PID" 2>/dev/null
    grep -q "save: not saved: $WORK/file/meshes: cannot create the directory: Not a directory" \
      "$WORK/master.err" || fail "the failed save's reason is not in the log"
    "$LOGCHECK" "$WORK/master.clog" >"$WORK/logcheck.out" 2>"$WORK/logcheck.err" || fail "command log check failed"
    commands=$(grep '^commands' "$WORK/logcheck.out")
    [[ "$commands" != *" MESH_SAVED="* ]] || fail "a failed save reached the gallery: $commands"
    [[ "$commands" == *" MESSAGE="* ]] || fail "no info screen message: $commands"
    check_session "$(find "$WORK/sessions" -mindepth 1 -maxdepth 1 -type d | sort | tail -1)"
    start_tracksim "$HERE/save.track" 40
    start_master 12 --mesh-dir "$WORK/meshes"
    finish_cluster
    kill "$TRACKSIM_PID" 2>/dev/null
    grep -qE "save: wrote $WORK/meshes/imc-[0-9]{8}-[0-9]{6}-landscape.ply" "$WORK/master.err" ||
      fail "the save was not written"
    saved=$(find "$WORK/meshes" -name 'imc-*.ply' | wc -l)
    [ "$saved" -eq 1 ] || fail "expected one saved mesh in $WORK/meshes, found $saved"
    start_tracksim "$HERE/still.track" 40
    start_master 8 --mesh-dir "$WORK/meshes"
    for i in "${ALL[@]}"; do start_replica "$i"; done
    finish_cluster "${ALL[@]}"
    grep -q "mesh library $WORK/meshes: 1 mesh(es) in the load slots" "$WORK/master.err" ||
      fail "session 3 did not offer the library's mesh"
    check_identical "${ALL[@]}"
    commands=$(grep '^commands' "$WORK/logcheck.out")
    [[ "$commands" == *" MESH_SAVED=1"* ]] || fail "session 3's gallery: $commands"
    check_session "$(find "$WORK/sessions" -mindepth 1 -maxdepth 1 -type d | sort | tail -1)"
    ;;
  nine)
    start_tracksim "$SESSION" 40
    # The UDP sync buffer goes to replica 0, on the UDP port numbered like tracksim's TCP one.
    MASTER_SYNC="--sync 127.0.0.1:$TRACK_PORT"
    start_master 18
    start_replica 0 --sync "127.0.0.1:$TRACK_PORT"
    for i in 1 2 3 4 5 6 7; do start_replica "$i"; done
    finish_cluster "${ALL[@]}"
    check_identical "${ALL[@]}"
    for i in "${ALL[@]}"; do
      [ "$(json_field "$WORK/replica$i.out" rejected)" = 0 ] || fail "replica $i rejected commands"
    done
    json_at_least "$WORK/replica0.out" sync_accepted 100  # 100 Hz for 16 s, minus start-up
    json_at_least "$WORK/master.out" sync_sent 100
    commands=$(grep '^commands' "$WORK/logcheck.out")
    for kind in CREATE ACTION SET_EDIT_MODE SET_COLOR SELECT SERVER_SHUTDOWN; do
      [[ "$commands" == *" $kind="* ]] || fail "the session made no $kind: $commands"
    done
    echo "$commands"
    check_session "$(find "$WORK/sessions" -mindepth 1 -maxdepth 1 -type d | sort | tail -1)"
    # The capture the master recorded replays to the very same log (imc-replay, when built).
    if [ -x "$BIN/imc-replay" ] && "$BIN/imc-replay" chain "$WORK/master.capture" >"$WORK/replay.out" 2>"$WORK/replay.err"; then
      replayed=$(grep '^final ' "$WORK/replay.out" || true)
      if [ -n "$replayed" ]; then
        [ "$replayed" = "$(final_line "$WORK/master.out")" ] || fail "capture replays to '$replayed'"
        echo "capture replays identically"
      fi
    fi
    ;;
  dtrack | dtrack_multicast)
    # ART DTrack input: imc-tracksim --dtrack sends the session as datagrams (2 % of them
    # duplicated, 2 % held back behind the next) to the master's UDP port, unicast or to a
    # multicast group on the loopback interface. The input starts once all eight joined;
    # the master is stopped (SIGTERM) once the script's end went out.
    host=127.0.0.1
    config=()
    if [ "$SCENARIO" = dtrack_multicast ]; then
      host=239.255.42.18
      cat "$HERE/../../config/default.toml" - >"$WORK/room.toml" <<'TOML'

[tracking.dtrack]
multicast_interface = "127.0.0.1"
TOML
      config=(--config "$WORK/room.toml")
    fi
    MASTER_INPUT="${config[*]} --dtrack $host:0"
    start_master 0 --wait-replicas 8
    wait_dtrack_port
    for i in "${ALL[@]}"; do start_replica "$i"; done
    wait_for_line "$WORK/master.err" '8 replica\(s\) admitted; starting the tracking' 60 "$MASTER_PID" ||
      fail "the master never started its DTrack input"
    start_tracksim_dtrack "$host" "$SESSION" 60 "${config[@]}" --dtrack-duplicate 20000 --dtrack-reorder 20000 --dtrack-seed 3
    wait_for_line "$WORK/tracksim.err" "the motion's end \([0-9.]+ s\) served" 60 "$TRACKSIM_PID" ||
      fail "imc-tracksim did not send the whole script"
    kill -TERM "$MASTER_PID"
    finish_cluster "${ALL[@]}"
    check_identical "${ALL[@]}"
    for i in "${ALL[@]}"; do
      [ "$(json_field "$WORK/replica$i.out" rejected)" = 0 ] || fail "replica $i rejected commands"
    done
    json_at_least "$WORK/master.out" dtrack_frames 800  # 16 s at 60 Hz, less the faults
    json_at_least "$WORK/master.out" dtrack_duplicates 1
    json_at_least "$WORK/master.out" dtrack_late 1
    [ "$(json_field "$WORK/master.out" input_frames)" = "$(json_field "$WORK/master.out" dtrack_frames)" ] ||
      fail "not every DTrack frame became an input frame"
    [ "$(json_field "$WORK/master.out" dtrack_malformed_lines)" = 0 ] || fail "the master found malformed lines"
    commands=$(grep '^commands' "$WORK/logcheck.out")
    for kind in CREATE ACTION SET_EDIT_MODE SET_COLOR SELECT SERVER_SHUTDOWN; do
      [[ "$commands" == *" $kind="* ]] || fail "the session made no $kind: $commands"
    done
    echo "$commands"
    # The capture recorded from DTrack input replays to the very same state, in-process
    # and through the programs (imc-replay, when built).
    if [ -x "$BIN/imc-replay" ]; then
      "$BIN/imc-replay" chain "$WORK/master.capture" >"$WORK/replay.out" 2>"$WORK/replay.err" ||
        fail "imc-replay chain of the DTrack capture failed"
      replayed=$(grep '^final ' "$WORK/replay.out")
      [ "$replayed" = "$(final_line "$WORK/master.out")" ] || fail "capture replays to '$replayed'"
      "$BIN/imc-replay" run "$WORK/master.capture" --processes --timeout 100 >"$WORK/processes.out" 2>"$WORK/processes.err" ||
        fail "imc-replay run --processes of the DTrack capture: $(tail -3 "$WORK/processes.out")"
      grep -q '^identical: yes (9/9 instances)' "$WORK/processes.out" || fail "--processes replay differs"
      echo "capture replays identically (in-process and --processes)"
    fi
    ;;
  rejoin)
    start_tracksim "$SESSION" 40
    start_master 18
    for i in "${ALL[@]}"; do start_replica "$i"; done
    # Once all eight run the session, replica 3 dies without a word; the master must see
    # it go offline, and the new replica 3 joins the running session through a snapshot.
    wait_joined "${ALL[@]}"
    first=${JOINED_SEQ[3]}
    kill -KILL "${REPLICA_PID[3]}"
    wait "${REPLICA_PID[3]}" 2>/dev/null
    wait_for_line "$WORK/master.err" "client ${CLIENT_ID[3]}: offline: " 20 "$MASTER_PID" ||
      fail "the master never saw the killed replica (client ${CLIENT_ID[3]}) go offline"
    start_replica 3
    wait_joined 3
    echo "replica 3 joined at seq $first, killed, rejoined at seq ${JOINED_SEQ[3]}"
    finish_cluster "${ALL[@]}"
    check_identical "${ALL[@]}"
    json_at_least "$WORK/replica3.out" resyncs 1
    # Mid-session: the new replica 3 applied commands after its snapshot, besides the
    # closing SERVER_SHUTDOWN.
    json_at_least "$WORK/replica3.out" applied 2
    ;;
  corrupt)
    start_tracksim "$SESSION" 40
    # The input starts once all eight joined (--wait-replicas), so each one is running at
    # its --corrupt-at seq however slowly a loaded machine starts them.
    start_master 18 --wait-replicas 8
    kinds=(vertex colour freelist radius far-vertex)
    seqs=(40 90 140 190 235)
    for i in 0 1 2 3 4; do start_replica "$i" --corrupt-at "${seqs[$i]}:${kinds[$i]}"; done
    for i in 5 6 7; do start_replica "$i"; done
    finish_cluster "${ALL[@]}"
    check_identical "${ALL[@]}"
    for i in 0 1 2 3 4; do
      [ "$(json_field "$WORK/replica$i.out" corrupted)" = true ] || fail "replica $i never corrupted ${kinds[$i]}"
      json_at_least "$WORK/replica$i.out" rejected 1
      json_at_least "$WORK/replica$i.out" resyncs 2
      # The very next command after the corruption is the one rejected.
      grep -qE "seq $((seqs[$i] + 1)) [A-Z_]+ rejected" "$WORK/replica$i.err" || fail "replica $i did not reject seq $((seqs[$i] + 1))"
    done
    [ "$(grep -c 'divergence at seq' "$WORK/master.err")" -ge 5 ] || fail "the master logged fewer than 5 divergences"
    ;;
  stuck)
    # Replica 5 stops reading for 10 s; the master drops it once bytes waited 4 s in its
    # queue. The 1 KB socket buffers (the kernel's minimum: ~4 KB held between the two
    # sockets, 4 KB buffers held ~12 KB) fill ~3 s into the stall with this session's
    # traffic, so the drop comes ~7 s in, not at the stall's end.
    start_tracksim "$SESSION" 40
    start_master 18 --stall-timeout-ms 4000 --send-buffer 1024
    for i in "${ALL[@]}"; do
      if [ "$i" = 5 ]; then start_replica 5 --stall-at 3 --stall-for 10 --receive-buffer 1024; else start_replica "$i"; fi
    done
    finish_cluster "${ALL[@]}"
    check_identical "${ALL[@]}"
    json_at_least "$WORK/master.out" dropped_stuck 1
    json_at_least "$WORK/replica5.out" connections 2
    for i in 0 1 2 3 4 6 7; do
      [ "$(json_field "$WORK/replica$i.out" connections)" = 1 ] || fail "replica $i lost its connection too"
    done
    ;;
  server_only)
    start_master 5
    start_replica 0
    start_replica 1 --send-server-only
    finish_cluster 0 1
    check_identical 0 1
    grep -q 'sent a server-only command' "$WORK/master.err" || fail "the master did not log the server-only command"
    json_at_least "$WORK/master.out" protocol_violations 1
    json_at_least "$WORK/replica1.out" connections 2
    [ "$(json_field "$WORK/replica0.out" connections)" = 1 ] || fail "the well-behaved replica was disconnected"
    ;;
  version)
    start_master 4
    start_replica 0
    start_replica 1 --protocol-version 99
    wait_pid "${REPLICA_PID[1]}" 20
    rc=$?
    [ "$rc" = 3 ] || fail "the replica of protocol version 99 exited with $rc, expected 3 (refused)"
    grep -q 'protocol version' "$WORK/replica1.err" || fail "the refused replica printed no reason"
    grep -q 'handshake refused' "$WORK/master.err" || fail "the master did not log the refusal"
    finish_cluster 0
    check_identical 0
    json_at_least "$WORK/master.out" rejected_handshakes 1
    ;;
  resume | resume_torn)
    # The master dies by SIGKILL at a seeded random moment of the session (2..8 s after
    # all eight joined: the hill's drag, the blob's pick and drag), and a new master
    # resumes the session folder (--resume) on the same port. The eight replicas
    # reconnect and carry on; all nine end identical, the session's write-ahead log
    # replays in-process to their final line, and the log up to the kill is a byte
    # prefix of the resumed one. resume_torn: the log's last chunk is torn before the
    # restart (a machine crash mid-write): the master cuts it with a message naming
    # the file and the offset, carries on from the last intact record, and warns about
    # the replicas its snapshots take back (docs/architecture.md "Durable sessions").
    start_tracksim "$SESSION" 90
    start_master 0
    for i in "${ALL[@]}"; do start_replica "$i"; done
    wait_joined "${ALL[@]}"
    seed=${IMC_E2E_SEED:-$RANDOM}
    delay=$(awk -v s="$seed" 'BEGIN { srand(s); printf "%.2f", 2 + 6 * rand() }')
    echo "seed $seed: SIGKILL of the master $delay s after the replicas joined"
    sleep "$delay" # the kill's moment is this test's input, not a wait for an event
    kill -KILL "$MASTER_PID"
    wait "$MASTER_PID" 2>/dev/null
    dir=$(find "$WORK/sessions" -mindepth 1 -maxdepth 1 -type d | sort | tail -1)
    [ -s "$dir/master.clog" ] || fail "no write-ahead log in $dir"
    if [ "$SCENARIO" = resume_torn ]; then
      size=$(stat -c %s "$dir/master.clog")
      truncate -s $((size - 3)) "$dir/master.clog"
    fi
    cp "$dir/master.clog" "$WORK/killed.clog"
    mv "$WORK/master.out" "$WORK/master-killed.out"
    mv "$WORK/master.err" "$WORK/master-killed.err"
    "$BIN/imc-master" --headless --tracking "127.0.0.1:$TRACK_PORT" --listen "127.0.0.1:$MASTER_PORT" --no-sync \
      --exit-after 6 --session-dir "$WORK/sessions" --resume --json >"$WORK/master.out" 2>"$WORK/master.err" &
    MASTER_PID=$!
    proc_track "$MASTER_PID"
    wait_master_port
    wait_for_line "$WORK/master.err" 'resume: .* rebuilt at seq [0-9]+' 30 "$MASTER_PID" || fail "the master did not resume"
    echo "${LINE#*imc-master: }"
    if [ "$SCENARIO" = resume_torn ]; then
      grep -q "resume: $dir/master.clog: command log chunk [0-9]* at offset [0-9]*: .*; cut at byte [0-9]* after seq [0-9]*, the last intact record" \
        "$WORK/master.err" || fail "no message about the cut tail"
      grep -m1 'cut at byte' "$WORK/master.err"
    fi
    finish_cluster "${ALL[@]}"
    CHECK_LOG="$dir/master.clog" check_identical "${ALL[@]}"
    check_session "$dir"
    if [ "$SCENARIO" = resume ]; then
      keep=$(stat -c %s "$WORK/killed.clog")
      cmp -n "$keep" "$WORK/killed.clog" "$dir/master.clog" || fail "the resumed log does not begin with the killed master's"
      echo "the resumed log begins with the killed master's $keep bytes"
    else
      grep -m1 'is ahead of the master' "$WORK/master.err" || echo "(no replica was past the cut)"
    fi
    for i in "${ALL[@]}"; do
      [ "$(json_field "$WORK/replica$i.out" rejected)" = 0 ] || fail "replica $i rejected commands"
    done
    ;;
  tracking)
    # The tracking server gone and back (issue 16). While it is gone the master holds the
    # last pose and makes no edit: the "Tracking lost" info screen message (after 1 s
    # without input) and the "Tracking is back" one (at the first frame again) are
    # consecutive commands. It reconnects by itself.
    start_tracksim "$SESSION" 40
    start_master 12
    start_replica 0
    start_replica 1
    wait_joined 0 1
    wait_for_line "$WORK/tracksim.err" 'tracking: session 1 from' 20 "$TRACKSIM_PID" || fail "the master did not connect to the tracking server"
    kill "$TRACKSIM_PID"
    wait_pid "$TRACKSIM_PID" 10 imc-tracksim
    wait_for_line "$WORK/master.err" 'tracking lost: .*at seq [0-9]+' 10 "$MASTER_PID" || fail "the master did not say tracking is lost"
    lost_seq=$(sed -nE 's/.*at seq ([0-9]+)\).*/\1/p' <<<"$LINE")
    "$BIN/imc-tracksim" --port "$TRACK_PORT" --bind 127.0.0.1 --script "$SESSION" --exit-after 30 --from-first-request \
      >"$WORK/tracksim2.out" 2>"$WORK/tracksim2.err" &
    TRACKSIM_PID=$!
    proc_track "$TRACKSIM_PID"
    wait_for_line "$WORK/master.err" 'tracking back after .*at seq [0-9]+' 15 "$MASTER_PID" || fail "tracking did not come back"
    back_seq=$(sed -nE 's/.*at seq ([0-9]+)\).*/\1/p' <<<"$LINE")
    [ "$back_seq" = $((lost_seq + 1)) ] || fail "commands were made while tracking was lost: seq $lost_seq .. $back_seq"
    finish_cluster 0 1
    kill "$TRACKSIM_PID" 2>/dev/null
    check_identical 0 1
    [ -x "$BIN/imc-replay" ] || fail "imc-replay is not built"
    "$BIN/imc-replay" chain "$WORK/master.clog" >"$WORK/chain.out" || fail "imc-replay chain failed"
    for s in "$lost_seq" "$back_seq"; do
      grep -qE "^seq $s MESSAGE " "$WORK/chain.out" || fail "seq $s is not the info screen message: $(grep -E "^seq $s " "$WORK/chain.out")"
    done
    [ "$(grep -cE '^seq [0-9]+ ' "$WORK/chain.out")" -gt "$back_seq" ] || fail "no command after tracking came back"
    json_at_least "$WORK/master.out" tracking_connections 2
    ;;
  signal)
    # No --exit-after: SIGTERM ends the master, which still sends SERVER_SHUTDOWN last.
    start_master 0
    start_replica 0
    start_replica 1
    wait_joined 0 1
    kill -TERM "$MASTER_PID"
    finish_cluster 0 1
    check_identical 0 1
    [ "$(json_field "$WORK/master.out" stop_reason)" = '"SIGTERM"' ] || fail "master stop_reason is not SIGTERM"
    for i in 0 1; do
      [ "$(json_field "$WORK/replica$i.out" stop_reason)" = '"SERVER_SHUTDOWN"' ] || fail "replica $i did not stop at SERVER_SHUTDOWN"
    done
    ;;
  *)
    echo "unknown scenario $SCENARIO" >&2
    exit 2
    ;;
esac
echo "PASS e2e $SCENARIO"
rm -rf "$WORK"
