# Every external dependency is a Debian package found here (scripts/deps installs them).
# No vendored copies, no FetchContent, no downloads.
#
# Result variables: IMC_HAVE_<NAME> for each optional part, imported targets imc::<name>.

find_package(PkgConfig QUIET)
find_package(ZLIB REQUIRED)

# Header-only dependencies are wrapped as INTERFACE targets so cross builds
# (IMC_CORE_ONLY with mingw-w64) can point them at a shim include folder.
set(IMC_HEADER_SHIM "" CACHE PATH "Folder holding links to header-only dependencies (cross builds)")

function(imc_header_target name header)
  add_library(imc_dep_${name} INTERFACE)
  add_library(imc::${name} ALIAS imc_dep_${name})
  if(IMC_HEADER_SHIM)
    target_include_directories(imc_dep_${name} SYSTEM INTERFACE ${IMC_HEADER_SHIM})
  else()
    find_path(IMC_${name}_INCLUDE ${header} REQUIRED)
    if(NOT IMC_${name}_INCLUDE STREQUAL "/usr/include")
      target_include_directories(imc_dep_${name} SYSTEM INTERFACE ${IMC_${name}_INCLUDE})
    endif()
  endif()
endfunction()

imc_header_target(glm glm/glm.hpp)
imc_header_target(xxhash xxhash.h)
target_compile_definitions(imc_dep_xxhash INTERFACE XXH_INLINE_ALL)
imc_header_target(doctest doctest/doctest.h)
imc_header_target(cli11 CLI/CLI.hpp)
imc_header_target(tomlplusplus toml++/toml.h)

set(IMC_HAVE_BOOST OFF)
set(IMC_HAVE_SPDLOG OFF)
set(IMC_HAVE_GL OFF)
set(IMC_HAVE_BENCHMARK OFF)

if(NOT IMC_CORE_ONLY)
  find_package(Threads REQUIRED)
  find_package(Boost 1.74 REQUIRED)          # Asio is header-only in Boost >= 1.69
  find_package(spdlog REQUIRED)
  set(IMC_HAVE_BOOST ON)
  set(IMC_HAVE_SPDLOG ON)
  # The session key ([network] key_file, protocol/net/session_key.h): libsodium-dev.
  set(IMC_HAVE_SODIUM OFF)
  if(PKG_CONFIG_FOUND)
    pkg_check_modules(SODIUM QUIET IMPORTED_TARGET libsodium)
    if(SODIUM_FOUND)
      set(IMC_HAVE_SODIUM ON)
    endif()
  endif()
  if(IMC_BUILD_BENCH)
    find_package(benchmark QUIET)
    if(benchmark_FOUND)
      set(IMC_HAVE_BENCHMARK ON)
    else()
      message(STATUS "Google Benchmark not found: bench/ is skipped")
    endif()
  endif()
endif()

if(NOT IMC_HEADLESS)
  find_package(OpenGL QUIET)
  find_package(glfw3 3.3 QUIET)
  find_package(OpenAL QUIET)
  pkg_check_modules(EPOXY QUIET IMPORTED_TARGET epoxy)
  pkg_check_modules(IMGUI QUIET IMPORTED_TARGET imgui)
  find_path(IMC_STB_INCLUDE stb_image_write.h PATH_SUFFIXES stb)
  if(glfw3_FOUND AND OpenAL_FOUND AND EPOXY_FOUND AND IMGUI_FOUND AND IMC_STB_INCLUDE)
    set(IMC_HAVE_GL ON)
    add_library(imc_dep_stb INTERFACE)
    add_library(imc::stb ALIAS imc_dep_stb)
    target_include_directories(imc_dep_stb SYSTEM INTERFACE ${IMC_STB_INCLUDE})
  else()
    message(STATUS "GL/GLFW/OpenAL/epoxy/imgui/stb not all found: building headless")
    set(IMC_HEADLESS ON CACHE BOOL "" FORCE)
  endif()
endif()

# NATS JetStream (docs/nats.md): the C client libnats (Debian libnats-dev), optional.
# Without it the build has no publish/ library: imc-master --publish and imc-replica
# --follow do not exist, and the NATS tests are skipped.
option(IMC_WITH_NATS "Build the session log on NATS JetStream when libnats is found" ON)
set(IMC_HAVE_NATS OFF)
if(IMC_WITH_NATS AND NOT IMC_CORE_ONLY)
  if(PkgConfig_FOUND)
    pkg_check_modules(NATS QUIET IMPORTED_TARGET libnats)
  endif()
  if(NATS_FOUND)
    add_library(imc::nats ALIAS PkgConfig::NATS)
    set(IMC_HAVE_NATS ON)
  else()
    find_library(IMC_NATS_LIBRARY nats)
    find_path(IMC_NATS_INCLUDE nats/nats.h)
    if(IMC_NATS_LIBRARY AND IMC_NATS_INCLUDE)
      add_library(imc_dep_nats INTERFACE)
      add_library(imc::nats ALIAS imc_dep_nats)
      target_link_libraries(imc_dep_nats INTERFACE ${IMC_NATS_LIBRARY})
      set(IMC_HAVE_NATS ON)
    else()
      message(STATUS "libnats not found: no session log on NATS JetStream (publish/ is skipped)")
    endif()
  endif()
endif()

message(STATUS "IMC: headless=${IMC_HEADLESS} core_only=${IMC_CORE_ONLY} boost=${IMC_HAVE_BOOST} "
               "spdlog=${IMC_HAVE_SPDLOG} gl=${IMC_HAVE_GL} benchmark=${IMC_HAVE_BENCHMARK} nats=${IMC_HAVE_NATS}")
