# imc_replica_gui_tests: the replica window's parts that need no display.
file(GLOB replica_gui_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(replica_gui_tests AND TARGET imc_replica_gui)
  imc_test(imc_replica_gui_tests SOURCES ${replica_gui_tests} DEPS imc_replica_gui)
endif()
