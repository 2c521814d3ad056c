# imc_record: the files several layers write or read: the chunk container, captures,
# command logs, file I/O, civil time, the lockstep stream of a capture, the session
# files imc-master writes. Pure (zlib, xxHash; no Boost, spdlog or sockets).
imc_glob(record_sources ${CMAKE_CURRENT_SOURCE_DIR})
imc_library(imc_record SOURCES ${record_sources} PUBLIC_DEPS imc_protocol
            PRIVATE_DEPS ZLIB::ZLIB imc::xxhash)
