# imc_replica: Scene, Scene::apply, validation, snapshot restore (replicated path).
imc_glob(replica_sources ${CMAKE_CURRENT_SOURCE_DIR})
if(replica_sources)
  imc_library(imc_replica SOURCES ${replica_sources} DEPS imc_mesh imc_protocol imc_config)
endif()
