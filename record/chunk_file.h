// The chunked container shared by captures and command logs (docs/capture_format.md
// §2): a 16-byte file header (magic, version, flags) and chunks of zlib-compressed
// payload, each with its own header (type, index, sizes, XXH3-64 checksum), so a
// reader can stop at the last intact chunk and name the chunk and byte offset of the
// damage. Plain values and functions, single-threaded; not on the replicated path.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "base/error.h"

namespace imc::record {

using Bytes = std::vector<std::uint8_t>;

inline constexpr std::size_t kFileHeaderBytes = 16;  // magic[8], u32 version, u32 flags
inline constexpr std::size_t kChunkHeaderBytes =
    24;  // u32 type, u32 index, u32 stored, u32 raw, u64 checksum
inline constexpr std::uint32_t kMaxChunkBytes = 64u << 20;  // stored and raw payload bound

using Magic = std::array<char, 8>;

// Four ASCII characters, stored in file order ("EVTS" is the bytes E V T S).
constexpr std::uint32_t chunk_type(const char (&s)[5]) {
  return static_cast<std::uint32_t>(static_cast<std::uint8_t>(s[0])) |
         static_cast<std::uint32_t>(static_cast<std::uint8_t>(s[1])) << 8 |
         static_cast<std::uint32_t>(static_cast<std::uint8_t>(s[2])) << 16 |
         static_cast<std::uint32_t>(static_cast<std::uint8_t>(s[3])) << 24;
}
// Quoted for messages: "EVTS", with \xNN for bytes outside printable ASCII.
std::string chunk_type_name(std::uint32_t type);
// The last chunk of every file kind: its payload lets the reader check completeness.
inline constexpr std::uint32_t kEndChunk = chunk_type("END.");

struct Chunk {
  std::uint32_t type = 0;
  std::uint32_t index = 0;   // 0-based position in the file
  std::uint64_t offset = 0;  // byte offset of the chunk header in the file
  Bytes payload;             // decompressed
};

// Appends the file header, then one chunk per add(). Compression level is fixed (6)
// so the same content always gives the same bytes.
class ChunkWriter {
 public:
  ChunkWriter(const Magic& magic, std::uint32_t version);
  // A writer that continues a file already holding `chunks` intact chunks in `bytes`
  // bytes (imc-master --resume appends to its write-ahead log): no file header, the
  // next chunk has index `chunks`.
  [[nodiscard]] static ChunkWriter continuing(std::uint32_t chunks, std::uint64_t bytes);
  // Appends one chunk to bytes(); take_bytes() hands the accumulated bytes to a
  // caller that streams them to a file and clears the buffer.
  void add(std::uint32_t type, std::span<const std::uint8_t> payload);
  [[nodiscard]] const Bytes& bytes() const { return out_; }
  Bytes take_bytes();
  [[nodiscard]] std::uint32_t chunks() const { return next_index_; }
  [[nodiscard]] std::uint64_t bytes_written() const { return written_ + out_.size(); }

 private:
  Bytes out_;
  std::uint64_t written_ = 0;  // bytes already taken
  std::uint32_t next_index_ = 0;
  ChunkWriter() = default;
};

// The count-prefixed batch chunks of both formats (capture EVTS, command log CMDS):
// payload = u32 record count, then the records. Records are appended to records()
// and counted with added(), which writes the chunk once it holds `per_chunk` of them;
// flush() writes a partial one (before a keyframe or the end chunk). No chunk is
// written for an empty batch.
class CountedBatch {
 public:
  CountedBatch(std::uint32_t type, std::uint32_t per_chunk);
  // The pending payload: append one record's bytes, then call added().
  [[nodiscard]] Bytes& records() { return pending_; }
  // Counts the record just appended; true when that filled and wrote the chunk.
  bool added(ChunkWriter& out);
  // Writes the pending records as one chunk; true when there were any.
  bool flush(ChunkWriter& out);

 private:
  std::uint32_t type_;
  std::uint32_t per_chunk_;
  Bytes pending_;
  std::uint32_t count_ = 0;
};

// Reads a whole file image chunk by chunk. `what` ("capture", "command log") starts
// every message: "capture chunk 3 at offset 1234: bad checksum: stored 0x..., computed 0x...".
class ChunkReader {
 public:
  // Files of versions oldest_version..version are read (0: only `version`).
  ChunkReader(std::span<const std::uint8_t> file, const Magic& magic, std::uint32_t version,
              std::string what, std::uint32_t oldest_version = 0);
  // Checks the file header (magic, version, flags).
  [[nodiscard]] base::Status open();
  // The next intact chunk, nullopt at the end of the file, or the error that stops the
  // read. After an error every later call returns the same error.
  [[nodiscard]] base::Result<std::optional<Chunk>> next();
  [[nodiscard]] std::uint64_t offset() const { return pos_; }
  [[nodiscard]] std::uint32_t chunks_read() const { return index_; }
  [[nodiscard]] const std::string& what() const { return what_; }
  // The file's version, once open() succeeded.
  [[nodiscard]] std::uint32_t file_version() const { return file_version_; }

 private:
  base::Error fail(base::Error e);

  std::span<const std::uint8_t> file_;
  Magic magic_;
  std::uint32_t version_;
  std::uint32_t oldest_version_;
  std::uint32_t file_version_ = 0;
  std::string what_;
  std::uint64_t pos_ = 0;
  std::uint32_t index_ = 0;
  std::optional<base::Error> error_;
};

// An error naming one chunk: context "<what> chunk <index>", offset = its header offset.
base::Error chunk_error(const std::string& what, std::uint32_t index, std::uint64_t offset,
                        base::ErrorKind kind, std::string field, std::string expected,
                        std::string got);

// The error of a record decoded inside a chunk payload (an operator command in a
// capture, an entry's command in a command log) as an error of that payload: its
// `context` ("capture chunk 2 payload"), the inner location (the decoder counted from
// the payload's start) and the inner parts, the field named as the record's `part`:
// "capture chunk 2 payload at offset 35: truncated body: need 1 bytes for command
// fixed, 0 left". A described inner error keeps its sentence ("...: command: <detail>").
base::Error nested_error(const base::Error& inner, std::string context, const std::string& part);

}  // namespace imc::record
