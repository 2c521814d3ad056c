#include "record/chunk_file.h"

#include <cstring>

#include <xxhash.h>
#include <zlib.h>

#include "protocol/bytes.h"

namespace imc::record {

using base::ErrorKind;

namespace {

constexpr int kCompressionLevel = 6;

// XXH3-64 of the payload seeded with XXH3-64 of header bytes 0..15 (docs §2.2).
std::uint64_t chunk_checksum(const std::uint8_t* header16, std::span<const std::uint8_t> stored) {
  const std::uint64_t seed = XXH3_64bits(header16, 16);
  return XXH3_64bits_withSeed(stored.data(), stored.size(), seed);
}

std::string quoted_ascii(std::span<const std::uint8_t> b) {
  static const char* kHex = "0123456789abcdef";
  std::string s = "\"";
  for (std::uint8_t c : b) {
    if (c >= 0x20 && c < 0x7f && c != '"' && c != '\\') {
      s += static_cast<char>(c);
    } else {
      s += "\\x";
      s += kHex[c >> 4];
      s += kHex[c & 15];
    }
  }
  return s + "\"";
}

base::Error file_error(const std::string& what, std::uint64_t offset, ErrorKind kind,
                       std::string field, std::string expected, std::string got) {
  return base::Error{
      kind, what, base::at_offset(offset), std::move(field), std::move(expected), std::move(got)};
}

}  // namespace

std::string chunk_type_name(std::uint32_t type) {
  std::uint8_t b[4] = {static_cast<std::uint8_t>(type), static_cast<std::uint8_t>(type >> 8),
                       static_cast<std::uint8_t>(type >> 16),
                       static_cast<std::uint8_t>(type >> 24)};
  return quoted_ascii(b);
}

base::Error chunk_error(const std::string& what, std::uint32_t index, std::uint64_t offset,
                        ErrorKind kind, std::string field, std::string expected, std::string got) {
  return file_error(what + " chunk " + std::to_string(index), offset, kind, std::move(field),
                    std::move(expected), std::move(got));
}

base::Error nested_error(const base::Error& inner, std::string context, const std::string& part) {
  if (!inner.detail().empty()) {
    return base::Error{inner.kind(), std::move(context), inner.where(),
                       part + ": " + inner.detail()};
  }
  return base::Error{inner.kind(),     std::move(context),
                     inner.where(),    part + " " + inner.field(),
                     inner.expected(), inner.got()};
}

CountedBatch::CountedBatch(std::uint32_t type, std::uint32_t per_chunk)
    : type_(type), per_chunk_(per_chunk ? per_chunk : 1) {
  protocol::put_u32(pending_, 0);  // the record count, patched in flush()
}

bool CountedBatch::added(ChunkWriter& out) {
  if (++count_ < per_chunk_) return false;
  return flush(out);
}

bool CountedBatch::flush(ChunkWriter& out) {
  if (count_ == 0) return false;
  for (int i = 0; i < 4; ++i) pending_[i] = static_cast<std::uint8_t>(count_ >> (8 * i));
  out.add(type_, pending_);
  pending_.clear();
  protocol::put_u32(pending_, 0);
  count_ = 0;
  return true;
}

ChunkWriter::ChunkWriter(const Magic& magic, std::uint32_t version) {
  out_.insert(out_.end(), magic.begin(), magic.end());
  protocol::put_u32(out_, version);
  protocol::put_u32(out_, 0);  // flags
}

ChunkWriter ChunkWriter::continuing(std::uint32_t chunks, std::uint64_t bytes) {
  ChunkWriter w;
  w.next_index_ = chunks;
  w.written_ = bytes;
  return w;
}

void ChunkWriter::add(std::uint32_t type, std::span<const std::uint8_t> payload) {
  uLongf stored_size = compressBound(static_cast<uLong>(payload.size()));
  Bytes stored(stored_size);
  // compress2 only fails on a too-small buffer or bad level; both are impossible here.
  compress2(stored.data(), &stored_size, payload.data(), static_cast<uLong>(payload.size()),
            kCompressionLevel);
  stored.resize(stored_size);

  const std::size_t at = out_.size();
  protocol::put_u32(out_, type);
  protocol::put_u32(out_, next_index_++);
  protocol::put_u32(out_, static_cast<std::uint32_t>(stored.size()));
  protocol::put_u32(out_, static_cast<std::uint32_t>(payload.size()));
  protocol::put_u64(out_, chunk_checksum(out_.data() + at, stored));
  out_.insert(out_.end(), stored.begin(), stored.end());
}

Bytes ChunkWriter::take_bytes() {
  Bytes b = std::move(out_);
  out_.clear();
  written_ += b.size();
  return b;
}

ChunkReader::ChunkReader(std::span<const std::uint8_t> file, const Magic& magic,
                         std::uint32_t version, std::string what, std::uint32_t oldest_version)
    : file_(file),
      magic_(magic),
      version_(version),
      oldest_version_(oldest_version ? oldest_version : version),
      what_(std::move(what)) {}

base::Error ChunkReader::fail(base::Error e) {
  error_ = e;
  return e;
}

base::Status ChunkReader::open() {
  if (file_.size() < kFileHeaderBytes) {
    return fail(file_error(what_, 0, ErrorKind::truncated_header, "file header",
                           std::to_string(kFileHeaderBytes), std::to_string(file_.size())));
  }
  if (std::memcmp(file_.data(), magic_.data(), magic_.size()) != 0) {
    const std::span<const std::uint8_t> want(reinterpret_cast<const std::uint8_t*>(magic_.data()),
                                             magic_.size());
    return fail(file_error(what_, 0, ErrorKind::bad_value, "magic", quoted_ascii(want),
                           quoted_ascii(file_.first(8))));
  }
  const std::uint32_t version = protocol::load_u32(file_.data() + 8);
  if (version < oldest_version_ || version > version_) {
    const std::string want = oldest_version_ == version_ ? std::to_string(version_)
                                                         : std::to_string(oldest_version_) + ".." +
                                                               std::to_string(version_);
    return fail(
        file_error(what_, 8, ErrorKind::bad_version, "version", want, std::to_string(version)));
  }
  file_version_ = version;
  const std::uint32_t flags = protocol::load_u32(file_.data() + 12);
  if (flags != 0) {
    return fail(file_error(what_, 12, ErrorKind::bad_value, "flags", "0", std::to_string(flags)));
  }
  pos_ = kFileHeaderBytes;
  return base::Ok{};
}

base::Result<std::optional<Chunk>> ChunkReader::next() {
  if (error_) return *error_;
  if (pos_ == 0) {
    if (auto s = open(); !s) return s.error();
  }
  const std::size_t left = file_.size() - pos_;
  if (left == 0) return std::optional<Chunk>{};
  auto err = [&](ErrorKind kind, std::string field, std::string expected, std::string got) {
    return fail(chunk_error(what_, index_, pos_, kind, std::move(field), std::move(expected),
                            std::move(got)));
  };
  if (left < kChunkHeaderBytes) {
    return err(ErrorKind::truncated_header, "chunk header", std::to_string(kChunkHeaderBytes),
               std::to_string(left));
  }
  const std::uint8_t* h = file_.data() + pos_;
  Chunk chunk;
  chunk.type = protocol::load_u32(h);
  chunk.index = protocol::load_u32(h + 4);
  chunk.offset = pos_;
  const std::uint32_t stored_size = protocol::load_u32(h + 8);
  const std::uint32_t raw_size = protocol::load_u32(h + 12);
  const std::uint64_t checksum = protocol::load_u64(h + 16);
  if (stored_size > kMaxChunkBytes) {
    return err(ErrorKind::over_limit, "stored size", std::to_string(kMaxChunkBytes),
               std::to_string(stored_size));
  }
  if (raw_size > kMaxChunkBytes) {
    return err(ErrorKind::over_limit, "raw size", std::to_string(kMaxChunkBytes),
               std::to_string(raw_size));
  }
  if (left - kChunkHeaderBytes < stored_size) {
    return err(ErrorKind::truncated_body, "payload", std::to_string(stored_size),
               std::to_string(left - kChunkHeaderBytes));
  }
  const auto stored = file_.subspan(pos_ + kChunkHeaderBytes, stored_size);
  const std::uint64_t computed = chunk_checksum(h, stored);
  if (computed != checksum) {
    return err(ErrorKind::bad_checksum, "checksum", protocol::hex64(checksum),
               protocol::hex64(computed));
  }
  if (chunk.index != index_) {
    return err(ErrorKind::bad_value, "index", std::to_string(index_), std::to_string(chunk.index));
  }

  chunk.payload.resize(raw_size);
  std::uint8_t empty_sink = 0;  // zlib refuses a null output pointer even for 0 bytes
  z_stream zs{};
  if (inflateInit(&zs) != Z_OK) {
    return err(ErrorKind::corrupt_zlib, "payload", "", "inflateInit failed");
  }
  zs.next_in = const_cast<Bytef*>(stored.data());
  zs.avail_in = stored_size;
  zs.next_out = raw_size ? chunk.payload.data() : &empty_sink;
  zs.avail_out = raw_size;
  int rc = inflate(&zs, Z_FINISH);
  const std::string zmsg = zs.msg ? zs.msg : "";
  const std::uint64_t produced = zs.total_out;
  const std::uint32_t unread = zs.avail_in;
  const std::uint32_t out_left = zs.avail_out;
  inflateEnd(&zs);
  if (rc == Z_BUF_ERROR && out_left == 0) {
    return err(ErrorKind::size_mismatch, "raw size", std::to_string(raw_size),
               "more than " + std::to_string(raw_size));
  }
  if (rc != Z_STREAM_END) {
    return err(ErrorKind::corrupt_zlib, "payload", "",
               zmsg.empty()
                   ? (rc == Z_BUF_ERROR ? "incomplete stream" : "error " + std::to_string(rc))
                   : zmsg);
  }
  if (produced != raw_size) {
    return err(ErrorKind::size_mismatch, "raw size", std::to_string(raw_size),
               std::to_string(produced));
  }
  if (unread != 0) {
    return err(ErrorKind::trailing_bytes, "zlib stream", "", std::to_string(unread));
  }
  pos_ += kChunkHeaderBytes + stored_size;
  ++index_;
  return std::optional<Chunk>{std::move(chunk)};
}

}  // namespace imc::record
