# imc_master: input-to-command logic, tool selection, the capture-driven master (pure,
# deterministic given input).
imc_glob(master_sources ${CMAKE_CURRENT_SOURCE_DIR})
imc_library(imc_master SOURCES ${master_sources}
            PUBLIC_DEPS imc_replica imc_record imc_room imc_mesh imc_protocol)
