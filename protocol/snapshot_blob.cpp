#include "protocol/snapshot_blob.h"

#include <algorithm>
#include <cstring>
#include <string>
#include <utility>

#include "protocol/bytes.h"
#include "protocol/zlib_codec.h"

namespace imc::protocol {

namespace {

struct Range {
  std::size_t begin = 0, end = 0;
  std::span<const SnapshotColumn> columns;  // empty: opaque bytes
};

// The sections [begin, end) the cuts make of n raw bytes.
std::vector<Range> sections(std::size_t n, std::span<const SnapshotSection> given) {
  std::vector<Range> out;
  std::size_t at = 0;
  std::span<const SnapshotColumn> columns;
  for (const SnapshotSection& c : given) {
    if (c.begin == 0 && at == 0) columns = c.columns;
    if (c.begin <= at || c.begin >= n) continue;
    out.push_back({at, c.begin, columns});
    at = c.begin;
    columns = c.columns;
  }
  if (n > at) out.push_back({at, n, columns});
  return out;
}

std::vector<SnapshotSection> plain_sections(std::span<const std::size_t> cuts) {
  std::vector<SnapshotSection> out;
  out.reserve(cuts.size());
  for (std::size_t c : cuts) out.push_back({c, {}});
  return out;
}

// One segment to encode: its raw bytes and, when it holds whole records of a section
// with columns, the columns and the index of its first record in the section.
struct RawPiece {
  std::span<const std::uint8_t> raw;
  std::span<const SnapshotColumn> columns;
  std::uint32_t first_index = 0;
};

// Calls f(section index, piece index, piece) for every segment, in blob order. A
// section with columns is cut at whole records (segment_bytes rounded down to them).
template <class F>
void for_each_piece(std::span<const std::uint8_t> raw, std::span<const SnapshotSection> given,
                    std::size_t segment_bytes, F&& f) {
  const std::vector<Range> secs = sections(raw.size(), given);
  for (std::size_t p = 0; p < secs.size(); ++p) {
    const Range& sec = secs[p];
    const std::size_t record = record_bytes(sec.columns);
    const bool whole = record != 0 && (sec.end - sec.begin) % record == 0;
    const std::size_t step =
        whole ? std::max(record, segment_bytes / record * record) : segment_bytes;
    std::size_t k = 0;
    for (std::size_t b = sec.begin; b < sec.end; b += step, ++k) {
      RawPiece piece{raw.subspan(b, std::min(step, sec.end - b)), {}, 0};
      if (whole) {
        piece.columns = sec.columns;
        piece.first_index = static_cast<std::uint32_t>((b - sec.begin) / record);
      }
      f(p, k, piece);
    }
  }
}

// Deflates one piece (split into columns first when it has them); keeps it stored
// when deflate saves less than 1/8.
std::uint8_t encode_piece(const RawPiece& piece, int level, std::vector<std::uint8_t>& data) {
  const std::span<const std::uint8_t> raw = piece.raw;
  std::uint8_t method = kSegmentZlib;
  if (piece.columns.empty()) {
    data = deflate_stream(raw, level, ZlibWrap::raw);
  } else {
    std::vector<std::uint8_t> planes(raw.size());
    split_columns(raw, piece.columns, piece.first_index, planes.data());
    const std::vector<std::uint8_t> z = deflate_stream(planes, level, ZlibWrap::raw);
    data.clear();
    if (!z.empty()) {
      data.push_back(static_cast<std::uint8_t>(piece.columns.size()));
      for (const SnapshotColumn& c : piece.columns) data.push_back(column_code(c));
      put_u32(data, piece.first_index);
      data.insert(data.end(), z.begin(), z.end());
    }
    method = kSegmentColumns;
  }
  if (data.empty() || data.size() >= raw.size() - raw.size() / 8) {
    data.assign(raw.begin(), raw.end());
    return kSegmentStored;
  }
  return method;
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
  return encode_snapshot(s, zlib_level, plain_sections(cuts));
}

std::vector<std::uint8_t> encode_snapshot(const SnapshotContents& s, int zlib_level,
                                          std::span<const SnapshotSection> given) {
  std::vector<std::vector<std::uint8_t>> datas;
  std::vector<Piece> pieces;
  for_each_piece(s.raw, given, kSnapshotSegmentBytes,
                 [&](std::size_t, std::size_t, const RawPiece& r) {
                   datas.emplace_back();
                   pieces.push_back({encode_piece(r, zlib_level, datas.back()), r.raw.size(), {}});
                 });
  for (std::size_t i = 0; i < pieces.size(); ++i) pieces[i].data = datas[i];
  return assemble(s, pieces);
}

SnapshotEncoder::SnapshotEncoder(int zlib_level, std::size_t segment_bytes)
    : level_(zlib_level), segment_bytes_(std::max<std::size_t>(1, segment_bytes)) {}

std::vector<std::uint8_t> SnapshotEncoder::encode(const SnapshotContents& s,
                                                  std::span<const std::size_t> cuts) {
  return encode(s, plain_sections(cuts));
}

std::vector<std::uint8_t> SnapshotEncoder::encode(const SnapshotContents& s,
                                                  std::span<const SnapshotSection> given) {
  std::vector<std::vector<Segment>> next;
  last_ = {};
  for_each_piece(
      s.raw, given, segment_bytes_, [&](std::size_t p, std::size_t k, const RawPiece& piece) {
        const std::span<const std::uint8_t> r = piece.raw;
        if (next.size() <= p) next.resize(p + 1);
        Segment* old = p < parts_.size() && k < parts_[p].size() ? &parts_[p][k] : nullptr;
        if (old != nullptr && old->raw.size() == r.size() &&
            std::ranges::equal(old->columns, piece.columns) &&
            std::memcmp(old->raw.data(), r.data(), r.size()) == 0) {
          next[p].push_back(std::move(*old));
          ++last_.segments_reused;
          return;
        }
        Segment seg;
        seg.raw.assign(r.begin(), r.end());
        seg.columns.assign(piece.columns.begin(), piece.columns.end());
        seg.method = encode_piece(piece, level_, seg.data);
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

namespace {

base::Error blob_error(base::ErrorKind k, std::uint64_t at, std::string field, std::string expected,
                       std::string got) {
  return base::Error{
      k, "snapshot", base::at_offset(at), std::move(field), std::move(expected), std::move(got)};
}

std::string segment_name(std::uint32_t i) {
  return "segment " + std::to_string(i);
}

std::string code_hex(std::uint8_t code) {
  const char* digits = "0123456789abcdef";
  return std::string("0x") + digits[code >> 4] + digits[code & 15];
}

struct Header {
  std::uint16_t version = 0;
  std::uint64_t raw_size = 0;
  std::uint32_t count = 0;
  std::uint64_t table_bytes = 0;
};

// Magic, version, flags, the sizes and every segment-table entry, against the bytes
// present and the limits; nothing is allocated.
base::Status check_header(std::span<const std::uint8_t> blob, const Limits& limits,
                          SnapshotContents& s, Header& h) {
  using base::ErrorKind;
  if (blob.size() < kSnapshotHeaderBytes) {
    return blob_error(ErrorKind::truncated_header, 0, "header",
                      std::to_string(kSnapshotHeaderBytes), std::to_string(blob.size()));
  }
  const std::uint8_t* p = blob.data();
  for (int i = 0; i < 4; ++i) {
    if (p[i] != kSnapshotMagic[i]) {
      return blob_error(ErrorKind::bad_value, 0, "magic", hex64(load_u32(kSnapshotMagic)),
                        hex64(load_u32(p)));
    }
  }
  h.version = load_u16(p + 4);
  if (h.version != kSnapshotVersion && h.version != kSnapshotVersionSegments) {
    return blob_error(
        ErrorKind::bad_version, 4, "version",
        std::to_string(kSnapshotVersionSegments) + " or " + std::to_string(kSnapshotVersion),
        std::to_string(h.version));
  }
  const std::uint16_t flags = load_u16(p + 6);
  if (flags != 0) return blob_error(ErrorKind::bad_value, 6, "flags", "0", std::to_string(flags));
  s.seq = load_u64(p + 8);
  s.state_hash = load_u64(p + 16);
  h.raw_size = load_u64(p + 24);
  const std::uint64_t data_size = load_u64(p + 32);
  h.count = load_u32(p + 40);
  if (h.raw_size > limits.max_snapshot_raw_bytes) {
    return blob_error(ErrorKind::over_limit, 24, "raw size",
                      std::to_string(limits.max_snapshot_raw_bytes), std::to_string(h.raw_size));
  }
  const std::uint64_t data_present = blob.size() - kSnapshotHeaderBytes;
  if (data_size != data_present) {
    return blob_error(ErrorKind::size_mismatch, 32, "compressed size", std::to_string(data_size),
                      std::to_string(data_present));
  }
  h.table_bytes = std::uint64_t{kSnapshotSegmentEntryBytes} * h.count;
  if (h.table_bytes > data_present) {
    return blob_error(ErrorKind::truncated_body, kSnapshotHeaderBytes, "segment table",
                      std::to_string(h.table_bytes), std::to_string(data_present));
  }
  const std::uint8_t last_method = h.version == kSnapshotVersion ? kSegmentColumns : kSegmentZlib;
  const char* methods = h.version == kSnapshotVersion ? "0 (stored), 1 (zlib) or 2 (columns)"
                                                      : "0 (stored) or 1 (zlib)";
  std::uint64_t raw_sum = 0, data_sum = 0;
  for (std::uint32_t i = 0; i < h.count; ++i) {
    const std::size_t at = kSnapshotHeaderBytes + kSnapshotSegmentEntryBytes * i;
    const std::uint64_t raw = load_u32(p + at), data = load_u32(p + at + 4);
    const std::uint8_t method = p[at + 8];
    if (method > last_method) {
      return blob_error(ErrorKind::bad_value, at + 8, segment_name(i) + " method", methods,
                        std::to_string(method));
    }
    if (method == kSegmentStored && raw != data) {
      return blob_error(ErrorKind::size_mismatch, at, segment_name(i) + " stored size",
                        std::to_string(raw), std::to_string(data));
    }
    if (method != kSegmentStored && raw > kZlibMaxRatio * data) {
      return blob_error(ErrorKind::bad_value, at, segment_name(i) + " raw size",
                        "at most " + std::to_string(kZlibMaxRatio) + " x its " +
                            std::to_string(data) + " zlib bytes",
                        std::to_string(raw));
    }
    raw_sum += raw;
    data_sum += data;
  }
  if (raw_sum != h.raw_size) {
    return blob_error(ErrorKind::size_mismatch, 24, "raw size", std::to_string(h.raw_size),
                      "segments of " + std::to_string(raw_sum));
  }
  if (data_sum != data_present - h.table_bytes) {
    return blob_error(ErrorKind::size_mismatch, kSnapshotHeaderBytes, "segment data size",
                      std::to_string(data_sum), std::to_string(data_present - h.table_bytes));
  }
  return base::Ok{};
}

// A column segment at blob offset `in`: its descriptor (column count, codes, first
// record index), whole records, then the deflate stream inflated into `scratch` and
// joined into `out`.
base::Status decode_columns(std::span<const std::uint8_t> data, std::size_t in, std::uint32_t i,
                            std::span<std::uint8_t> out, std::vector<std::uint8_t>& scratch) {
  using base::ErrorKind;
  const std::string name = segment_name(i);
  if (data.empty()) {
    return blob_error(ErrorKind::truncated_body, in, name + " columns", "1", "0");
  }
  const std::size_t n = data[0];
  if (n == 0 || n > kMaxSnapshotColumns) {
    return blob_error(ErrorKind::bad_value, in, name + " column count",
                      "1.." + std::to_string(kMaxSnapshotColumns), std::to_string(n));
  }
  const std::size_t descriptor = 1 + n + 4;
  if (data.size() < descriptor) {
    return blob_error(ErrorKind::truncated_body, in, name + " columns", std::to_string(descriptor),
                      std::to_string(data.size()));
  }
  SnapshotColumn columns[kMaxSnapshotColumns];
  for (std::size_t c = 0; c < n; ++c) {
    if (!column_from_code(data[1 + c], columns[c])) {
      return blob_error(ErrorKind::bad_value, in + 1 + c, name + " column " + std::to_string(c),
                        "width 1 or 4 with op 0..3", code_hex(data[1 + c]));
    }
  }
  const std::span<const SnapshotColumn> cols(columns, n);
  const std::size_t record = record_bytes(cols);
  if (out.size() % record != 0) {
    return blob_error(ErrorKind::bad_value, in, name + " raw size",
                      "whole " + std::to_string(record) + "-byte records",
                      std::to_string(out.size()));
  }
  const std::uint32_t first = load_u32(data.data() + 1 + n);
  if (scratch.size() < out.size()) scratch.resize(out.size());
  const std::span<std::uint8_t> planes(scratch.data(), out.size());
  const base::Status st = inflate_into(data.subspan(descriptor), planes,
                                       ZlibSite{"snapshot", in + descriptor, name}, ZlibWrap::raw);
  if (!st.ok()) return st;
  join_columns(planes, cols, first, out.data());
  return base::Ok{};
}

}  // namespace

base::Status decode_snapshot_into(std::span<const std::uint8_t> blob, const Limits& limits,
                                  SnapshotContents& s, const SnapshotHasher& hasher) {
  Header h;
  if (base::Status st = check_header(blob, limits, s, h); !st.ok()) return st;
  // Every size was checked against the bytes present before the raw bytes are allocated.
  const std::uint8_t* p = blob.data();
  s.raw.resize(static_cast<std::size_t>(h.raw_size));
  std::vector<std::uint8_t> scratch;  // a column segment's planes, reused
  std::size_t in = kSnapshotHeaderBytes + static_cast<std::size_t>(h.table_bytes);
  std::size_t out = 0;
  for (std::uint32_t i = 0; i < h.count; ++i) {
    const std::size_t at = kSnapshotHeaderBytes + kSnapshotSegmentEntryBytes * i;
    const std::size_t raw = load_u32(p + at), data = load_u32(p + at + 4);
    const std::span<std::uint8_t> dest(s.raw.data() + out, raw);
    base::Status st = base::Ok{};
    if (p[at + 8] == kSegmentStored) {
      if (raw != 0) std::memcpy(dest.data(), p + in, raw);
    } else if (p[at + 8] == kSegmentZlib) {
      st = inflate_into(blob.subspan(in, data), dest, ZlibSite{"snapshot", in, segment_name(i)},
                        ZlibWrap::raw);
    } else {
      st = decode_columns(blob.subspan(in, data), in, i, dest, scratch);
    }
    if (!st.ok()) return st;
    in += data;
    out += raw;
  }
  if (hasher) {
    const std::uint64_t computed = hasher(s.raw);
    if (computed != s.state_hash) {
      return blob_error(base::ErrorKind::bad_hash, 16, "state hash", hex64(s.state_hash),
                        hex64(computed));
    }
  }
  return base::Ok{};
}

}  // namespace imc::protocol
