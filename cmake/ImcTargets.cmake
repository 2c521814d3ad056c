# Helpers that every folder uses, so flags, include directories and the layering stay
# uniform (docs/architecture.md §8).
#
#   imc_library(NAME [SOURCES ...] [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
#       The one static library of the calling folder (an INTERFACE library when the
#       folder has headers only). SOURCES must be exactly the folder's *.cpp (one
#       folder, one target). PUBLIC_DEPS are the dependencies its headers include;
#       everything else is PRIVATE_DEPS.
#   imc_program(NAME SOURCES ... [DEPS ...])      an executable of the calling folder
#   imc_test(NAME SOURCES ... [DEPS ...] [LABELS ...] [XVFB])
#       a doctest binary of a tests/<folder>/ registered with ctest (XVFB: run it
#       under xvfb-run with Mesa's software renderer)
#
# Include directories: no target sees the repository root. Each library stages its own
# folder's headers (not its sub-folders': master/ does not expose master/net/) as links
# under ${CMAKE_BINARY_DIR}/include/<target>/<folder>/ and exports that root, PUBLIC to
# the targets that link it; a PRIVATE dependency's headers reach no one else. So an
# #include of a folder a target does not link fails to compile. Programs, tests and
# benches get their own folder's headers and those of their dependencies; tests and
# benches also the test fixtures (tests/<folder>/*.h, tests/support/*.h).
#
# Dependencies on our libraries are checked against cmake/layers.cmake when the target
# is declared: a folder may link only folders below it, or the configure stops.

include(${CMAKE_CURRENT_LIST_DIR}/layers.cmake)

# The calling folder relative to the tree: master/net, tests/master/net, bench.
function(imc_current_folder out)
  file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  set(${out} ${rel} PARENT_SCOPE)
endfunction()

