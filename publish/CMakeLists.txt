# imc_publish: the session log on NATS JetStream (docs/nats.md): the master's publisher
# thread (commands and chunked keyframes into one stream per session) and the follower
# (a ReplicaCore fed from the stream). Only with libnats (IMC_HAVE_NATS).
if(IMC_HAVE_NATS AND TARGET imc_replica)
  imc_glob(publish_sources ${CMAKE_CURRENT_SOURCE_DIR})
  imc_library(imc_publish SOURCES ${publish_sources} PUBLIC_DEPS imc_replica imc_protocol
              PRIVATE_DEPS imc::nats spdlog::spdlog Threads::Threads)
endif()
