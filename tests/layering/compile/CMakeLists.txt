# Compile probes: a wrong include fails to compile, not only the layering check. Each
# probe is one source with one #include, compiled as an object library (not built by
# default) with the usage requirements of one real library; the tests build it and
# expect the compiler's "not found" for that header (the control probe must compile).
set(imc_probes
    "replica_sees_master imc_replica master/master_core.h"
    "master_sees_its_net imc_master master/net/broadcaster.h"
    "render_sees_replica imc_render replica/scene.h"
    "tracksim_sees_replica imc_tracksim replica/scene.h"
    "replay_leaks_master imc_replay master/master_core.h")
foreach(probe ${imc_probes} "replica_sees_scene imc_replica")
  string(REPLACE " " ";" probe "${probe}")
  list(GET probe 0 name)
  list(GET probe 1 library)
  if(NOT TARGET ${library})
    continue()
  endif()
  add_library(imc_probe_${name} OBJECT EXCLUDE_FROM_ALL ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  target_link_libraries(imc_probe_${name} PRIVATE ${library})
  imc_apply_flags(imc_probe_${name})
  add_test(NAME layering_compile_${name}
           COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target imc_probe_${name})
  # One build at a time in this build tree.
  set_tests_properties(layering_compile_${name} PROPERTIES RESOURCE_LOCK imc_build_tree LABELS lint)
  list(LENGTH probe fields)
  if(fields EQUAL 3)
    list(GET probe 2 header)
    string(REPLACE "." "\\." header_re "${header}")
    set_tests_properties(layering_compile_${name} PROPERTIES
      PASS_REGULAR_EXPRESSION "${header_re}: No such file|'${header_re}' file not found")
  endif()
endforeach()
