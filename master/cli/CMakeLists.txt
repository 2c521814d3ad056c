# imc-master: tracking + joystick in, commands out to the replicas, snapshots, status.
# Built with GL (imc_master_gui exists) it also has the window with the master GUI.
imc_glob(master_cli ${CMAKE_CURRENT_SOURCE_DIR})
if(master_cli AND TARGET imc_app AND TARGET imc_master_net)
  if(TARGET imc_master_gui)
    imc_program(imc-master SOURCES ${master_cli} DEPS imc_master_net imc_record imc_app imc_master_gui)
    target_compile_definitions(imc-master PRIVATE IMC_WITH_GL=1)
  else()
    imc_program(imc-master SOURCES ${master_cli} DEPS imc_master_net imc_record imc_app)
    target_compile_definitions(imc-master PRIVATE IMC_WITH_GL=0)
  endif()
endif()