# Links to `folder`'s headers (non-recursive) under include/<target>/<folder>/; `out`
# is set to include/<target>. Re-run at every configure; a header that appears or
# disappears re-runs the configure (CONFIGURE_DEPENDS).
function(imc_stage_headers target folder out)
  set(root ${CMAKE_BINARY_DIR}/include/${target})
  file(GLOB headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${folder}/*.h)
  file(REMOVE_RECURSE ${root})
  file(MAKE_DIRECTORY ${root}/${folder})
  foreach(header ${headers})
    get_filename_component(name ${header} NAME)
    file(CREATE_LINK ${header} ${root}/${folder}/${name} SYMBOLIC)
  endforeach()
  set(${out} ${root} PARENT_SCOPE)
endfunction()

# The test fixtures (tests/**/*.h, without the layering and format fixtures), staged
# once under include/imc_test_fixtures/tests/... for every test and bench.
function(imc_test_fixtures_dir out)
  set(root ${CMAKE_BINARY_DIR}/include/imc_test_fixtures)
  get_property(staged GLOBAL PROPERTY IMC_TEST_FIXTURES_STAGED)
  if(NOT staged)
    file(GLOB_RECURSE headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}
         ${PROJECT_SOURCE_DIR}/tests/*.h)
    list(FILTER headers EXCLUDE REGEX "^tests/(layering|format)/")
    file(REMOVE_RECURSE ${root})
    foreach(header ${headers})
      get_filename_component(dir ${header} DIRECTORY)
      file(MAKE_DIRECTORY ${root}/${dir})
      file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${header} ${root}/${header} SYMBOLIC)
    endforeach()
    set_property(GLOBAL PROPERTY IMC_TEST_FIXTURES_STAGED ON)
  endif()
  set(${out} ${root} PARENT_SCOPE)
endfunction()

# Stops the configure when `name` (of layer `layer`) links one of our libraries that is
# not below it in cmake/layers.cmake.
function(imc_check_layer_deps name layer)
  if(NOT layer IN_LIST IMC_LAYERS)
    message(FATAL_ERROR "layering: ${name} is in ${layer}/, which is not in cmake/layers.cmake")
  endif()
  set(allowed ${layer} ${IMC_LAYER_CLOSURE_${layer}})
  foreach(dep ${ARGN})
    if(NOT dep MATCHES "^imc_")
      continue()
    endif()
    if(NOT TARGET ${dep})
      message(FATAL_ERROR "layering: ${name} links ${dep}, which this build does not have")
    endif()
    get_target_property(dep_layer ${dep} IMC_LAYER)
    if(NOT dep_layer)
      continue()  # imc_dep_*: an external dependency's wrapper
    endif()
    if(NOT dep_layer IN_LIST allowed)
      string(REPLACE ";" ", " may "${IMC_LAYER_CLOSURE_${layer}}")
      message(FATAL_ERROR "layering: ${name} (${layer}/) must not link ${dep} (${dep_layer}/): "
                          "${layer}/ may use ${may} (cmake/layers.cmake)")
    endif()
  endforeach()
endfunction()

function(imc_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "imc_library(${name}): unknown arguments '${ARG_UNPARSED_ARGUMENTS}' "
                        "(dependencies are PUBLIC_DEPS, when a header includes them, or PRIVATE_DEPS)")
  endif()
  imc_current_folder(folder)
  imc_check_layer_deps(${name} ${folder} ${ARG_PUBLIC_DEPS} ${ARG_PRIVATE_DEPS})
  # One folder, one target: all of the folder's sources, none from elsewhere.
  file(GLOB own CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  set(given "")
  foreach(source ${ARG_SOURCES})
    get_filename_component(source ${source} ABSOLUTE)
    list(APPEND given ${source})
  endforeach()
  list(SORT own)
  list(SORT given)
  if(NOT own STREQUAL given)
    message(FATAL_ERROR "imc_library(${name}): SOURCES must be exactly the .cpp files of ${folder}/")
  endif()
  imc_stage_headers(${name} ${folder} include_root)
  if(ARG_SOURCES)
    add_library(${name} STATIC ${ARG_SOURCES})
    target_include_directories(${name} PUBLIC ${include_root}
                               PRIVATE ${CMAKE_BINARY_DIR}/generated)
    target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
    imc_apply_flags(${name})
  else()
    if(ARG_PRIVATE_DEPS)
      message(FATAL_ERROR "imc_library(${name}): a header-only library has PUBLIC_DEPS only")
    endif()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${include_root})
    target_link_libraries(${name} INTERFACE ${ARG_PUBLIC_DEPS})
  endif()
  set_target_properties(${name} PROPERTIES IMC_LAYER ${folder})
  set_property(GLOBAL APPEND PROPERTY IMC_TARGET_LAYERS "${name} ${folder}")
endfunction()

function(imc_program name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "imc_program(${name}): unknown arguments '${ARG_UNPARSED_ARGUMENTS}'")
  endif()
  imc_current_folder(folder)
  imc_check_layer_deps(${name} ${folder} ${ARG_DEPS})
  imc_stage_headers(${name} ${folder} include_root)
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${include_root} ${CMAKE_BINARY_DIR}/generated)
  if(folder MATCHES "^(bench|tests)(/|$)")
    imc_test_fixtures_dir(fixtures)
    target_include_directories(${name} PRIVATE ${fixtures})
  endif()
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
                                           IMC_LAYER ${folder})
  set_property(GLOBAL APPEND PROPERTY IMC_TARGET_LAYERS "${name} ${folder}")
  imc_apply_flags(${name})
endfunction()

# A doctest binary: the sources provide the test cases; tests/doctest_main.cpp the main.
# Its layer is the folder it tests (tests/master/net -> master/net).
function(imc_test name)
  cmake_parse_arguments(ARG "XVFB" "" "SOURCES;DEPS;LABELS" ${ARGN})
  imc_current_folder(folder)
  imc_layer_of(${folder}/x_test.cpp layer kind)
  if(NOT layer)
    message(FATAL_ERROR "imc_test(${name}): ${folder}/ tests no layer of cmake/layers.cmake")
  endif()
  imc_check_layer_deps(${name} ${layer} ${ARG_DEPS})
  imc_test_fixtures_dir(fixtures)
  add_executable(${name} ${PROJECT_SOURCE_DIR}/tests/doctest_main.cpp ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${fixtures} ${CMAKE_BINARY_DIR}/generated)
  target_link_libraries(${name} PRIVATE imc::doctest ${ARG_DEPS})
  target_compile_definitions(${name} PRIVATE IMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             IMC_BINARY_DIR="${CMAKE_BINARY_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests
                                           IMC_LAYER tests/${layer})
  set_property(GLOBAL APPEND PROPERTY IMC_TARGET_LAYERS "${name} tests/${layer}")
  imc_apply_flags(${name})
  if(ARG_XVFB)
    # GL tests run under Xvfb with Mesa's software renderer (llvmpipe, GL 3.3 core), so
    # images do not depend on the machine's GPU.
    find_program(IMC_XVFB_RUN xvfb-run)
    if(IMC_XVFB_RUN)
      add_test(NAME ${name}
               COMMAND ${IMC_XVFB_RUN} -a -s "-screen 0 1600x1200x24" $<TARGET_FILE:${name}>
               WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    else()
      add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    endif()
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1;GALLIUM_DRIVER=llvmpipe")
  else()
    add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endif()
  if(ARG_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}")
  endif()
endfunction()

# Writes ${CMAKE_BINARY_DIR}/imc_layers.txt: every target of ours with its layer, one
# "name layer" per line, for cmake/check_graph.cmake. Called once, at the end of the
# top-level CMakeLists.txt.
function(imc_write_layer_map)
  get_property(entries GLOBAL PROPERTY IMC_TARGET_LAYERS)
  string(REPLACE ";" "\n" text "${entries}")
  file(WRITE ${CMAKE_BINARY_DIR}/imc_layers.txt "${text}\n")
endfunction()

# Sources of one folder, found by pattern so that adding a file needs no CMake edit.
# CONFIGURE_DEPENDS makes the build re-glob when files appear or disappear.
function(imc_glob out dir)
  file(GLOB found CONFIGURE_DEPENDS ${dir}/*.cpp)
  set(${out} ${found} PARENT_SCOPE)
endfunction()
