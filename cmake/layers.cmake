# The layer table (docs/architecture.md §2): every folder of ours that builds a target,
# with the folders it stands on (its arrows) and the system headers it may include.
# One table for three checks:
#   cmake/ImcTargets.cmake   imc_library / imc_program refuse a dependency on a folder
#                            that is not below them (configure stops, naming both);
#   cmake/check_layers.cmake every #include of the sources, tests/ and bench/;
#   cmake/check_graph.cmake  the target graph of a configure (cmake --graphviz).
# A folder may use the folders it lists and, transitively, what those list (its
# closure); itself and nothing else. A folder lists only folders above it in this file,
# so the table cannot have a cycle. Sub-folders (master/net) are layers of their own:
# master/ does not see master/net/.
#
#   imc_layer(FOLDER [USES folder...] [SYSTEM group...] [PROGRAM])
#
# SYSTEM groups (the headers of each group are in IMC_SYSTEM_<group> below; a header
# of no group, e.g. <vector> or <unistd.h>, is allowed everywhere except in mesh/,
# which has its own explicit list):
#   gl     GL, GLFW, epoxy, ImGui, OpenAL, stb       asio   Boost (Asio)
#   log    spdlog, fmt                               cli11  CLI11 (programs and app/)
#   toml   toml++ (config/)                          zlib   zlib
#   sodium libsodium (protocol/net: the session key)
#   nats   the NATS C client (publish/, when libnats exists)
# Tests (tests/<folder>/) use what <folder> uses plus doctest, tests/support/ and the
# fixture headers of the test folders of their closure; bench/ has its own entry.

set(IMC_LAYERS "")
set(IMC_PROGRAM_LAYERS "")

macro(imc_layer folder)
  cmake_parse_arguments(_L "PROGRAM" "" "USES;SYSTEM" ${ARGN})
  foreach(_dep ${_L_USES})
    if(NOT _dep IN_LIST IMC_LAYERS)
      message(FATAL_ERROR "cmake/layers.cmake: ${folder} uses ${_dep}, which is not a layer above it")
    endif()
  endforeach()
  set(IMC_LAYER_USES_${folder} ${_L_USES})
  set(IMC_LAYER_SYSTEM_${folder} ${_L_SYSTEM})
  # The closure: the listed folders and everything they may use.
  set(_closure ${_L_USES})
  foreach(_dep ${_L_USES})
    list(APPEND _closure ${IMC_LAYER_CLOSURE_${_dep}})
  endforeach()
  list(REMOVE_DUPLICATES _closure)
  set(IMC_LAYER_CLOSURE_${folder} ${_closure})
  list(APPEND IMC_LAYERS ${folder})
  if(_L_PROGRAM)
    list(APPEND IMC_PROGRAM_LAYERS ${folder})
  endif()
endmacro()

# The vocabulary every folder may use (error type, deterministic math, RNG).
imc_layer(base)
imc_layer(config           USES base SYSTEM toml)
imc_layer(app              USES config SYSTEM cli11 log)
imc_layer(mesh             USES base)
imc_layer(mesh/commands    USES mesh)
imc_layer(protocol         USES base SYSTEM zlib)
imc_layer(protocol/net     USES protocol SYSTEM asio log sodium)
imc_layer(room             USES base)
imc_layer(record           USES protocol SYSTEM zlib)
imc_layer(tracksim         USES protocol)
imc_layer(tracksim/net     USES tracksim record protocol/net SYSTEM asio log)
imc_layer(replica          USES mesh protocol)
imc_layer(replica/net      USES replica protocol/net SYSTEM asio log)
imc_layer(publish          USES replica SYSTEM nats log)
imc_layer(render           USES mesh room config SYSTEM gl log)
imc_layer(view             USES render replica room config SYSTEM gl)
imc_layer(tracksim/gui     USES tracksim render protocol/net SYSTEM gl asio log)
imc_layer(replica/gui      USES replica view SYSTEM gl log)
imc_layer(viewer           USES replica view config SYSTEM gl log)
imc_layer(master           USES replica record room)
imc_layer(master/net       USES master record protocol/net SYSTEM asio log)
imc_layer(master/gui       USES master view SYSTEM gl log)
imc_layer(replay           USES master tracksim record)
imc_layer(replay/processes USES replay config)
imc_layer(replay/render    USES replay view SYSTEM gl)

