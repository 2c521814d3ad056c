# imc_mesh_commands: imc-mesh's subcommands (info, validate, hash, convert, remesh,
# primitive) and their report, over the mesh library; mesh/cli only parses the flags.
imc_glob(mesh_commands_sources ${CMAKE_CURRENT_SOURCE_DIR})
imc_library(imc_mesh_commands SOURCES ${mesh_commands_sources} PUBLIC_DEPS imc_mesh
            PRIVATE_DEPS imc_base)
