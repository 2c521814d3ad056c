# imc_view: what a live program draws of the replicated Scene (the scene reader, the
# shelf from the room's table, the sync buffer's poses, the gallery's thumbnails).
# Used by imc-replica's and imc-master's windows and imc-replay render. Needs render/.
imc_glob(view_sources ${CMAKE_CURRENT_SOURCE_DIR})
if(TARGET imc_render)
  imc_library(imc_view SOURCES ${view_sources} DEPS imc_render imc_replica imc_room imc_config)
endif()
