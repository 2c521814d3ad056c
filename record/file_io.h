// Whole-file reading and writing for captures and command logs, at the edge of the
// replay library (the codecs themselves own no I/O). A read is bounded by max_bytes so
// a wrong path (a device, a huge file) cannot make it allocate without bound.
// Errors name the path and the reason. Single-threaded; not on the replicated path.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "base/error.h"
#include "record/chunk_file.h"

namespace imc::record {

inline constexpr std::uint64_t kMaxFileBytes = 1ull << 30;

// Errors (kind io, over_limit for a file above max_bytes) read "<path>: <what failed>:
// <the system's reason>", e.g. "a.capture: cannot open: No such file or directory".
[[nodiscard]] base::Result<Bytes> read_file(const std::string& path,
                                            std::uint64_t max_bytes = kMaxFileBytes);
// Writes to path + ".tmp" and renames, so a reader never sees half a file.
[[nodiscard]] base::Status write_file(const std::string& path, std::span<const std::uint8_t> bytes);

}  // namespace imc::record
