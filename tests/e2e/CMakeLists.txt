# End-to-end tests: real imc-tracksim, imc-master and imc-replica processes on loopback
# (tests/e2e/run.sh), checked against imc-e2e-logcheck, the in-process application of
# the master's command log. Each scenario is one ctest test, bounded in time.
if(TARGET imc-master AND TARGET imc-replica AND TARGET imc-tracksim)
  imc_program(imc-e2e-logcheck SOURCES log_check.cpp DEPS imc_record imc_replica)
  set_target_properties(imc-e2e-logcheck PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  foreach(scenario nine rejoin corrupt stuck server_only version signal dtrack dtrack_multicast
                   resume resume_torn library tracking)
    add_test(NAME e2e_${scenario}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh ${scenario} $<TARGET_FILE_DIR:imc-master>
                     $<TARGET_FILE:imc-e2e-logcheck>)
    set_tests_properties(e2e_${scenario} PROPERTIES LABELS e2e TIMEOUT 120)
  endforeach()
  # The session log on NATS JetStream (tests/e2e/nats.sh): only with libnats and nats-server.
  find_program(IMC_NATS_SERVER nats-server)
  if(TARGET imc_publish AND IMC_NATS_SERVER)
    foreach(scenario follow down cluster)
      add_test(NAME e2e_nats_${scenario}
               COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/nats.sh ${scenario} $<TARGET_FILE_DIR:imc-master>
                       $<TARGET_FILE:imc-e2e-logcheck>)
      set_tests_properties(e2e_nats_${scenario} PROPERTIES LABELS "e2e;nats" TIMEOUT 150 SKIP_RETURN_CODE 77)
    endforeach()
    find_program(IMC_XVFB_RUN_NATS xvfb-run)
    if(IMC_XVFB_RUN_NATS AND TARGET imc_replica_gui AND TARGET imc-viewer)
      add_test(NAME e2e_nats_window
               COMMAND ${IMC_XVFB_RUN_NATS} -a -s "-screen 0 1600x1200x24" bash ${CMAKE_CURRENT_SOURCE_DIR}/nats.sh
                       window $<TARGET_FILE_DIR:imc-master> $<TARGET_FILE:imc-e2e-logcheck>)
      set_tests_properties(e2e_nats_window PROPERTIES LABELS "e2e;nats;render;gl" TIMEOUT 120
                           SKIP_RETURN_CODE 77 ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1;GALLIUM_DRIVER=llvmpipe")
    endif()
  endif()
  # scripts/launch restarts a killed master with --resume (headless).
  add_test(NAME e2e_launch_resume
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/launch_resume.sh ${PROJECT_SOURCE_DIR}
                   $<TARGET_FILE_DIR:imc-master>)
  set_tests_properties(e2e_launch_resume PROPERTIES LABELS e2e TIMEOUT 150)
  # Its 4 s stall timeout applies to every replica: keep other CPU-heavy tests away.
  set_tests_properties(e2e_stuck PROPERTIES RUN_SERIAL TRUE)
endif()

# The programs with their windows (replica view, master GUI) under Xvfb + llvmpipe.
if(TARGET imc-master AND TARGET imc-replica AND TARGET imc-tracksim AND TARGET imc_master_gui
   AND TARGET imc-e2e-logcheck)
  imc_program(imc-e2e-imagecheck SOURCES image_check.cpp DEPS imc_render)
  set_target_properties(imc-e2e-imagecheck PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  find_program(IMC_XVFB_RUN xvfb-run)
  if(IMC_XVFB_RUN)
    foreach(scenario replica master save joystick gui gallery)
      add_test(NAME e2e_render_${scenario}
               COMMAND ${IMC_XVFB_RUN} -a -s "-screen 0 1600x1200x24" bash ${CMAKE_CURRENT_SOURCE_DIR}/render_live.sh
                       ${scenario} $<TARGET_FILE_DIR:imc-master> $<TARGET_FILE:imc-e2e-logcheck>
                       $<TARGET_FILE:imc-e2e-imagecheck>)
      set_tests_properties(e2e_render_${scenario} PROPERTIES LABELS "e2e;render;gl" TIMEOUT 120
                           ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1;GALLIUM_DRIVER=llvmpipe")
    endforeach()
    # scripts/launch full (four and eight views): windows laid out, nine identical final
    # lines, clean exit.
    foreach(views 4 8)
      set(name e2e_launch_full)
      if(views EQUAL 8)
        set(name e2e_launch_full8)
      endif()
      add_test(NAME ${name}
               COMMAND ${IMC_XVFB_RUN} -a -s "-screen 0 2400x1200x24" bash ${CMAKE_CURRENT_SOURCE_DIR}/launch_full.sh
                       ${PROJECT_SOURCE_DIR} $<TARGET_FILE_DIR:imc-master> ${views})
      set_tests_properties(${name} PROPERTIES LABELS "e2e;render;gl" TIMEOUT 90 RUN_SERIAL TRUE
                           ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1;GALLIUM_DRIVER=llvmpipe")
    endforeach()
    # scripts/launch sim: the simulator window + master + replicas, identical, clean exit.
    add_test(NAME e2e_launch_sim
             COMMAND ${IMC_XVFB_RUN} -a -s "-screen 0 2400x1200x24" bash ${CMAKE_CURRENT_SOURCE_DIR}/launch_sim.sh
                     ${PROJECT_SOURCE_DIR} $<TARGET_FILE_DIR:imc-master>)
    set_tests_properties(e2e_launch_sim PROPERTIES LABELS "e2e;render;gl" TIMEOUT 90 RUN_SERIAL TRUE
                         ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1;GALLIUM_DRIVER=llvmpipe")
  endif()
endif()
