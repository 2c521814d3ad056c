# IMC — Immersive Mesh Creator. Root build: options, dependencies, components.
cmake_minimum_required(VERSION 3.20)
project(imc VERSION 0.1.0 LANGUAGES C CXX)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(ImcOptions)       # options, flags (the one place -ffp-contract=off lives)
include(ImcDependencies)  # find_package / pkg-config for every Debian dependency
include(ImcTargets)       # imc_library / imc_program / imc_test helpers

configure_file(cmake/version.h.in ${CMAKE_BINARY_DIR}/generated/imc/version.h @ONLY)

enable_testing()

# The libraries, each folder after the folders it stands on (cmake/layers.cmake,
# docs/architecture.md §2). Each folder owns its CMakeLists and builds one target; an
# optional one (sockets, GL, POSIX) skips itself when the build lacks what it needs.
foreach(component base config app mesh mesh/commands protocol protocol/net room record tracksim tracksim/net
                  replica replica/net publish master master/net render view tracksim/gui replica/gui viewer
                  master/gui replay replay/processes replay/render)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()

# Programs come after every library; each links the optional libraries that exist.
foreach(component mesh tracksim replica master replay viewer)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/cli/CMakeLists.txt)
    add_subdirectory(${component}/cli)
  endif()
endforeach()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt)
  add_subdirectory(tests)
endif()
if(IMC_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

# The target -> layer map the layer graph test reads (cmake/check_graph.cmake).
imc_write_layer_map()
