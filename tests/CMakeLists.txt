# One doctest binary per component (tests/<component>/, each sub-folder of its own for
# a sub-folder's target: tests/master/net), plus the layering checks.
if(IMC_BUILD_TESTS)
  foreach(component base config app mesh protocol room record tracksim replica master render view
                    replay publish viewer e2e lab)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
      add_subdirectory(${component})
    endif()
  endforeach()
endif()

# The layer table (cmake/layers.cmake) over the real tree's includes ...
add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
         -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)
# ... shown to fail: each fixture tree holds exactly one forbidden include, and the
# check must report exactly that one, with the message in its EXPECTED.
file(GLOB layering_fixtures LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/layering/*)
foreach(fixture ${layering_fixtures})
  if(IS_DIRECTORY ${fixture} AND EXISTS ${fixture}/EXPECTED)
    get_filename_component(fixture_name ${fixture} NAME)
    file(READ ${fixture}/EXPECTED expected)
    string(STRIP "${expected}" expected)
    add_test(NAME layering_rejects_${fixture_name}
             COMMAND ${CMAKE_COMMAND} -DROOT=${fixture} -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)
    set_tests_properties(layering_rejects_${fixture_name} PROPERTIES LABELS lint
      PASS_REGULAR_EXPRESSION "layering: 1 forbidden include\\(s\\) in [0-9]+ files:[\n ]*${expected}")
  endif()
endforeach()
set_tests_properties(layering PROPERTIES LABELS lint)
# ... and in the compiler: a wrong include does not compile (tests/layering/compile).
add_subdirectory(layering/compile)

# The target graph of a configure with this build's options (cmake --graphviz, in its
# own build folder): every edge goes down the layer table, no cycle ...
set(graph_options "")
foreach(var CMAKE_BUILD_TYPE CMAKE_C_COMPILER CMAKE_CXX_COMPILER CMAKE_TOOLCHAIN_FILE IMC_HEADLESS
            IMC_CORE_ONLY IMC_BUILD_TESTS IMC_BUILD_BENCH IMC_BENCH_CGAL IMC_SANITIZE IMC_WERROR
            IMC_HEADER_SHIM)
  if(DEFINED ${var} AND NOT "${${var}}" STREQUAL "")
    list(APPEND graph_options "-D${var}=${${var}}")
  endif()
endforeach()
add_test(NAME layer_graph
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_BINARY_DIR}/layer_graph
                 -DGENERATOR=${CMAKE_GENERATOR} "-DOPTIONS=${graph_options}"
                 -P ${PROJECT_SOURCE_DIR}/cmake/check_graph.cmake)
set_tests_properties(layer_graph PROPERTIES LABELS lint TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "layer graph: [0-9]+ targets, [0-9]+ internal edges, 0 problems")
# ... shown to fail on a graph with an upward edge and a cycle.
add_test(NAME layer_graph_rejects
         COMMAND ${CMAKE_COMMAND} -DDOT=${CMAKE_CURRENT_SOURCE_DIR}/layering/graph/upward.dot
                 -DLAYERS=${CMAKE_CURRENT_SOURCE_DIR}/layering/graph/layers.txt
                 -P ${PROJECT_SOURCE_DIR}/cmake/check_graph.cmake)
set_tests_properties(layer_graph_rejects PROPERTIES LABELS lint PASS_REGULAR_EXPRESSION
  "layer graph: 5 targets, 6 internal edges, 3 problems:.*imc-replica \\(replica/cli/\\) depends on imc_master_gui \\(master/gui/\\), which is not below it.*cycle: imc_master -> imc_replay -> imc_master")

# libFuzzer targets (clang + ASan/UBSan) for the protocol decoders, built in their own
# tree by scripts/fuzz and run for IMC_FUZZ_SECONDS each (default 5).
find_program(IMC_CLANGXX clang++)
if(IMC_BUILD_TESTS AND IMC_CLANGXX AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME protocol_fuzz COMMAND ${PROJECT_SOURCE_DIR}/scripts/fuzz ${CMAKE_BINARY_DIR}/fuzz)
  set_tests_properties(protocol_fuzz PROPERTIES LABELS fuzz TIMEOUT 900)
endif()

# Every tracked C++ file is formatted with the checked-in .clang-format (scripts/format),
# and the check rejects a file that is not (the fixture).
find_program(IMC_BASH_FOR_FORMAT bash)
if(IMC_BASH_FOR_FORMAT)
  add_test(NAME format COMMAND ${IMC_BASH_FOR_FORMAT} ${PROJECT_SOURCE_DIR}/scripts/format --check)
  add_test(NAME format_rejects_unformatted
           COMMAND ${IMC_BASH_FOR_FORMAT} ${PROJECT_SOURCE_DIR}/scripts/format --check
                   ${CMAKE_CURRENT_SOURCE_DIR}/format/unformatted.cc)
  set_tests_properties(format format_rejects_unformatted PROPERTIES LABELS lint)
  set_tests_properties(format_rejects_unformatted PROPERTIES
                       PASS_REGULAR_EXPRESSION "format: 1 file\\(s\\) not formatted")
endif()
