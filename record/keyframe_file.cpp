#include "record/keyframe_file.h"

#include <cstdio>
#include <optional>

#include "protocol/bytes.h"

namespace imc::record {

namespace {
constexpr std::uint32_t kSnapChunk = chunk_type("SNAP");
}

Bytes encode_keyframe_file(const Keyframe& k) {
  ChunkWriter w(kKeyframeMagic, kKeyframeVersion);
  Bytes payload;
  protocol::put_u64(payload, k.seq);
  protocol::put_u64(payload, k.hash);
  payload.insert(payload.end(), k.scene.begin(), k.scene.end());
  w.add(kSnapChunk, payload);
  Bytes end;
  protocol::put_u64(end, k.seq);
  protocol::put_u64(end, k.hash);
  w.add(kEndChunk, end);
  return w.take_bytes();
}

base::Result<Keyframe> read_keyframe_file(std::span<const std::uint8_t> file) {
  ChunkReader chunks(file, kKeyframeMagic, kKeyframeVersion, "keyframe");
  std::optional<Keyframe> k;
  for (std::uint32_t want : {kSnapChunk, kEndChunk}) {
    auto next = chunks.next();
    if (!next) return next.error();
    auto wrong = [&](std::uint32_t index, std::uint64_t at, std::string field, std::string expected,
                     std::string got) {
      return chunk_error("keyframe", index, at, base::ErrorKind::bad_value, std::move(field),
                         std::move(expected), std::move(got));
    };
    if (!next.value()) {
      return chunk_error("keyframe", chunks.chunks_read(), chunks.offset(),
                         base::ErrorKind::truncated_header, "chunk header",
                         std::to_string(kChunkHeaderBytes), "0");
    }
    const Chunk& c = *next.value();
    if (c.type != want)
      return wrong(c.index, c.offset, "type", chunk_type_name(want), chunk_type_name(c.type));
    if (c.payload.size() < 16 || (want == kEndChunk && c.payload.size() != 16))
      return wrong(c.index, c.offset, "payload size", want == kEndChunk ? "16" : "16 or more",
                   std::to_string(c.payload.size()));
    const std::uint64_t seq = protocol::load_u64(c.payload.data());
    const std::uint64_t hash = protocol::load_u64(c.payload.data() + 8);
    if (want == kSnapChunk) {
      k = Keyframe{seq, hash, Bytes(c.payload.begin() + 16, c.payload.end())};
    } else if (seq != k->seq || hash != k->hash) {
      return wrong(c.index, c.offset, "end",
                   std::to_string(k->seq) + " " + protocol::hex64(k->hash),
                   std::to_string(seq) + " " + protocol::hex64(hash));
    }
  }
  if (chunks.offset() != file.size()) {
    return base::Error{base::ErrorKind::trailing_bytes,
                       "keyframe",
                       base::at_offset(chunks.offset()),
                       "end chunk",
                       "",
                       std::to_string(file.size() - chunks.offset())};
  }
  return std::move(*k);
}

std::string keyframe_file_name(std::uint64_t seq) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "keyframe-%012llu.snap", static_cast<unsigned long long>(seq));
  return buf;
}

}  // namespace imc::record
