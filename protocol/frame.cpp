#include "protocol/frame.h"

#include <xxhash.h>

#include "protocol/bytes.h"
#include "protocol/zlib_codec.h"

namespace imc::protocol {

using base::ErrorKind;

void encode_frame_into(std::span<const std::uint8_t> payload, const FrameOptions& options,
                       std::vector<std::uint8_t>& out) {
  const std::size_t start = out.size();
  std::uint8_t flags = 0;
  out.resize(start + kFrameHeaderBytes);
  if (options.compress_threshold != 0 && payload.size() >= options.compress_threshold) {
    flags |= kFrameCompressed;
    put_u32(out, static_cast<std::uint32_t>(payload.size()));
    const std::vector<std::uint8_t> z = deflate_bytes(payload, options.zlib_level);
    out.insert(out.end(), z.begin(), z.end());
  } else {
    out.insert(out.end(), payload.begin(), payload.end());
  }
  if (options.checksum) {
    flags |= kFrameChecksum;
    const std::size_t body = start + kFrameHeaderBytes;
    put_u64(out, XXH3_64bits(out.data() + body, out.size() - body));
  }
  const auto length = static_cast<std::uint32_t>(out.size() - start - kFrameHeaderBytes);
  for (int i = 0; i < 4; ++i)
    out[start + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(length >> (8 * i));
  out[start + 4] = flags;
}

std::vector<std::uint8_t> encode_frame(const Command& c, const FrameOptions& options) {
  std::vector<std::uint8_t> out;
  FrameOptions o = options;
  if (std::holds_alternative<Snapshot>(c)) o.compress_threshold = 0;  // blob is zlib already
  encode_frame_into(encode(c), o, out);
  return out;
}

base::Result<Command> decode_command(const Frame& frame, const Limits& limits, Peer sender) {
  return decode(frame.payload, DecodeOptions{limits, sender, frame.offset + kFrameHeaderBytes});
}

void FrameDecoder::feed(std::span<const std::uint8_t> bytes) {
  if (failed_) {
    dropped_ += bytes.size();
    return;
  }
  if (head_ > 0 && head_ >= buf_.size() / 2) {  // compact: keep the buffer one frame big
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(head_));
    head_ = 0;
  }
  buf_.insert(buf_.end(), bytes.begin(), bytes.end());
}

void FrameDecoder::reset(std::uint64_t offset) {
  buf_.clear();
  head_ = 0;
  offset_ = offset;
  failed_ = false;
}

std::optional<base::Result<Frame>> FrameDecoder::next() {
  if (failed_ || buffered() < kFrameHeaderBytes) return std::nullopt;
  const std::uint8_t* h = buf_.data() + head_;
  const std::uint32_t length = load_u32(h);
  const std::uint8_t flags = h[4];
  auto fail = [this](base::Error e) -> std::optional<base::Result<Frame>> {
    failed_ = true;
    dropped_ += buffered();
    buf_.clear();
    head_ = 0;
    return base::Result<Frame>(std::move(e));
  };
  if (length > limits_.max_frame_bytes) {
    return fail({ErrorKind::over_limit, "frame", base::at_offset(offset_), "length",
                 std::to_string(limits_.max_frame_bytes), std::to_string(length)});
  }
  if ((flags & ~kFrameKnownFlags) != 0) {
    return fail({ErrorKind::bad_value, "frame", base::at_offset(offset_ + 4), "flags",
                 "bits 0x03 only", std::to_string(flags)});
  }
  const std::size_t check_bytes = (flags & kFrameChecksum) != 0 ? 8 : 0;
  const std::size_t size_bytes = (flags & kFrameCompressed) != 0 ? 4 : 0;
  if (length < check_bytes + size_bytes) {
    return fail({ErrorKind::bad_value, "frame", base::at_offset(offset_), "length",
                 "at least " + std::to_string(check_bytes + size_bytes), std::to_string(length)});
  }
  if (buffered() < kFrameHeaderBytes + length) return std::nullopt;

  const std::uint8_t* body = h + kFrameHeaderBytes;
  const std::uint64_t body_offset = offset_ + kFrameHeaderBytes;
  std::size_t content = length - check_bytes;
  if (check_bytes != 0) {
    const std::uint64_t stored = load_u64(body + content);
    const std::uint64_t computed = XXH3_64bits(body, content);
    if (stored != computed) {
      return fail({ErrorKind::bad_checksum, "frame", base::at_offset(body_offset + content),
                   "checksum", hex64(stored), hex64(computed)});
    }
  }
  Frame frame;
  frame.offset = offset_;
  frame.flags = flags;
  frame.body_bytes = length;
  if (size_bytes != 0) {
    const std::uint32_t raw = load_u32(body);
    if (raw > limits_.max_decompressed_bytes) {
      return fail({ErrorKind::over_limit, "frame", base::at_offset(body_offset), "raw size",
                   std::to_string(limits_.max_decompressed_bytes), std::to_string(raw)});
    }
    base::Result<std::vector<std::uint8_t>> inflated =
        inflate_exact({body + 4, content - 4}, raw, ZlibSite{"frame", body_offset + 4, "payload"});
    if (!inflated.ok()) return fail(inflated.error());
    frame.payload = std::move(inflated).value();
  } else {
    frame.payload.assign(body, body + content);
  }
  head_ += kFrameHeaderBytes + length;
  offset_ += kFrameHeaderBytes + length;
  return base::Result<Frame>(std::move(frame));
}

}  // namespace imc::protocol
