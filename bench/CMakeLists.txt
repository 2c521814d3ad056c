# Google Benchmark programs: bench/<component>_<what>_bench.cpp -> imc-bench-<component>_<what>,
# linked against imc_<component> (and imc_<component>_net when it exists).
# Run with --benchmark_format=json (or --benchmark_out=FILE --benchmark_out_format=json).
if(NOT IMC_HAVE_BENCHMARK)
  return()
endif()
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source ${bench_sources})
  get_filename_component(stem ${source} NAME_WE)
  string(REGEX REPLACE "_bench$" "" stem "${stem}")
  string(REGEX MATCH "^[a-z]+" component "${stem}")
  if(NOT TARGET imc_${component})
    continue()
  endif()
  set(deps imc_${component} benchmark::benchmark)
  if(TARGET imc_${component}_net)
    list(APPEND deps imc_${component}_net)
  endif()
  imc_program(imc-bench-${stem} SOURCES ${source} DEPS ${deps})
endforeach()
# Optional comparisons against other libraries (e.g. CGAL) live in sub-folders that
# skip themselves when the peer is absent; the tests never need them.
file(GLOB bench_peers LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(peer ${bench_peers})
  if(IS_DIRECTORY ${peer} AND EXISTS ${peer}/CMakeLists.txt)
    add_subdirectory(${peer})
  endif()
endforeach()
