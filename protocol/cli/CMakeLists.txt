# imc-tracksim: the tracking server (scripted or recorded motion; a window with render/).
imc_glob(tracksim_cli ${CMAKE_CURRENT_SOURCE_DIR})
if(tracksim_cli AND TARGET imc_app AND TARGET imc_protocol_net)
  imc_program(imc-tracksim SOURCES ${tracksim_cli} DEPS imc_protocol_net imc_app)
  if(TARGET imc_render)
    target_link_libraries(imc-tracksim PRIVATE imc_render)
    target_compile_definitions(imc-tracksim PRIVATE IMC_WITH_RENDER=1)
  endif()
endif()
