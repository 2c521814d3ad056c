# imc-master: tracking + joystick in, commands out to the replicas, snapshots, status;
# --record / --command-log (imc_record); the window with the master GUI when
# imc_master_gui exists.
if(TARGET imc_app AND TARGET imc_master_net)
  imc_glob(master_cli ${CMAKE_CURRENT_SOURCE_DIR})
  imc_program(imc-master SOURCES ${master_cli}
              DEPS imc_master imc_master_net imc_record imc_app spdlog::spdlog)
  if(TARGET imc_master_gui)
    target_link_libraries(imc-master PRIVATE imc_master_gui)
    target_compile_definitions(imc-master PRIVATE IMC_WITH_GL=1)
  else()
    target_compile_definitions(imc-master PRIVATE IMC_WITH_GL=0)
  endif()
  if(TARGET imc_publish)
    target_link_libraries(imc-master PRIVATE imc_publish)
    target_compile_definitions(imc-master PRIVATE IMC_WITH_NATS=1)
  else()
    target_compile_definitions(imc-master PRIVATE IMC_WITH_NATS=0)
  endif()
endif()
