# imc_view: what a live program draws of the replicated Scene (the scene reader, the
# shelf from the room's table, the sync buffer's poses, the gallery's thumbnails).
# Used by imc-replica's and imc-master's windows and imc-replay render. Needs render/.
if(TARGET imc_render)
  imc_glob(view_sources ${CMAKE_CURRENT_SOURCE_DIR})
  imc_library(imc_view SOURCES ${view_sources}
              PUBLIC_DEPS imc_render imc_replica imc_config imc_protocol
              PRIVATE_DEPS imc_room PkgConfig::EPOXY)
endif()
