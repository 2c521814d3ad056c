# imc_replay_tests: every tests/replay/*_test.cpp in one doctest binary, plus the
# program-level checks CI runs: verify of every bundled capture, fuzzing, the matrix.
file(GLOB replay_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(replay_tests AND TARGET imc_replay)
  imc_test(imc_replay_tests SOURCES ${replay_tests} DEPS imc_replay imc_master)
endif()

if(NOT TARGET imc-replay)
  return()
endif()

# Every capture replays to the hashes stored beside it.
file(GLOB bundled_captures ${PROJECT_SOURCE_DIR}/captures/*.capture)
foreach(capture ${bundled_captures})
  get_filename_component(name ${capture} NAME_WE)
  add_test(NAME replay_verify_${name} COMMAND imc-replay verify ${capture})
  set_tests_properties(replay_verify_${name} PROPERTIES LABELS replay TIMEOUT 300)
endforeach()

# The determinism matrix: four builds of the core (one under wine), every capture's
# chain compared. Its build dirs live under this build and are reused incrementally;
# the first run builds four times and starts wine, hence the generous timeout.
find_program(IMC_BASH bash)
if(IMC_BASH AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME replay_matrix
           COMMAND ${IMC_BASH} ${PROJECT_SOURCE_DIR}/scripts/matrix --build-prefix ${CMAKE_BINARY_DIR}/matrix/build)
  set_tests_properties(replay_matrix PROPERTIES LABELS "matrix" TIMEOUT 2700 RUN_SERIAL TRUE)
endif()

# With the engine: the nine-instance proof on a capture and the fuzzing budget of CI
# (>= 200 jitter seeds, >= 200 injections, on the shortest capture; IMC_FUZZ_SEEDS
# raises the seed count for nightly runs).
set(replay_ci_capture ${PROJECT_SOURCE_DIR}/captures/pipe_sketch.capture)
add_test(NAME replay_run_nine COMMAND imc-replay run ${replay_ci_capture} --replicas 8 --jitter-seed 1)
set_tests_properties(replay_run_nine PROPERTIES LABELS replay TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "identical: yes \\(9/9 instances\\)")
add_test(NAME replay_fuzz COMMAND imc-replay fuzz --capture ${replay_ci_capture} --seeds 200 --inject 0.0003 --min-injections 200 --json)
set_tests_properties(replay_fuzz PROPERTIES LABELS replay TIMEOUT 1200
                     PASS_REGULAR_EXPRESSION "\"misses\":0,\"false_alarms\":0,\"failed_seeds\":0")
# The session recorded from DTrack input (captures/dtrack_pipes) replays like the others:
# the nine-instance proof and a short fuzz run (its verify is above, its matrix run in
# scripts/matrix, its --processes run below).
set(replay_dtrack_capture ${PROJECT_SOURCE_DIR}/captures/dtrack_pipes.capture)
add_test(NAME replay_run_nine_dtrack COMMAND imc-replay run ${replay_dtrack_capture} --replicas 8 --jitter-seed 2)
set_tests_properties(replay_run_nine_dtrack PROPERTIES LABELS replay TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "identical: yes \\(9/9 instances\\)")
add_test(NAME replay_fuzz_dtrack COMMAND imc-replay fuzz --capture ${replay_dtrack_capture} --seeds 20 --inject 0.0003 --json)
set_tests_properties(replay_fuzz_dtrack PROPERTIES LABELS replay TIMEOUT 600
                     PASS_REGULAR_EXPRESSION "\"misses\":0,\"false_alarms\":0,\"failed_seeds\":0")

# Undo and redo (docs/architecture.md §5): the undo session 9/9 identical, fuzzed (its
# injections include undo-history corruption), and every UNDO / REDO of its chain
# restoring the document hash of the edit's start / end (scripts/check_undo_chain).
set(replay_undo_capture ${PROJECT_SOURCE_DIR}/captures/undo_session.capture)
add_test(NAME replay_run_nine_undo COMMAND imc-replay run ${replay_undo_capture} --replicas 8 --jitter-seed 3)
set_tests_properties(replay_run_nine_undo PROPERTIES LABELS replay TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "identical: yes \\(9/9 instances\\)")
add_test(NAME replay_fuzz_undo COMMAND imc-replay fuzz --capture ${replay_undo_capture} --seeds 20 --inject 0.0003 --min-injections 20 --json)
set_tests_properties(replay_fuzz_undo PROPERTIES LABELS replay TIMEOUT 600
                     PASS_REGULAR_EXPRESSION "\"misses\":0,\"false_alarms\":0,\"failed_seeds\":0")
# Look-and-point (docs/controls.md): the version-4 capture recorded with the bundled
# [input] and [tools] settings, 9/9 identical under jitter, fuzzed.
set(replay_point_capture ${PROJECT_SOURCE_DIR}/captures/point_select.capture)
add_test(NAME replay_run_nine_point COMMAND imc-replay run ${replay_point_capture} --replicas 8 --jitter-seed 4)
set_tests_properties(replay_run_nine_point PROPERTIES LABELS replay TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "identical: yes \\(9/9 instances\\)")
add_test(NAME replay_fuzz_point COMMAND imc-replay fuzz --capture ${replay_point_capture} --seeds 20 --inject 0.0003 --json)
set_tests_properties(replay_fuzz_point PROPERTIES LABELS replay TIMEOUT 600
                     PASS_REGULAR_EXPRESSION "\"misses\":0,\"false_alarms\":0,\"failed_seeds\":0")
# Scene mode (docs/architecture.md §5 "Scene objects"): the version-5 scene session (five
# objects built, moved, turned, re-edited, duplicated and deleted), 9/9 identical under
# jitter, fuzzed.
set(replay_scene_capture ${PROJECT_SOURCE_DIR}/captures/scene_session.capture)
add_test(NAME replay_run_nine_scene COMMAND imc-replay run ${replay_scene_capture} --replicas 8 --jitter-seed 5)
set_tests_properties(replay_run_nine_scene PROPERTIES LABELS replay TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "identical: yes \\(9/9 instances\\)")
add_test(NAME replay_fuzz_scene COMMAND imc-replay fuzz --capture ${replay_scene_capture} --seeds 20 --inject 0.0003 --min-injections 20 --json)
set_tests_properties(replay_fuzz_scene PROPERTIES LABELS replay TIMEOUT 600
                     PASS_REGULAR_EXPRESSION "\"misses\":0,\"false_alarms\":0,\"failed_seeds\":0")
# Help images (issue 15 item 6): the version-6 capture whose tools send INFO TEXTURE, 9/9
# identical under jitter.
set(replay_help_capture ${PROJECT_SOURCE_DIR}/captures/help_images.capture)
add_test(NAME replay_run_nine_help COMMAND imc-replay run ${replay_help_capture} --replicas 8 --jitter-seed 6)
set_tests_properties(replay_run_nine_help PROPERTIES LABELS replay TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "identical: yes \\(9/9 instances\\)")
add_test(NAME replay_scene_objects COMMAND imc-replay scene ${replay_scene_capture} --json)
set_tests_properties(replay_scene_objects PROPERTIES LABELS replay TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "\"id\":0,\"active\":false,\"kind\":\"landscape\".*\"id\":1,\"active\":false,\"kind\":\"blob\",\"shape\":1.*\"id\":2,\"active\":false,\"kind\":\"blob\",\"shape\":2.*\"id\":3,\"active\":false,\"kind\":\"pipes\".*\"id\":5,\"active\":true,\"kind\":\"blob\",\"shape\":6")
# Pipe editing (docs/controls.md §9): the version-6 capture that draws three pipes and
# uses every pipe tool, undo and redo, 9/9 identical under jitter, fuzzed.
set(replay_pipe_edit_capture ${PROJECT_SOURCE_DIR}/captures/pipe_edit.capture)
add_test(NAME replay_run_nine_pipe_edit COMMAND imc-replay run ${replay_pipe_edit_capture} --replicas 8 --jitter-seed 6)
set_tests_properties(replay_run_nine_pipe_edit PROPERTIES LABELS replay TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "identical: yes \\(9/9 instances\\)")
add_test(NAME replay_fuzz_pipe_edit COMMAND imc-replay fuzz --capture ${replay_pipe_edit_capture} --seeds 20 --inject 0.0003 --min-injections 20 --json)
set_tests_properties(replay_fuzz_pipe_edit PROPERTIES LABELS replay TIMEOUT 600
                     PASS_REGULAR_EXPRESSION "\"misses\":0,\"false_alarms\":0,\"failed_seeds\":0")
find_program(IMC_PYTHON3 python3)
if(IMC_PYTHON3 AND IMC_BASH)
  add_test(NAME replay_undo_chain
           COMMAND ${IMC_BASH} -c "set -o pipefail; \"$1\" chain --json \"$2\" | \"$3\" \"$4\" --min-undos 11 --min-redos 4"
                   check $<TARGET_FILE:imc-replay> ${replay_undo_capture} ${IMC_PYTHON3}
                   ${PROJECT_SOURCE_DIR}/scripts/check_undo_chain)
  set_tests_properties(replay_undo_chain PROPERTIES LABELS replay TIMEOUT 300
                       PASS_REGULAR_EXPRESSION "11 undos and 4 redos restored the document bit for bit")
endif()

# run --processes: the nine-instance proof through real imc-tracksim, imc-master and eight
# imc-replica processes over loopback, on the whole CI capture (about 1 s: the master
# runs in lockstep with the tracking server), and on mixed_session, which saves and
# then loads (the live master must name the save as the replay does). Then two failures
# it must report (non-zero exit) without leaving a program running: a wrong expected
# hash, a replica that the master refuses (it exits early with status 3), a timeout.
if(TARGET imc-master AND TARGET imc-replica AND TARGET imc-tracksim AND NOT WIN32 AND IMC_BASH)
  set(processes_check ${IMC_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/processes_check.sh)
  set(processes_run $<TARGET_FILE:imc-replay> run ${replay_ci_capture} --processes --timeout 200)
  add_test(NAME e2e_replay_processes
           COMMAND ${processes_check} 0 "^identical: yes \\(9/9 instances\\)" ${processes_run})
  add_test(NAME e2e_replay_processes_save_load
           COMMAND ${processes_check} 0 "^identical: yes \\(9/9 instances\\)"
                   $<TARGET_FILE:imc-replay> run ${PROJECT_SOURCE_DIR}/captures/mixed_session.capture --processes
                   --timeout 200)
  add_test(NAME e2e_replay_processes_undo
           COMMAND ${processes_check} 0 "^identical: yes \\(9/9 instances\\)"
                   $<TARGET_FILE:imc-replay> run ${replay_undo_capture} --processes --timeout 200)
  # A version-4 capture: imc-master takes the recorded input settings from it.
  add_test(NAME e2e_replay_processes_point
           COMMAND ${processes_check} 0 "^identical: yes \\(9/9 instances\\)"
                   $<TARGET_FILE:imc-replay> run ${PROJECT_SOURCE_DIR}/captures/point_select.capture --processes --timeout 200)
  add_test(NAME e2e_replay_processes_scene
           COMMAND ${processes_check} 0 "^identical: yes \\(9/9 instances\\)"
                   $<TARGET_FILE:imc-replay> run ${replay_scene_capture} --processes --timeout 200)
  # A version-6 capture: imc-master sends the help images the replay sends.
  add_test(NAME e2e_replay_processes_help
           COMMAND ${processes_check} 0 "^identical: yes \\(9/9 instances\\)"
                   $<TARGET_FILE:imc-replay> run ${replay_help_capture} --processes --timeout 200)
  add_test(NAME e2e_replay_processes_pipe_edit
           COMMAND ${processes_check} 0 "^identical: yes \\(9/9 instances\\)"
                   $<TARGET_FILE:imc-replay> run ${replay_pipe_edit_capture} --processes --timeout 200)
  add_test(NAME e2e_replay_processes_dtrack
           COMMAND ${processes_check} 0 "^identical: yes \\(9/9 instances\\)"
                   $<TARGET_FILE:imc-replay> run ${replay_dtrack_capture} --processes --timeout 200)
  add_test(NAME e2e_replay_processes_wrong_hash
           COMMAND ${processes_check} 1 "^identical: no \\(0/9 instances\\)" ${processes_run}
                   --expect-hash 0x0123456789abcdef)
  add_test(NAME e2e_replay_processes_replica_refused
           COMMAND ${processes_check} 1 "^failure: replica3 exited with status 3" ${processes_run}
                   --replica-arg 3:--protocol-version=99)
  # A replica that stops reading for 10 minutes: the run times out after 12 s, and the
  # stalled replica (deaf to SIGTERM while it sleeps) is killed too. The others must have
  # ended by then: the master waits 3 s for the stalled one to leave after the capture's
  # end, which a loaded machine (load 10 on 2 cores) reaches 4-5 s after the start.
  add_test(NAME e2e_replay_processes_timeout
           COMMAND ${processes_check} 1 "^failure: timed out after 12 s; still running: replica2$"
                   $<TARGET_FILE:imc-replay> run ${replay_ci_capture} --processes --timeout 12
                   --replica-arg 2:--stall-at=0.01 --replica-arg 2:--stall-for=600)
  # A capture with real-joystick events (written by imc_replay_tests): tracksim folds
  # them into the replies' markers, and the master must still make the in-process log.
  add_test(NAME e2e_replay_processes_joystick_setup
           COMMAND imc_replay_tests "--test-case=lockstep: write the joystick session*")
  set_tests_properties(e2e_replay_processes_joystick_setup PROPERTIES FIXTURES_SETUP replay_joystick_capture)
  add_test(NAME e2e_replay_processes_joystick
           COMMAND ${processes_check} 0 "^identical: yes \\(9/9 instances\\)"
                   $<TARGET_FILE:imc-replay> run ${CMAKE_BINARY_DIR}/tests/joystick_session.capture --processes
                   --timeout 200)
  set_tests_properties(e2e_replay_processes_joystick PROPERTIES FIXTURES_REQUIRED replay_joystick_capture)
  # A capture with operator events and the joystick prompt (written by imc_master_tests
  # through imc-master's recording code): the lockstep master gets them with
  # --operator-events and must make the in-process log.
  add_test(NAME e2e_replay_processes_gui_setup
           COMMAND imc_master_tests "--test-case=operator events: a GUI session*")
  set_tests_properties(e2e_replay_processes_gui_setup PROPERTIES FIXTURES_SETUP replay_gui_capture)
  add_test(NAME e2e_replay_processes_gui
           COMMAND ${processes_check} 0 "^identical: yes \\(9/9 instances\\)"
                   $<TARGET_FILE:imc-replay> run ${CMAKE_BINARY_DIR}/tests/gui_session.capture --processes
                   --timeout 200)
  set_tests_properties(e2e_replay_processes_gui PROPERTIES FIXTURES_REQUIRED replay_gui_capture)
  set_tests_properties(e2e_replay_processes_gui_setup e2e_replay_processes_gui PROPERTIES LABELS e2e TIMEOUT 240)
  set_tests_properties(e2e_replay_processes e2e_replay_processes_save_load e2e_replay_processes_undo
                       e2e_replay_processes_dtrack e2e_replay_processes_point e2e_replay_processes_help
                       e2e_replay_processes_wrong_hash
                       e2e_replay_processes_joystick_setup e2e_replay_processes_joystick
                       e2e_replay_processes_replica_refused e2e_replay_processes_timeout
                       PROPERTIES LABELS e2e TIMEOUT 240)
endif()
add_subdirectory(processes)
add_subdirectory(render)