# Programs: their mains and option parsing (the allow-list of each program).
imc_layer(mesh/cli         PROGRAM USES mesh mesh/commands app SYSTEM cli11 log)
imc_layer(tracksim/cli     PROGRAM USES tracksim tracksim/net tracksim/gui record app SYSTEM cli11 asio log)
imc_layer(replica/cli      PROGRAM USES replica replica/net replica/gui publish app SYSTEM cli11 log)
imc_layer(master/cli       PROGRAM USES master master/net master/gui publish record app SYSTEM cli11 log)
imc_layer(viewer/cli       PROGRAM USES viewer publish app SYSTEM cli11 log)
imc_layer(replay/cli       PROGRAM USES replay replay/processes replay/render publish record config SYSTEM cli11)

# Benchmarks measure the libraries (never program code).
imc_layer(bench            USES mesh mesh/commands protocol/net tracksim replica master/net render replay
                           publish
                           SYSTEM benchmark asio log gl)
imc_layer(bench/cgal       USES bench SYSTEM benchmark cgal)
# Test-only helpers (child processes, loopback loops), the end-to-end tools and the
# protocol's libFuzzer targets (their own build, scripts/fuzz).
imc_layer(tests/support    SYSTEM asio)
imc_layer(tests/e2e        USES record replica render)
# The network lab's fault proxy and its schedule (tests/lab/, issue 16).
imc_layer(tests/lab        USES base SYSTEM asio)
imc_layer(protocol/fuzz    USES protocol)
# The file readers' libFuzzer targets (issue 16 item 6), built in protocol/fuzz's tree.
imc_layer(tests/fuzz       USES mesh record config)

# System header groups (regular expressions on the include's name).
set(IMC_SYSTEM_gl        "^(GL/|GLES|GLFW/|epoxy/|imgui|backends/imgui|AL/|stb_|stb/)")
set(IMC_SYSTEM_asio      "^boost/")
set(IMC_SYSTEM_log       "^(spdlog/|fmt/)")
set(IMC_SYSTEM_cli11     "^CLI/")
set(IMC_SYSTEM_toml      "^toml\\+\\+/")
set(IMC_SYSTEM_zlib      "^zlib\\.h$")
set(IMC_SYSTEM_sodium    "^sodium\\.h$")
set(IMC_SYSTEM_doctest   "^doctest/")
set(IMC_SYSTEM_benchmark "^benchmark/")
set(IMC_SYSTEM_cgal      "^CGAL/")
set(IMC_SYSTEM_nats      "^nats/")
set(IMC_SYSTEM_GROUPS gl asio log cli11 toml zlib sodium doctest benchmark cgal nats)

# mesh/ is the replicated core's bottom: GLM, xxHash and exactly these standard headers
# (DESIGN.md §4: no clocks, threads, randomness or I/O beyond reading a mesh file).
set(IMC_MESH_SYSTEM_HEADERS
    algorithm array bit charconv cmath compare cstddef cstdint cstdio cstring fstream
    functional limits map numeric optional span string string_view unordered_map
    unordered_set utility variant vector xxhash.h)
set(IMC_MESH_SYSTEM_PREFIXES "^glm/")

# The folder (layer) of a path inside the tree, e.g. master/net/x.cpp -> master/net,
# tests/master/net/x_test.cpp -> master/net (with kind "tests"); empty when none.
function(imc_layer_of path out_layer out_kind)
  get_filename_component(dir "${path}" DIRECTORY)
  set(kind source)
  if(dir MATCHES "^tests/(support|e2e|lab|fuzz)(/|$)")
    set(dir "tests/${CMAKE_MATCH_1}")
  elseif(dir MATCHES "^tests/(.+)$")
    set(dir "${CMAKE_MATCH_1}")
    set(kind tests)
  elseif(dir STREQUAL "tests")
    set(dir "")
    set(kind tests)
  endif()
  set(${out_layer} "" PARENT_SCOPE)
  if(dir IN_LIST IMC_LAYERS)
    set(${out_layer} "${dir}" PARENT_SCOPE)
  endif()
  set(${out_kind} ${kind} PARENT_SCOPE)
endfunction()
