# libFuzzer targets for the file readers (issue 16 item 6): PLY, OBJ, IMC object PLY,
# capture, command log and config. Part of the fuzz build of protocol/fuzz (scripts/fuzz:
# clang, ASan + UBSan), which adds this directory; each runs under ctest for
# $IMC_FUZZ_SECONDS on seeds from the bundled files and from imc-fuzz-file-seeds.
file(GLOB imc_fuzz_file_sources CONFIGURE_DEPENDS ${imc_fuzz_root}/mesh/*.cpp
     ${imc_fuzz_root}/record/*.cpp ${imc_fuzz_root}/config/*.cpp)
add_library(imc_files_fuzzlib STATIC ${imc_fuzz_file_sources})
target_link_libraries(imc_files_fuzzlib PUBLIC imc_protocol_fuzzlib)
target_compile_options(imc_files_fuzzlib PRIVATE -fsanitize=fuzzer-no-link)

set(imc_file_seed_dir ${CMAKE_CURRENT_BINARY_DIR}/seeds)
# The bundled files as they are: meshes, configurations.
file(GLOB imc_seed_plys ${imc_fuzz_root}/tests/mesh/data/*.ply)
file(GLOB imc_seed_objs ${imc_fuzz_root}/tests/mesh/data/*.obj)
file(GLOB imc_seed_tomls ${imc_fuzz_root}/config/*.toml ${imc_fuzz_root}/captures/*.toml)
file(COPY ${imc_seed_plys} DESTINATION ${imc_file_seed_dir}/ply)
file(COPY ${imc_seed_plys} DESTINATION ${imc_file_seed_dir}/imc_ply)
file(COPY ${imc_seed_objs} DESTINATION ${imc_file_seed_dir}/obj)
file(COPY ${imc_seed_tomls} DESTINATION ${imc_file_seed_dir}/config)
# Small captures and command logs written by the real writers (the bundled captures are
# 250-670 KB, too long to mutate usefully).
add_executable(imc-fuzz-file-seeds ${CMAKE_CURRENT_SOURCE_DIR}/file_seeds.cpp)
target_link_libraries(imc-fuzz-file-seeds PRIVATE imc_files_fuzzlib)
add_test(NAME file_fuzz_seeds COMMAND imc-fuzz-file-seeds ${imc_file_seed_dir})
set_tests_properties(file_fuzz_seeds PROPERTIES FIXTURES_SETUP file_fuzz_seeds LABELS fuzz)

imc_fuzz_targets(${CMAKE_CURRENT_SOURCE_DIR} imc_files_fuzzlib ${imc_file_seed_dir} file
                 file_fuzz_seeds)
