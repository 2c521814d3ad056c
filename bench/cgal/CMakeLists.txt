# Optional comparison with CGAL's Polygon_mesh_processing::isotropic_remeshing on the
# same inputs in the same run. Skipped when CGAL (Debian libcgal-dev) is absent; no
# test needs it and scripts/packages.txt does not list it.
option(IMC_BENCH_CGAL "Build the CGAL remeshing comparison when CGAL is installed" ON)
if(NOT IMC_BENCH_CGAL)
  return()
endif()
find_package(CGAL QUIET)
if(NOT CGAL_FOUND OR NOT TARGET imc_mesh)
  message(STATUS "CGAL not found: bench/cgal comparison skipped")
  return()
endif()
imc_program(imc-bench-mesh_cgal_remesh SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mesh_cgal_remesh_bench.cpp
            DEPS imc_mesh CGAL::CGAL benchmark::benchmark)
