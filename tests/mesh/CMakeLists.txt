# imc_mesh_tests: every tests/mesh/*_test.cpp in one doctest binary.
file(GLOB mesh_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(mesh_tests AND TARGET imc_mesh)
  imc_test(imc_mesh_tests SOURCES ${mesh_tests} DEPS imc_mesh)
endif()

# imc-mesh on bundled files: the report of a known mesh, a malformed file's message,
# and the primitive scripts/run asks for.
if(TARGET imc-mesh)
  add_test(NAME imc_mesh_cli_info
           COMMAND imc-mesh info ${CMAKE_CURRENT_SOURCE_DIR}/data/cube.ply --json)
  set_tests_properties(imc_mesh_cli_info PROPERTIES PASS_REGULAR_EXPRESSION
    "\"vertices\":8,\"faces\":12,\"edges\":18,\"border_loops\":0,\"sharp_edges\":12,\"validate\":\"ok\",\"hash\":\"[0-9a-f]+\",\"merged_vertices\":16")
  add_test(NAME imc_mesh_cli_malformed
           COMMAND imc-mesh info ${CMAKE_CURRENT_SOURCE_DIR}/data/broken.obj)
  set_tests_properties(imc_mesh_cli_malformed PROPERTIES PASS_REGULAR_EXPRESSION
    "broken.obj:5: face index 4 out of range \\(3 vertices\\)")
  add_test(NAME imc_mesh_cli_primitive
           COMMAND imc-mesh primitive sphere --edge-length 0.04 --radius 0.3)
  set_tests_properties(imc_mesh_cli_primitive PROPERTIES PASS_REGULAR_EXPRESSION
    "vertices: [0-9]+\nfaces: [0-9]+\n.*validate: ok\nhash: [0-9a-f]+")
  add_test(NAME imc_mesh_cli_simplify
           COMMAND imc-mesh simplify ${CMAKE_CURRENT_SOURCE_DIR}/data/cube.ply
                   ${CMAKE_CURRENT_BINARY_DIR}/cube_simplified.ply --faces 12 --json)
  set_tests_properties(imc_mesh_cli_simplify PROPERTIES PASS_REGULAR_EXPRESSION
    "\"metric\":\"quadric\\+color\",\"faces_before\":12,\"target_faces\":12,\"target_reached\":true")
  add_test(NAME imc_mesh_cli_simplify_refused
           COMMAND imc-mesh simplify missing.ply out.ply --faces 0)
  set_tests_properties(imc_mesh_cli_simplify_refused PROPERTIES PASS_REGULAR_EXPRESSION
    "imc-mesh: give --faces N \\(at least 1\\) or --ratio R")
endif()
add_subdirectory(commands)

# Another reader opens IMC's PLY with its colours (scripts/check_imc_ply: Assimp's
# `assimp info` and an ascii re-export); skipped when assimp-utils is not installed.
add_test(NAME imc_ply_assimp
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_imc_ply ${CMAKE_CURRENT_SOURCE_DIR}/data/imc_blob.ply)
set_tests_properties(imc_ply_assimp PROPERTIES SKIP_RETURN_CODE 77)
