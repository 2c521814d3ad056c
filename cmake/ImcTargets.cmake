# Helpers that every component uses, so flags and include roots stay uniform.
#
#   imc_library(NAME SOURCES... [DEPS ...])    static library, includes from the repo root
#   imc_program(NAME SOURCES... [DEPS ...])    executable, installed to bin/
#   imc_test(NAME SOURCES... [DEPS ...])       doctest binary registered with ctest

function(imc_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  imc_apply_flags(${name})
endfunction()

function(imc_program name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  imc_apply_flags(${name})
endfunction()

# A doctest binary: the sources provide the test cases; tests/doctest_main.cpp the main.
function(imc_test name)
  cmake_parse_arguments(ARG "XVFB" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${PROJECT_SOURCE_DIR}/tests/doctest_main.cpp ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
  target_link_libraries(${name} PRIVATE imc::doctest ${ARG_DEPS})
  target_compile_definitions(${name} PRIVATE IMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             IMC_BINARY_DIR="${CMAKE_BINARY_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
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

# Sources of one folder, found by pattern so that adding a file needs no CMake edit.
# CONFIGURE_DEPENDS makes the build re-glob when files appear or disappear.
function(imc_glob out dir)
  file(GLOB found CONFIGURE_DEPENDS ${dir}/*.cpp)
  set(${out} ${found} PARENT_SCOPE)
endfunction()
