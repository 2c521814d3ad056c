# imc-master: tracking + joystick in, commands out to the replicas, snapshots, status.
# --record / --command-log use replay's writers, so the program (never imc_master_net)
# links imc_replay when it exists (the allowed direction is replay -> master).
imc_glob(master_cli ${CMAKE_CURRENT_SOURCE_DIR})
if(master_cli AND TARGET imc_app AND TARGET imc_master_net AND TARGET imc_replay)
  imc_program(imc-master SOURCES ${master_cli} DEPS imc_master_net imc_replay imc_app)
endif()
