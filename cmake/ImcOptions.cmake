# Build options and the compiler flags of the replicated path.
#
# Determinism (DESIGN.md §4 rule 3): every target compiles with -ffp-contract=off and
# never with -ffast-math / -Ofast. Those flags are attached to the targets by
# imc_apply_flags() below, so no preset or cache variable can drop them, and any
# attempt to sneak fast-math in through CMAKE_CXX_FLAGS* stops the configure.

option(IMC_HEADLESS  "Build without render/, GUI and audio (automatic when GL/GLFW/OpenAL are missing)" OFF)
option(IMC_CORE_ONLY "Build only the replicated core: no Boost, no spdlog, no GL (for cross builds)" OFF)
option(IMC_WERROR    "Treat warnings as errors" OFF)
option(IMC_BUILD_TESTS "Build the doctest suites" ON)
option(IMC_BUILD_BENCH "Build the Google Benchmark programs in bench/" ON)
option(IMC_SANITIZE  "Build with AddressSanitizer and UBSan" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(IMC_CORE_ONLY)
  set(IMC_HEADLESS ON CACHE BOOL "" FORCE)
endif()

foreach(var CMAKE_CXX_FLAGS CMAKE_CXX_FLAGS_RELEASE CMAKE_CXX_FLAGS_DEBUG
            CMAKE_CXX_FLAGS_RELWITHDEBINFO CMAKE_CXX_FLAGS_MINSIZEREL
            CMAKE_C_FLAGS CMAKE_C_FLAGS_RELEASE)
  if("${${var}}" MATCHES "-ffast-math|-Ofast|-ffp-contract=fast|-funsafe-math-optimizations|-fassociative-math")
    message(FATAL_ERROR "${var}='${${var}}' breaks determinism (DESIGN.md §4 rule 3); remove it")
  endif()
endforeach()

# x86-64 and the mingw-w64 target use SSE2 arithmetic, so there is no x87 excess
# precision; -ffp-contract=off forbids fused multiply-add on every target.
set(IMC_FP_FLAGS -ffp-contract=off -fno-fast-math)
set(IMC_WARNING_FLAGS -Wall -Wextra -Wpedantic)
if(IMC_WERROR)
  list(APPEND IMC_WARNING_FLAGS -Werror)
endif()

set(IMC_SANITIZER_FLAGS)
if(IMC_SANITIZE)
  set(IMC_SANITIZER_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
endif()

# Attach the project's flags to one target. Called by every imc_* helper.
function(imc_apply_flags target)
  target_compile_options(${target} PRIVATE ${IMC_FP_FLAGS} ${IMC_WARNING_FLAGS} ${IMC_SANITIZER_FLAGS})
  if(IMC_SANITIZER_FLAGS)
    target_link_options(${target} PRIVATE ${IMC_SANITIZER_FLAGS})
  endif()
  target_compile_features(${target} PUBLIC cxx_std_20)
endfunction()
