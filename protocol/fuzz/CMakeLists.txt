# libFuzzer targets for the protocol codecs: imc-fuzz-<name> from protocol/fuzz/<name>_fuzz.cpp,
# built only with a clang that links -fsanitize=fuzzer; each runs under ctest for
# $IMC_FUZZ_SECONDS (default 10) on seeds written by imc-fuzz-seeds from real messages.
# Works inside the IMC build (add_subdirectory(fuzz) from protocol/CMakeLists.txt) or
# standalone: cmake -S protocol/fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++
cmake_minimum_required(VERSION 3.20)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(imc_protocol_fuzz CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  find_package(ZLIB REQUIRED)
  find_path(IMC_FUZZ_XXHASH_INCLUDE xxhash.h REQUIRED)
  enable_testing()
endif()
get_filename_component(imc_fuzz_root ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(STATUS "protocol/fuzz: skipped (needs clang, have ${CMAKE_CXX_COMPILER_ID})")
  return()
endif()
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer,address,undefined")
set(CMAKE_REQUIRED_LINK_OPTIONS "-fsanitize=fuzzer,address,undefined")
check_cxx_source_compiles([[
#include <cstddef>
#include <cstdint>
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }
]] IMC_HAVE_LIBFUZZER)
unset(CMAKE_REQUIRED_FLAGS)
unset(CMAKE_REQUIRED_LINK_OPTIONS)
if(NOT IMC_HAVE_LIBFUZZER)
  message(STATUS "protocol/fuzz: skipped (clang cannot link -fsanitize=fuzzer; install libclang-rt-dev)")
  return()
endif()

set(imc_fuzz_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
file(GLOB imc_fuzz_codec_sources CONFIGURE_DEPENDS ${imc_fuzz_root}/base/*.cpp
     ${imc_fuzz_root}/protocol/*.cpp)
add_library(imc_protocol_fuzzlib STATIC ${imc_fuzz_codec_sources})
target_include_directories(imc_protocol_fuzzlib PUBLIC ${imc_fuzz_root})
if(IMC_FUZZ_XXHASH_INCLUDE)
  target_include_directories(imc_protocol_fuzzlib SYSTEM PUBLIC ${IMC_FUZZ_XXHASH_INCLUDE})
endif()
target_compile_definitions(imc_protocol_fuzzlib PUBLIC XXH_INLINE_ALL)
target_compile_options(imc_protocol_fuzzlib PUBLIC -g -O1 -ffp-contract=off ${imc_fuzz_sanitizers})
target_compile_options(imc_protocol_fuzzlib PRIVATE -fsanitize=fuzzer-no-link)
target_link_options(imc_protocol_fuzzlib PUBLIC ${imc_fuzz_sanitizers})
target_link_libraries(imc_protocol_fuzzlib PUBLIC ZLIB::ZLIB)
target_compile_features(imc_protocol_fuzzlib PUBLIC cxx_std_20)

add_executable(imc-fuzz-seeds ${CMAKE_CURRENT_SOURCE_DIR}/seed_corpus.cpp)
target_link_libraries(imc-fuzz-seeds PRIVATE imc_protocol_fuzzlib)
set(imc_fuzz_seed_dir ${CMAKE_CURRENT_BINARY_DIR}/seeds)
add_test(NAME protocol_fuzz_seeds COMMAND imc-fuzz-seeds ${imc_fuzz_seed_dir})
set_tests_properties(protocol_fuzz_seeds PROPERTIES FIXTURES_SETUP protocol_fuzz_seeds LABELS fuzz)

# One libFuzzer binary imc-fuzz-<name> per <dir>/<name>_fuzz.cpp, linked with `lib`, and
# its ctest <prefix>_fuzz_<name>, run on <seeds>/<name> once the fixture `fixture` wrote them.
function(imc_fuzz_targets dir lib seeds prefix fixture)
  file(GLOB sources CONFIGURE_DEPENDS ${dir}/*_fuzz.cpp)
  foreach(source ${sources})
    get_filename_component(name ${source} NAME_WE)
    string(REGEX REPLACE "_fuzz$" "" name ${name})
    string(REPLACE "_" "-" target_name ${name})
    add_executable(imc-fuzz-${target_name} ${source})
    target_compile_options(imc-fuzz-${target_name} PRIVATE -fsanitize=fuzzer)
    target_link_options(imc-fuzz-${target_name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(imc-fuzz-${target_name} PRIVATE ${lib})
    add_test(NAME ${prefix}_fuzz_${name}
             COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:imc-fuzz-${target_name}>
                     -DSEEDS=${seeds}/${name} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work/${name}
                     -P ${imc_fuzz_root}/protocol/fuzz/run_fuzzer.cmake)
    set_tests_properties(${prefix}_fuzz_${name} PROPERTIES FIXTURES_REQUIRED ${fixture}
                         LABELS fuzz TIMEOUT 600)
  endforeach()
endfunction()

imc_fuzz_targets(${CMAKE_CURRENT_SOURCE_DIR} imc_protocol_fuzzlib ${imc_fuzz_seed_dir} protocol
                 protocol_fuzz_seeds)

# The file readers' targets (PLY, OBJ, IMC PLY, capture, command log, config) build in the
# same tree, on the same sanitizers.
add_subdirectory(${imc_fuzz_root}/tests/fuzz ${CMAKE_CURRENT_BINARY_DIR}/files)
