# Cross build for 64-bit Windows with Debian's mingw-w64 (the determinism matrix,
# DESIGN.md §4 rule 6). Use with -DIMC_CORE_ONLY=ON and -DIMC_HEADER_SHIM=<dir> (see
# scripts/matrix, which creates the shim). Programs link libgcc, libstdc++ and
# winpthread statically, so wine64 runs them without any mingw DLL on its path.
set(CMAKE_SYSTEM_NAME Windows)
set(CMAKE_SYSTEM_PROCESSOR x86_64)

set(IMC_MINGW_PREFIX x86_64-w64-mingw32)
# The posix thread model variant implements std::mutex/std::thread; the core uses
# neither, but the posix one is what Debian users get by default too.
find_program(CMAKE_C_COMPILER NAMES ${IMC_MINGW_PREFIX}-gcc-posix ${IMC_MINGW_PREFIX}-gcc REQUIRED)
find_program(CMAKE_CXX_COMPILER NAMES ${IMC_MINGW_PREFIX}-g++-posix ${IMC_MINGW_PREFIX}-g++ REQUIRED)
find_program(CMAKE_RC_COMPILER NAMES ${IMC_MINGW_PREFIX}-windres)

set(CMAKE_FIND_ROOT_PATH /usr/${IMC_MINGW_PREFIX})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# libz-mingw-w64-dev ships both libz.a and libz.dll.a: take the static one.
set(ZLIB_USE_STATIC_LIBS ON)
set(CMAKE_EXE_LINKER_FLAGS_INIT "-static -static-libgcc -static-libstdc++")
# Tests and try_run go through wine (Debian keeps the loader off PATH).
find_program(IMC_WINE64 NAMES wine64 PATHS /usr/lib/wine NO_DEFAULT_PATH)
find_program(IMC_WINE64 NAMES wine64)
if(IMC_WINE64)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${IMC_WINE64})
endif()
