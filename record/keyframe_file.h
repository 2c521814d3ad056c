// Keyframe files of a session directory (docs/command_log_format.md §5): one Scene
// snapshot (canonical bytes) at a sequence number with its hash, written whole (tmp +
// rename) by the master's keyframe thread, off the command path. A resume restores the
// newest one the command log agrees with and applies the log's tail. The chunk
// container of captures and command logs (magic "IMC-KEYF", version 1): chunk 0 "SNAP"
// (u64 seq, u64 hash, scene bytes), chunk 1 "END." (u64 seq, u64 hash). Plain values.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "base/error.h"
#include "record/chunk_file.h"
#include "record/command_log.h"

namespace imc::record {

inline constexpr Magic kKeyframeMagic = {'I', 'M', 'C', '-', 'K', 'E', 'Y', 'F'};
inline constexpr std::uint32_t kKeyframeVersion = 1;

[[nodiscard]] Bytes encode_keyframe_file(const Keyframe& keyframe);
// Errors name the chunk and offset: "keyframe chunk 1 at offset 40: bad checksum: ...".
[[nodiscard]] base::Result<Keyframe> read_keyframe_file(std::span<const std::uint8_t> file);

// "keyframe-<seq, 12 digits>.snap": names sort by sequence number.
[[nodiscard]] std::string keyframe_file_name(std::uint64_t seq);

}  // namespace imc::record
