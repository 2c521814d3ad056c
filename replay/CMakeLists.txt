# imc_replay: the in-process nine-instance harness, scene diffs, input chains, script
# captures, fuzzing and imc-replay's subcommands on them, over the master and replicas. Pure (no Boost, spdlog or
# sockets) so the mingw-w64 core-only build has it too.
imc_glob(replay_sources ${CMAKE_CURRENT_SOURCE_DIR})
imc_library(imc_replay SOURCES ${replay_sources}
            PUBLIC_DEPS imc_record imc_replica imc_tracksim
            PRIVATE_DEPS imc_master imc_protocol imc::xxhash)
