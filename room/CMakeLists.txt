# imc_room: the room's tool shelves, the one table of tool ids, names, slots and positions.
imc_glob(room_sources ${CMAKE_CURRENT_SOURCE_DIR})
imc_library(imc_room SOURCES ${room_sources})
