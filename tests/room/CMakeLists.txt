# imc_room_tests: the shelf table.
file(GLOB room_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(room_tests AND TARGET imc_room)
  imc_test(imc_room_tests SOURCES ${room_tests} DEPS imc_room)
endif()
