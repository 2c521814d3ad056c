#include "protocol/snapshot_blob.h"

#include <algorithm>
#include <cstring>
#include <string>
#include <utility>

#include "protocol/bytes.h"
#include "protocol/zlib_codec.h"

namespace imc::protocol {

using base::ErrorKind;

namespace {

struct Range {
  std::size_t begin = 0, end = 0;
};

// The sections [begin, end) the cuts make of n raw bytes.
std::vector<Range> sections(std::size_t n, std::span<const std::size_t> cuts) {
  std::vector<Range> out;
  std::size_t at = 0;
  for (std::size_t c : cuts) {
    if (c <= at || c >= n) continue;
    out.push_back({at, c});
    at = c;
  }
  if (n > at) out.push_back({at, n});
  return out;
}

// Calls f(section index, piece index, raw piece) for every segment, in blob order.
template <class F>
void for_each_piece(std::span<const std::uint8_t> raw, std::span<const std::size_t> cuts,
                    std::size_t segment_bytes, F&& f) {
  const std::vector<Range> secs = sections(raw.size(), cuts);
  for (std::size_t p = 0; p < secs.size(); ++p) {
    std::size_t k = 0;
    for (std::size_t b = secs[p].begin; b < secs[p].end; b += segment_bytes, ++k) {
      f(p, k, raw.subspan(b, std::min(segment_bytes, secs[p].end - b)));
    }
  }
}

// Deflates one piece; keeps it stored when deflate saves less than 1/8.
std::uint8_t encode_piece(std::span<const std::uint8_t> raw, int level,
                          std::vector<std::uint8_t>& data) {
  data = deflate_stream(raw, level, ZlibWrap::raw);
  if (data.empty() || data.size() >= raw.size() - raw.size() / 8) {
    data.assign(raw.begin(), raw.end());
    return kSegmentStored;
  }
  return kSegmentZlib;
}

struct Piece {
  std::uint8_t method;
  std::size_t raw_size;
  std::span<const std::uint8_t> data;
};

std::vector<std::uint8_t> assemble(const SnapshotContents& s, const std::vector<Piece>& pieces) {
  std::size_t data_bytes = kSnapshotSegmentEntryBytes * pieces.size();
  for (const Piece& p : pieces) data_bytes += p.data.size();
  std::vector<std::uint8_t> out(kSnapshotMagic, kSnapshotMagic + 4);
  out.reserve(kSnapshotHeaderBytes + data_bytes);
  put_u16(out, kSnapshotVersion);
  put_u16(out, 0);  // flags, none defined
  put_u64(out, s.seq);
  put_u64(out, s.state_hash);
  put_u64(out, s.raw.size());
  put_u64(out, data_bytes);
  put_u32(out, static_cast<std::uint32_t>(pieces.size()));
  for (const Piece& p : pieces) {
    put_u32(out, static_cast<std::uint32_t>(p.raw_size));
    put_u32(out, static_cast<std::uint32_t>(p.data.size()));
    out.push_back(p.method);
  }
  for (const Piece& p : pieces) out.insert(out.end(), p.data.begin(), p.data.end());
  return out;
}

}  // namespace

std::vector<std::uint8_t> encode_snapshot(const SnapshotContents& s, int zlib_level,
                                          std::span<const std::size_t> cuts) {
  std::vector<std::vector<std::uint8_t>> datas;
  std::vector<Piece> pieces;
  for_each_piece(s.raw, cuts, kSnapshotSegmentBytes,
                 [&](std::size_t, std::size_t, std::span<const std::uint8_t> r) {
                   datas.emplace_back();
                   pieces.push_back({encode_piece(r, zlib_level, datas.back()), r.size(), {}});
                 });
  for (std::size_t i = 0; i < pieces.size(); ++i) pieces[i].data = datas[i];
  return assemble(s, pieces);
}

SnapshotEncoder::SnapshotEncoder(int zlib_level, std::size_t segment_bytes)
    : level_(zlib_level), segment_bytes_(std::max<std::size_t>(1, segment_bytes)) {}

std::vector<std::uint8_t> SnapshotEncoder::encode(const SnapshotContents& s,
                                                  std::span<const std::size_t> cuts) {
  std::vector<std::vector<Segment>> next;
  last_ = {};
  for_each_piece(s.raw, cuts, segment_bytes_,
                 [&](std::size_t p, std::size_t k, std::span<const std::uint8_t> r) {
                   if (next.size() <= p) next.resize(p + 1);
                   Segment* old =
                       p < parts_.size() && k < parts_[p].size() ? &parts_[p][k] : nullptr;
                   if (old != nullptr && old->raw.size() == r.size() &&
                       std::memcmp(old->raw.data(), r.data(), r.size()) == 0) {
                     next[p].push_back(std::move(*old));
                     ++last_.segments_reused;
                     return;
                   }
                   Segment seg;
                   seg.raw.assign(r.begin(), r.end());
                   seg.method = encode_piece(r, level_, seg.data);
                   next[p].push_back(std::move(seg));
                   ++last_.segments_encoded;
                 });
  parts_ = std::move(next);
  std::vector<Piece> pieces;
  for (const auto& part : parts_) {
    for (const Segment& seg : part) pieces.push_back({seg.method, seg.raw.size(), seg.data});
  }
  return assemble(s, pieces);
}

base::Result<SnapshotContents> decode_snapshot(std::span<const std::uint8_t> blob,
                                               const Limits& limits, const SnapshotHasher& hasher) {
  SnapshotContents s;
  const base::Status st = decode_snapshot_into(blob, limits, s, hasher);
  if (!st.ok()) return st.error();
  return s;
}

base::Status decode_snapshot_into(std::span<const std::uint8_t> blob, const Limits& limits,
                                  SnapshotContents& s, const SnapshotHasher& hasher) {
  auto err = [](base::ErrorKind k, std::uint64_t at, std::string field, std::string expected,
                std::string got) {
    return base::Error{
        k, "snapshot", base::at_offset(at), std::move(field), std::move(expected), std::move(got)};
  };
  if (blob.size() < kSnapshotHeaderBytes) {
    return err(ErrorKind::truncated_header, 0, "header", std::to_string(kSnapshotHeaderBytes),
               std::to_string(blob.size()));
  }
  const std::uint8_t* p = blob.data();
  for (int i = 0; i < 4; ++i) {
    if (p[i] != kSnapshotMagic[i]) {
      return err(ErrorKind::bad_value, 0, "magic", hex64(load_u32(kSnapshotMagic)),
                 hex64(load_u32(p)));
    }
  }
  const std::uint16_t version = load_u16(p + 4);
  if (version != kSnapshotVersion) {
    return err(ErrorKind::bad_version, 4, "version", std::to_string(kSnapshotVersion),
               std::to_string(version));
  }
  const std::uint16_t flags = load_u16(p + 6);
  if (flags != 0) return err(ErrorKind::bad_value, 6, "flags", "0", std::to_string(flags));
  s.seq = load_u64(p + 8);
  s.state_hash = load_u64(p + 16);
  const std::uint64_t raw_size = load_u64(p + 24);
  const std::uint64_t data_size = load_u64(p + 32);
  const std::uint32_t count = load_u32(p + 40);
  if (raw_size > limits.max_decompressed_bytes) {
    return err(ErrorKind::over_limit, 24, "raw size", std::to_string(limits.max_decompressed_bytes),
               std::to_string(raw_size));
  }
  const std::uint64_t data_present = blob.size() - kSnapshotHeaderBytes;
  if (data_size != data_present) {
    return err(ErrorKind::size_mismatch, 32, "compressed size", std::to_string(data_size),
               std::to_string(data_present));
  }
  const std::uint64_t table_bytes = std::uint64_t{kSnapshotSegmentEntryBytes} * count;
  if (table_bytes > data_present) {
    return err(ErrorKind::truncated_body, kSnapshotHeaderBytes, "segment table",
               std::to_string(table_bytes), std::to_string(data_present));
  }
  // Every size is checked against the bytes present before the raw bytes are allocated.
  std::uint64_t raw_sum = 0, data_sum = 0;
  for (std::uint32_t i = 0; i < count; ++i) {
    const std::size_t at = kSnapshotHeaderBytes + kSnapshotSegmentEntryBytes * i;
    const std::uint64_t raw = load_u32(p + at), data = load_u32(p + at + 4);
    const std::uint8_t method = p[at + 8];
    auto name = [i] { return "segment " + std::to_string(i); };
    if (method != kSegmentStored && method != kSegmentZlib) {
      return err(ErrorKind::bad_value, at + 8, name() + " method", "0 (stored) or 1 (zlib)",
                 std::to_string(method));
    }
    if (method == kSegmentStored && raw != data) {
      return err(ErrorKind::size_mismatch, at, name() + " stored size", std::to_string(raw),
                 std::to_string(data));
    }
    if (method == kSegmentZlib && raw > kZlibMaxRatio * data) {
      return err(ErrorKind::bad_value, at, name() + " raw size",
                 "at most " + std::to_string(kZlibMaxRatio) + " x its " + std::to_string(data) +
                     " zlib bytes",
                 std::to_string(raw));
    }
    raw_sum += raw;
    data_sum += data;
  }
  if (raw_sum != raw_size) {
    return err(ErrorKind::size_mismatch, 24, "raw size", std::to_string(raw_size),
               "segments of " + std::to_string(raw_sum));
  }
  if (data_sum != data_present - table_bytes) {
    return err(ErrorKind::size_mismatch, kSnapshotHeaderBytes, "segment data size",
               std::to_string(data_sum), std::to_string(data_present - table_bytes));
  }
  s.raw.resize(static_cast<std::size_t>(raw_size));
  std::size_t in = kSnapshotHeaderBytes + static_cast<std::size_t>(table_bytes);
  std::size_t out = 0;
  for (std::uint32_t i = 0; i < count; ++i) {
    const std::size_t at = kSnapshotHeaderBytes + kSnapshotSegmentEntryBytes * i;
    const std::size_t raw = load_u32(p + at), data = load_u32(p + at + 4);
    if (p[at + 8] == kSegmentStored) {
      if (raw != 0) std::memcpy(s.raw.data() + out, p + in, raw);
    } else {
      const base::Status st =
          inflate_into(blob.subspan(in, data), std::span<std::uint8_t>(s.raw.data() + out, raw),
                       ZlibSite{"snapshot", in, "segment " + std::to_string(i)}, ZlibWrap::raw);
      if (!st.ok()) return st.error();
    }
    in += data;
    out += raw;
  }
  if (hasher) {
    const std::uint64_t computed = hasher(s.raw);
    if (computed != s.state_hash) {
      return err(ErrorKind::bad_hash, 16, "state hash", hex64(s.state_hash), hex64(computed));
    }
  }
  return base::Ok{};
}

}  // namespace imc::protocol
