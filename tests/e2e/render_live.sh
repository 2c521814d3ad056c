#!/usr/bin/env bash
# The live programs with their windows, under Xvfb (tests/e2e/CMakeLists.txt runs this
# through xvfb-run with Mesa's llvmpipe):
#   render_live.sh SCENARIO BIN_DIR LOGCHECK IMAGECHECK
# replica: a headless master, one windowed replica (floor:left) and one headless
#          replica; the window's final screenshot shows the mesh where a windowed replica
#          that never got a command (same sync poses, empty room) shows none, and the
#          windowed replica ends with the same final line as the others and the log.
# master:  a windowed master with the GUI and one headless replica; its final frame with
#          the GUI differs from the same frame without it where the menu is, and
#          nowhere else much; final lines identical.
# save:    the save tool in the windowed master writes the PLY and its thumbnail.
# gallery: a headless master saves (save.track); the windowed front:left replica
#          renders the thumbnail of its own mesh as MESH_SAVED applies and shows it in
#          the gallery's first frame on the front wall, where the empty room (same
#          poses, no commands) shows bare wall; final lines identical.
# joystick: a test joystick is adopted by a button press and drives the session; the
#          capture replays to the same final line, with and without the prompt.
# gui:     the prompt, GUI buttons, chat and the debug-mesh key in a --record session;
#          chain, verify and run --processes of its capture give the master's final line.
# Screenshots stay in $WORK (printed at the end) for a human to look at.
set -u
SCENARIO=$1
BIN=$2
LOGCHECK=$3
IMAGECHECK=$4
HERE=$(cd "$(dirname "$0")" && pwd)
WORK=$(mktemp -d "${TMPDIR:-/tmp}/imc-e2e-render-$SCENARIO.XXXXXX")
export XDG_DATA_HOME="$WORK/data"  # the mesh library of this run only (README "The mesh library")
# shellcheck source=cluster.sh
source "$HERE/cluster.sh"
declare -a REPLICA_PID
SCRIPT=$HERE/render.track

start_window_replica() {  # start_window_replica NAME SCREEN:EYE MASTER_ADDRESS [options...]
  local name=$1 view=$2 address=$3
  shift 3
  "$BIN/imc-replica" --master "$address" --screen "${view%%:*}" --eye "${view##*:}" --window-scale 0.25 \
    --screenshot "$WORK/$name.png" --json "$@" >"$WORK/$name.out" 2>"$WORK/$name.err" &
  proc_track "$!"
  eval "${name}_PID=$!"
}

# udp_drained PORT: the UDP socket bound to PORT exists and has nothing in its receive
# queue (ss's Recv-Q): its program has read every datagram sent to it.
udp_drained() {
  ss -H -u -a -n "sport = :$1" 2>/dev/null | awk '{ seen = 1 } $2 != 0 { queued = 1 } END { exit !(seen && !queued) }'
}

# stop_empty_room: SIGTERM to the empty-room replica once the master has ended and the
# replica has read the master's last sync datagrams (its receive queue on SYNC_B is
# empty), so its final frame, the screenshot, has the master's final poses as the
# windowed replica's has. (The datagrams read before the signal are applied first:
# one thread, handlers in order.)
stop_empty_room() {
  wait_until 20 "the empty-room replica to read the master's last sync datagrams (UDP port $SYNC_B)" \
    udp_drained "$SYNC_B" || fail "the empty-room replica did not read its sync datagrams"
  kill -TERM "$empty_PID"
  wait_pid "$empty_PID" 20 "the empty-room replica" || fail "the empty-room replica exited with $? after SIGTERM"
}

