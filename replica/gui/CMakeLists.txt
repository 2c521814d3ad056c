# imc_replica_gui: the replica's window (its screen and eye, drawn through imc_view).
imc_glob(replica_gui ${CMAKE_CURRENT_SOURCE_DIR})
if(TARGET imc_view)
  imc_library(imc_replica_gui SOURCES ${replica_gui} DEPS imc_replica imc_view)
endif()
