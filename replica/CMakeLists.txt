# imc_replica: Scene, Scene::apply, validation, snapshot restore (replicated path).
imc_glob(replica_sources ${CMAKE_CURRENT_SOURCE_DIR})
imc_library(imc_replica SOURCES ${replica_sources} PUBLIC_DEPS imc_mesh imc_protocol
            PRIVATE_DEPS imc::xxhash)