case "$SCENARIO" in
  replica)
    start_tracksim "$SCRIPT" 40
    SYNC_A=$TRACK_PORT
    SYNC_B=$((TRACK_PORT + 1))
    MASTER_SYNC="--sync 127.0.0.1:$SYNC_A --sync 127.0.0.1:$SYNC_B"
    start_master 10
    start_window_replica window "floor:left" "127.0.0.1:$MASTER_PORT" --sync "127.0.0.1:$SYNC_A" --exit-after 60
    # The empty room: the same poses by the sync buffer, but its master address has no
    # master, so it never gets a command. SIGTERM stops it after the master has ended
    # (stop_empty_room: its last frame, with the master's final poses, is its screenshot).
    start_window_replica empty "floor:left" "127.0.0.1:9" --sync "127.0.0.1:$SYNC_B" --exit-after 60
    start_replica 1
    finish_cluster 1
    wait_pid "$window_PID" 20 "the windowed replica" || fail "the windowed replica exited with $?"
    stop_empty_room
    [ "$(json_field "$WORK/empty.out" stop_reason)" = '"SIGTERM"' ] || fail "the empty-room replica did not stop by SIGTERM"
    [ -s "$WORK/empty.png" ] || fail "no screenshot after SIGTERM"
    cp "$WORK/window.out" "$WORK/replica0.out"
    check_identical 0 1
    grep -q ' ACTION=' "$WORK/logcheck.out" || fail "the session raised no hill: $(cat "$WORK/logcheck.out")"
    json_field "$WORK/window.out" sync_accepted | grep -qE '^[1-9][0-9]+' || fail "the window got no sync poses"
    [ "$(json_field "$WORK/empty.out" seq)" = 0 ] || fail "the empty-room replica applied commands"
    # The floor view: the landscape (with its hill and the cursor disk) covers the floor
    # tiles the empty room shows.
    "$IMAGECHECK" differ "$WORK/window.png" "$WORK/empty.png" 0.0 1.0 0.30 || fail "no mesh in the window"
    grep -h 'frames, mean' "$WORK/window.err" "$WORK/empty.err"
    ;;
  gallery)
    start_tracksim "$HERE/save.track" 40
    SYNC_A=$TRACK_PORT
    SYNC_B=$((TRACK_PORT + 1))
    MASTER_SYNC="--sync 127.0.0.1:$SYNC_A --sync 127.0.0.1:$SYNC_B"
    start_master 10
    start_window_replica window "front:left" "127.0.0.1:$MASTER_PORT" --sync "127.0.0.1:$SYNC_A" --exit-after 60
    start_window_replica empty "front:left" "127.0.0.1:9" --sync "127.0.0.1:$SYNC_B" --exit-after 60
    start_replica 1
    finish_cluster 1
    wait_pid "$window_PID" 20 "the windowed replica" || fail "the windowed replica exited with $?"
    stop_empty_room
    cp "$WORK/window.out" "$WORK/replica0.out"
    check_identical 0 1
    grep -q ' MESH_SAVED=1' "$WORK/logcheck.out" || fail "the session saved nothing: $(cat "$WORK/logcheck.out")"
    grep -q "gallery thumbnail of 'landscape 1'" "$WORK/window.err" || fail "the replica rendered no thumbnail"
    # Gallery slot 0 on the 3.3 x 2.475 m front wall: x -1.04..-0.72 m, y 1.12..1.44 m.
    # The picture is the (grass-green, thesis Fig 4.7) landscape on its dark board; where
    # the landscape fills it, it is close to the grass behind the empty wall, so about
    # 79 % of the slot's pixels differ (was over 80 % with the white landscape).
    "$IMAGECHECK" differ "$WORK/window.png" "$WORK/empty.png" 0.42 0.54 0.65 0.19 0.28 ||
      fail "no gallery picture in the replica's window"
    ;;
  master)
    start_tracksim "$SCRIPT" 40
    # The session ends (SIGTERM) once both happened: the keys' second screenshot (window
    # frame 4; a loaded machine draws few frames) and the script's end (the hill raised);
    # --exit-after only bounds it.
    "$BIN/imc-master" --tracking "127.0.0.1:$TRACK_PORT" --listen 127.0.0.1:0 --no-sync --exit-after 90 \
      --window 800x600 --screenshot "$WORK/master_gui.png" --scene-screenshot "$WORK/master_scene.png" \
      --screenshot-dir "$WORK" --test-keys "1:c,2:p,3:c,4:p" --command-log "$WORK/master.clog" --json >"$WORK/master.out" 2>"$WORK/master.err" &
    MASTER_PID=$!
    proc_track "$MASTER_PID"
    wait_master_port
    start_replica 1
    wait_for_line "$WORK/master.err" 'imc-master: screenshot .*imc-master-screenshot-2\.png' 80 "$MASTER_PID" ||
      fail "no screenshot 2 from the p key"
    wait_for_line "$WORK/tracksim.err" "the motion's end .* served" 80 "$TRACKSIM_PID" || fail "the script did not end"
    kill -TERM "$MASTER_PID"
    finish_cluster 1
    check_identical 1
    grep -q ' ACTION=' "$WORK/logcheck.out" || fail "the session raised no hill: $(cat "$WORK/logcheck.out")"
    # The main menu is a window at the top left; the info bar runs along the bottom.
    "$IMAGECHECK" differ "$WORK/master_gui.png" "$WORK/master_scene.png" 0.0 0.35 0.04 || fail "no menu drawn"
    "$IMAGECHECK" same "$WORK/master_gui.png" "$WORK/master_scene.png" 0.40 0.65 0.35 || fail "the GUI covers the view"
    # The keys (window frames 1-4): c (camera view), p (screenshot without the GUI), c
    # (back to the user's view), p. The camera view differs from the user's; the user's
    # view screenshot has no menu where the final frame with the GUI has it.
    for n in 1 2; do [ -s "$WORK/imc-master-screenshot-$n.png" ] || fail "no screenshot $n from the p key"; done
    "$IMAGECHECK" differ "$WORK/imc-master-screenshot-1.png" "$WORK/imc-master-screenshot-2.png" 0.0 1.0 0.30 ||
      fail "the c key did not switch to the camera view"
    "$IMAGECHECK" differ "$WORK/master_gui.png" "$WORK/imc-master-screenshot-2.png" 0.0 0.35 0.04 ||
      fail "the p key's screenshot has the GUI"
    grep -h 'window: ' "$WORK/master.err"
    ;;
  save)
    # The save tool in the windowed master: the PLY and its thumbnail (rendered offscreen
    # next to it) are written; a click and a chime were asked of the audio.
    # The session ends (SIGTERM) once the master logged the save: the PLY, its thumbnail
    # and the chime come in that same step; --exit-after only bounds it.
    start_tracksim "$HERE/save.track" 40
    mkdir -p "$WORK/saves"
    "$BIN/imc-master" --tracking "127.0.0.1:$TRACK_PORT" --listen 127.0.0.1:0 --no-sync --exit-after 90 \
      --window 640x480 --mesh-dir "$WORK/saves" --command-log "$WORK/master.clog" --json \
      --test-gui "3:save_reduced" >"$WORK/master.out" 2>"$WORK/master.err" &
    MASTER_PID=$!
    proc_track "$MASTER_PID"
    wait_master_port
    # The GUI's Save at 25 % of the start landscape (frame 3), then the save tool.
    wait_for_line "$WORK/master.err" 'save: wrote .*-landscape-25pct\.ply' 80 "$MASTER_PID" ||
      fail "no reduced save: $(grep 'save' "$WORK/master.err" | head -3)"
    wait_for_line "$WORK/master.err" 'save: wrote .*-landscape\.ply' 80 "$MASTER_PID" || fail "the master saved nothing"
    kill -TERM "$MASTER_PID"
    wait_pid "$MASTER_PID" 60 imc-master || fail "imc-master exited with $?"
    ply=$(ls "$WORK"/saves/imc-*-landscape.ply 2>/dev/null | head -1)
    [ -n "$ply" ] || fail "no landscape PLY saved: $(ls "$WORK/saves")"
    small=$(ls "$WORK"/saves/imc-*-landscape-25pct.ply | head -1)
    faces=$(grep -a -m1 '^element face' "$ply" | cut -d' ' -f3)
    small_faces=$(grep -a -m1 '^element face' "$small" | cut -d' ' -f3)
    # About a quarter of the start landscape's faces (the later save has the drags too).
    [ "$small_faces" -gt 0 ] && [ $((small_faces * 3)) -le "$faces" ] ||
      fail "the reduced save has $small_faces faces, the save $faces"
    echo "reduced save: $small_faces of $faces faces"
    [ -s "${ply%.ply}.png" ] || fail "no thumbnail next to $ply"
    "$IMAGECHECK" varied "${ply%.ply}.png" 0.05 || fail "the thumbnail is blank"
    grep -qE ' [1-9][0-9]* clicks, [1-9][0-9]* chimes' "$WORK/master.err" || fail "no click or chime asked for"
    cp "${ply%.ply}.png" "$WORK/thumbnail.png"
    grep -h 'window: ' "$WORK/master.err"
    ;;
  joystick)
    # A (test) joystick. First with the info screen's prompt: the master waits for a
    # button, adopts the joystick, and its buttons raise the hill (the tracksim sends no
    # buttons at all). Then without the prompt (--no-joystick-prompt). Either way the
    # buttons became the joystick markers of the recorded tracking lines (and the prompt
    # is in the capture's INFO), so each capture replays to its master's final line.
    for run in prompt direct; do
      start_tracksim "$HERE/still.track" 40
      extra=()
      [ "$run" = direct ] && extra=(--no-joystick-prompt)
      # Ended by F10 after the joystick's last state (frame 40): a loaded machine draws
      # fewer frames in the same time, never fewer of these.
      "$BIN/imc-master" --tracking "127.0.0.1:$TRACK_PORT" --listen 127.0.0.1:0 --no-sync --exit-after 90 \
        --window 480x360 --test-joystick "$HERE/joystick.states" --test-keys 41:F10 --record "$WORK/$run.capture" "${extra[@]}" \
        --command-log "$WORK/$run.clog" --json >"$WORK/$run.out" 2>"$WORK/$run.err" &
      MASTER_PID=$!
      proc_track "$MASTER_PID"
      wait_for_line "$WORK/$run.out" 'listening on .*:[0-9]+$' 30 "$MASTER_PID" || fail "imc-master ($run) did not start"
      wait_pid "$MASTER_PID" 60 "imc-master ($run)" || fail "imc-master ($run) exited with $?"
      kill -TERM "$TRACKSIM_PID" 2>/dev/null
      wait_pid "$TRACKSIM_PID" 20 imc-tracksim >/dev/null
      grep -q "joystick 0 'test joystick' adopted" "$WORK/$run.err" || fail "$run: the joystick was not adopted"
      "$LOGCHECK" "$WORK/$run.clog" >"$WORK/$run.logcheck" 2>"$WORK/$run.logcheck.err" || fail "$run: log check failed"
      [ "$(final_line "$WORK/$run.logcheck")" = "$(final_line "$WORK/$run.out")" ] || fail "$run: the log does not replay"
      grep -q ' ACTION=' "$WORK/$run.logcheck" || fail "$run: the joystick raised no hill: $(cat "$WORK/$run.logcheck")"
      echo "$run: adopted; $(grep '^commands' "$WORK/$run.logcheck")"
    done
    grep -q ' FIXED=2' "$WORK/prompt.logcheck" || fail "no fixed 'press a button' message and its release"
    if grep -q ' FIXED=' "$WORK/direct.logcheck"; then fail "--no-joystick-prompt still waited"; fi
    [ -x "$BIN/imc-replay" ] || fail "imc-replay is not built"
    for run in prompt direct; do
      "$BIN/imc-replay" chain "$WORK/$run.capture" >"$WORK/$run.replay" 2>"$WORK/$run.replay.err" ||
        fail "$run: imc-replay chain failed"
      [ "$(final_line "$WORK/$run.replay")" = "$(final_line "$WORK/$run.out")" ] ||
        fail "$run: the capture replays to '$(final_line "$WORK/$run.replay")', the master ended '$(final_line "$WORK/$run.out")'"
      echo "$run: the joystick session's capture replays identically: $(final_line "$WORK/$run.replay")"
    done
    ;;
  gui)
    # Operator input from outside the tracking stream, recorded: a test joystick under the
    # info screen's prompt (the master waits for its button), GUI buttons and chat
    # (--test-gui: blob from the modeller menu, chat, pipes, landscape, Undo, Redo), the
    # debug-mesh key (d, through ImGui's hotkey path), Ctrl+Z, and a room whose [undo]
    # bounds are not the defaults (imc-master sends them as SET_UNDO_LIMITS, an operator
    # command). The --record capture holds them as operator
    # events at their place between the tracking events, so `imc-replay chain` and
    # `verify` of it end at the master's final line, and so does `run --processes`
    # (imc-master --lockstep --operator-events).
    start_tracksim "$HERE/still.track" 40
    sed 's/^max_edits = 256$/max_edits = 300/' "$HERE/../../config/default.toml" >"$WORK/undo.toml"
    grep -q '^max_edits = 300$' "$WORK/undo.toml" || fail "no [undo] max_edits in the bundled config"
    # Frame-numbered, and ended by F10 (quit) after the last one: a loaded machine draws
    # fewer frames in the same time, never fewer of these. The joystick's adopting press
    # is at frames 8..10 (joystick.states).
    "$BIN/imc-master" --config "$WORK/undo.toml" --tracking "127.0.0.1:$TRACK_PORT" --listen 127.0.0.1:0 --no-sync --exit-after 90 \
      --window 480x360 --test-joystick "$HERE/joystick.states" --record "$WORK/gui.capture" --screenshot "$WORK/gui.png" \
      --test-gui "2:chat=before the button,4:blob,5:chat=a sphere from the menu,13:pipes,15:landscape,17:undo,18:redo" \
      --test-keys "6:d,7:d,14:d,19:ctrl+z,22:F10" --command-log "$WORK/master.clog" --json >"$WORK/master.out" 2>"$WORK/master.err" &
    MASTER_PID=$!
    proc_track "$MASTER_PID"
    wait_master_port
    wait_pid "$MASTER_PID" 60 imc-master || fail "imc-master exited with $?"
    kill -TERM "$TRACKSIM_PID" 2>/dev/null
    wait_pid "$TRACKSIM_PID" 20 imc-tracksim >/dev/null
    grep -q "joystick 0 'test joystick' adopted" "$WORK/master.err" || fail "the joystick was not adopted"
    [ "$(json_field "$WORK/master.out" stop_reason)" = '"quit"' ] || fail "the master did not stop by F10"
    "$LOGCHECK" "$WORK/master.clog" >"$WORK/logcheck.out" 2>"$WORK/logcheck.err" || fail "log check failed"
    master_final=$(final_line "$WORK/master.out")
    [ "$(final_line "$WORK/logcheck.out")" = "$master_final" ] || fail "the log does not replay"
    cat "$WORK/logcheck.out"
    # The session used all of it: the prompt (fixed message and its release), the
    # modeller switches (CREATE: the start landscape + blob + pipes + landscape), three
    # debug toggles, the chat messages.
    grep -q ' FIXED=2' "$WORK/logcheck.out" || fail "no fixed 'press a button' message and its release"
    grep -qE ' TOGGLE_DEBUG_MESH=3( |$)' "$WORK/logcheck.out" || fail "not three debug-mesh toggles"
    grep -qE ' CREATE=4( |$)' "$WORK/logcheck.out" || fail "not four modeller creations"
    grep -qE ' UNDO=2( |$)' "$WORK/logcheck.out" || fail "not two undos (the menu's and Ctrl+Z)"
    grep -qE ' REDO=1( |$)' "$WORK/logcheck.out" || fail "not one redo"
    grep -qE ' SET_UNDO_LIMITS=1( |$)' "$WORK/logcheck.out" || fail "the [undo] bounds were not sent"
    [ -x "$BIN/imc-replay" ] || fail "imc-replay is not built"
    "$BIN/imc-replay" info "$WORK/gui.capture" || fail "imc-replay info failed"
    "$BIN/imc-replay" chain "$WORK/gui.capture" >"$WORK/replay.out" 2>"$WORK/replay.err" || fail "imc-replay chain failed"
    [ "$(final_line "$WORK/replay.out")" = "$master_final" ] ||
      fail "the capture replays to '$(final_line "$WORK/replay.out")', the master ended '$master_final'"
    echo "$master_final" >"$WORK/gui.hash"
    "$BIN/imc-replay" verify "$WORK/gui.capture" --hash "$WORK/gui.hash" || fail "imc-replay verify failed"
    "$BIN/imc-replay" run "$WORK/gui.capture" --processes --timeout 60 >"$WORK/processes.out" 2>&1 ||
      fail "imc-replay run --processes failed: $(tail -5 "$WORK/processes.out")"
    grep -E '^identical: yes \(9/9 instances\)' "$WORK/processes.out" || fail "run --processes: not 9/9 identical"
    grep -q "$(echo "$master_final" | sed 's/^final //')" "$WORK/processes.out" ||
      fail "run --processes did not end at the master's final hash: $(cat "$WORK/processes.out")"
    echo "the GUI session's capture replays identically: $master_final"
    ;;
  *)
    echo "render_live.sh: unknown scenario '$SCENARIO'" >&2
    exit 2
    ;;
esac
echo "screenshots: $(ls "$WORK"/*.png | tr '\n' ' ')"
