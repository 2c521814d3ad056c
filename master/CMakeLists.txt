# imc_master: input-to-command logic, tools, the capture-driven master (pure,
# deterministic given input).
imc_glob(master_sources ${CMAKE_CURRENT_SOURCE_DIR})
imc_library(imc_master SOURCES ${master_sources} DEPS imc_replica imc_room imc_record)
