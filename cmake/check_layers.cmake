# Layering check (docs/architecture.md §2), run as `cmake -DROOT=<tree> -P check_layers.cmake`.
#
# Every C++ file of the tree is placed in a layer of cmake/layers.cmake by its folder:
# libraries (mesh/, master/net/, ...), programs (*/cli/, whose allow-list is their
# entry in the table), tests (tests/<folder>/ is tested as <folder>, plus doctest, the
# test fixtures of its closure and tests/support/), bench/ and the test tools. Each
# #include is then checked:
#   ours ("folder/x.h")  its folder must be the file's own layer or in its closure;
#   test fixtures        "tests/<folder>/x.h" when <folder> is in the closure (or support);
#   system headers       a header of a group (GL, Boost, spdlog, CLI11, toml++, zlib,
#                        doctest, benchmark, CGAL) only where the layer lists the group;
#                        mesh/ only GLM, xxHash and its explicit list of std headers;
#                        base/ only the standard library.
# A file in a folder that is no layer, or an include with "..", is an error too.
# Exits with FATAL_ERROR listing every violation as `file:line: reason`.
# tests/layering/*/ hold one forbidden include each (the check must fail on them), and
# tests/format/ an unformatted file: neither is part of the checked tree.

if(NOT ROOT)
  message(FATAL_ERROR "usage: cmake -DROOT=<tree> -P check_layers.cmake")
endif()
cmake_minimum_required(VERSION 3.20)  # script mode: IN_LIST and the other policies of the build
include(${CMAKE_CURRENT_LIST_DIR}/layers.cmake)

# Our top-level folders: an include whose first segment is one of these is ours.
set(ours "")
foreach(layer ${IMC_LAYERS})
  string(REGEX MATCH "^[^/]+" top "${layer}")
  list(APPEND ours ${top})
endforeach()
list(APPEND ours tests bench)
list(REMOVE_DUPLICATES ours)

# Every C++ file of the tree, without descending into build folders.
file(GLOB tops LIST_DIRECTORIES true RELATIVE ${ROOT} ${ROOT}/*)
list(FILTER tops EXCLUDE REGEX "^(build.*|out|\\..*)$")
set(sources "")
foreach(top ${tops})
  if(IS_DIRECTORY ${ROOT}/${top})
    file(GLOB_RECURSE found RELATIVE ${ROOT} ${ROOT}/${top}/*.h ${ROOT}/${top}/*.hpp
         ${ROOT}/${top}/*.cpp ${ROOT}/${top}/*.cc)
    list(APPEND sources ${found})
  elseif(top MATCHES "\\.(h|hpp|cpp|cc)$")
    list(APPEND sources ${top})
  endif()
endforeach()
list(FILTER sources EXCLUDE REGEX "^tests/(layering|format)/")
list(SORT sources)

set(violations "")
set(checked 0)
foreach(rel ${sources})
  imc_layer_of(${rel} layer kind)
  get_filename_component(dir "${rel}" DIRECTORY)
  if(NOT layer AND NOT rel STREQUAL "tests/doctest_main.cpp")
    list(APPEND violations "${rel}: ${dir}/ is not a layer of cmake/layers.cmake")
    continue()
  endif()
  math(EXPR checked "${checked} + 1")
  # What this file may include.
  set(name "${layer}")
  set(allowed ${layer} ${IMC_LAYER_CLOSURE_${layer}})
  set(groups ${IMC_LAYER_SYSTEM_${layer}})
  set(fixtures "")
  if(kind STREQUAL "tests" OR layer MATCHES "^(bench|tests/)")
    if(kind STREQUAL "tests")
      set(name "tests/${layer}")
    endif()
    list(APPEND groups doctest)
    set(fixtures support ${allowed})
  endif()
  list(FIND IMC_PROGRAM_LAYERS "${layer}" is_program)

  file(STRINGS ${ROOT}/${rel} lines)
  set(lineno 0)
  foreach(line IN LISTS lines)
    math(EXPR lineno "${lineno} + 1")
    if(NOT line MATCHES "^[ \t]*#[ \t]*include[ \t]*([<\"])([^>\"]+)[>\"]")
      continue()
    endif()
    set(quote "${CMAKE_MATCH_1}")
    set(inc "${CMAKE_MATCH_2}")
    set(where "${rel}:${lineno}")
    if(inc MATCHES "(^|/)\\.\\.?/")
      list(APPEND violations "${where}: ${inc}: includes are rooted at the repository (no . or ..)")
      continue()
    endif()
    string(REGEX MATCH "^[^/]+" first "${inc}")
    if(quote STREQUAL "\"" AND NOT inc MATCHES "/")
      continue()  # a file beside it or generated for it (default_track.inc)
    endif()
    if(inc MATCHES "^imc/")  # the generated version header: programs and app/
      if(is_program EQUAL -1 AND NOT layer STREQUAL "app")
        list(APPEND violations "${where}: ${name} must not include ${inc} (programs and app/ only)")
      endif()
      continue()
    endif()
    if(first IN_LIST ours AND inc MATCHES "/")
      get_filename_component(inc_dir "${inc}" DIRECTORY)
      if(inc_dir MATCHES "^tests/(.+)$")
        set(fixture "${CMAKE_MATCH_1}")
        if(NOT fixture IN_LIST fixtures)
          list(APPEND violations "${where}: ${name} must not include the test fixture ${inc}")
        endif()
      elseif(NOT inc_dir IN_LIST IMC_LAYERS)
        list(APPEND violations "${where}: ${inc}: ${inc_dir}/ is not a layer of cmake/layers.cmake")
      elseif(inc_dir IN_LIST IMC_PROGRAM_LAYERS AND NOT inc_dir STREQUAL layer)
        list(APPEND violations "${where}: ${name} includes program code ${inc}")
      elseif(NOT inc_dir IN_LIST allowed)
        list(APPEND violations "${where}: ${name} must not depend on ${inc_dir} (includes ${inc})")
      endif()
      continue()
    endif()
    # A system header.
    if(layer STREQUAL "mesh" AND kind STREQUAL "source")
      list(FIND IMC_MESH_SYSTEM_HEADERS "${inc}" listed)
      if(listed EQUAL -1 AND NOT inc MATCHES "${IMC_MESH_SYSTEM_PREFIXES}")
        list(APPEND violations "${where}: mesh must not include <${inc}> (GLM, xxHash and the standard headers of cmake/layers.cmake only)")
      endif()
      continue()
    endif()
    if(layer STREQUAL "base" AND kind STREQUAL "source" AND NOT inc MATCHES "^[a-z_0-9]+$")
      list(APPEND violations "${where}: base must not include <${inc}> (the standard library only)")
      continue()
    endif()
    foreach(group ${IMC_SYSTEM_GROUPS})
      if(inc MATCHES "${IMC_SYSTEM_${group}}" AND NOT group IN_LIST groups)
        list(APPEND violations "${where}: ${name} must not include <${inc}> (${group} headers)")
      endif()
    endforeach()
  endforeach()
endforeach()

if(violations)
  list(LENGTH violations n)
  string(REPLACE ";" "\n  " text "${violations}")
  message(FATAL_ERROR "layering: ${n} forbidden include(s) in ${checked} files:\n  ${text}")
endif()
message(STATUS "layering: ${checked} files checked, no forbidden include")
