#include "protocol/zlib_codec.h"

#include <zlib.h>

#include <algorithm>

namespace imc::protocol {

using base::ErrorKind;

std::vector<std::uint8_t> deflate_bytes(std::span<const std::uint8_t> raw, int level) {
  uLongf bound = compressBound(static_cast<uLong>(raw.size()));
  std::vector<std::uint8_t> out(bound);
  // compress2 only fails on bad level or a too-small buffer; neither can happen here.
  const int rc = compress2(out.data(), &bound, raw.data(), static_cast<uLong>(raw.size()), level);
  out.resize(rc == Z_OK ? bound : 0);
  return out;
}

base::Result<std::vector<std::uint8_t>> inflate_exact(std::span<const std::uint8_t> compressed,
                                                      std::uint32_t expected_size,
                                                      const ZlibSite& site) {
  auto corrupt = [&](std::string why) {
    return base::Error{
        ErrorKind::corrupt_zlib, site.context, base::at_offset(site.offset), site.field, "",
        std::move(why)};
  };
  // The output grows with what the stream really produces (deflate expands at most
  // ~1032:1), never past expected_size, so a tiny frame claiming a huge size costs
  // little before it is found out.
  const std::uint64_t first = std::max<std::uint64_t>(4096, std::uint64_t{compressed.size()} * 8);
  std::vector<std::uint8_t> out(
      static_cast<std::size_t>(std::min<std::uint64_t>(expected_size, first)));
  z_stream zs{};
  if (inflateInit(&zs) != Z_OK) return corrupt("inflateInit failed");
  zs.next_in = const_cast<Bytef*>(compressed.data());
  zs.avail_in = static_cast<uInt>(compressed.size());
  std::uint8_t none = 0;  // zlib refuses a null next_out, which an empty vector may give
  zs.next_out = out.empty() ? &none : out.data();
  zs.avail_out = static_cast<uInt>(out.size());
  int rc = Z_OK;
  for (;;) {
    rc = inflate(&zs, Z_FINISH);
    if (rc != Z_BUF_ERROR || zs.avail_out != 0 || zs.avail_in == 0) break;
    if (out.size() == expected_size) {
      std::uint8_t probe = 0;  // output full, input left: would the stream give more?
      zs.next_out = &probe;
      zs.avail_out = 1;
      rc = inflate(&zs, Z_FINISH);
      if (zs.avail_out == 0) {
        inflateEnd(&zs);
        return base::Error{
            ErrorKind::size_mismatch,      site.context,
            base::at_offset(site.offset),  "decompressed size",
            std::to_string(expected_size), "more than " + std::to_string(expected_size)};
      }
      break;
    }
    const std::size_t used = out.size();
    out.resize(
        static_cast<std::size_t>(std::min<std::uint64_t>(expected_size, std::uint64_t{used} * 2)));
    zs.next_out = out.data() + used;
    zs.avail_out = static_cast<uInt>(out.size() - used);
  }
  const std::uint64_t produced = zs.total_out;
  const uInt left_in = zs.avail_in;
  const std::string msg = zs.msg != nullptr ? zs.msg : "";
  inflateEnd(&zs);
  if (rc == Z_STREAM_END) {
    if (left_in != 0)
      return corrupt(std::to_string(left_in) + " bytes after the end of the stream");
    if (produced != expected_size) {
      return base::Error{ErrorKind::size_mismatch,      site.context,
                         base::at_offset(site.offset),  "decompressed size",
                         std::to_string(expected_size), std::to_string(produced)};
    }
    return out;
  }
  if (rc == Z_DATA_ERROR || rc == Z_NEED_DICT) return corrupt(msg.empty() ? "data error" : msg);
  return corrupt("stream ends early after " + std::to_string(produced) + " bytes");
}

std::vector<std::uint8_t> deflate_stream(std::span<const std::uint8_t> raw, int level,
                                         ZlibWrap wrap) {
  if (wrap == ZlibWrap::zlib) return deflate_bytes(raw, level);
  z_stream zs{};
  // windowBits -15: raw deflate; memLevel 8 and the default strategy, as compress2.
  if (deflateInit2(&zs, level, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK) return {};
  std::vector<std::uint8_t> out(deflateBound(&zs, static_cast<uLong>(raw.size())));
  zs.next_in = const_cast<Bytef*>(raw.data());
  zs.avail_in = static_cast<uInt>(raw.size());
  zs.next_out = out.data();
  zs.avail_out = static_cast<uInt>(out.size());
  const int rc = deflate(&zs, Z_FINISH);  // the bound fits the whole stream in one call
  out.resize(rc == Z_STREAM_END ? zs.total_out : 0);
  deflateEnd(&zs);
  return out;
}

base::Status inflate_into(std::span<const std::uint8_t> compressed, std::span<std::uint8_t> out,
                          const ZlibSite& site, ZlibWrap wrap) {
  auto corrupt = [&](std::string why) {
    return base::Error{
        ErrorKind::corrupt_zlib, site.context, base::at_offset(site.offset), site.field, "",
        std::move(why)};
  };
  z_stream zs{};
  if (inflateInit2(&zs, wrap == ZlibWrap::raw ? -15 : 15) != Z_OK)
    return corrupt("inflateInit failed");
  zs.next_in = const_cast<Bytef*>(compressed.data());
  zs.avail_in = static_cast<uInt>(compressed.size());
  std::uint8_t probe = 0;  // zlib refuses a null next_out; also asks "would it give more?"
  zs.next_out = out.empty() ? &probe : out.data();
  zs.avail_out = static_cast<uInt>(out.size());
  int rc = inflate(&zs, Z_FINISH);
  if (rc == Z_BUF_ERROR && zs.total_out == out.size() && zs.avail_in != 0) {
    zs.next_out = &probe;  // output full, input left
    zs.avail_out = 1;
    rc = inflate(&zs, Z_FINISH);
    if (zs.avail_out == 0) {
      inflateEnd(&zs);
      return base::Error{ErrorKind::size_mismatch,     site.context,
                         base::at_offset(site.offset), "decompressed size",
                         std::to_string(out.size()),   "more than " + std::to_string(out.size())};
    }
  }
  const std::uint64_t produced = zs.total_out;
  const uInt left_in = zs.avail_in;
  const std::string msg = zs.msg != nullptr ? zs.msg : "";
  inflateEnd(&zs);
  if (rc == Z_STREAM_END) {
    if (left_in != 0)
      return corrupt(std::to_string(left_in) + " bytes after the end of the stream");
    if (produced != out.size()) {
      return base::Error{ErrorKind::size_mismatch,     site.context,
                         base::at_offset(site.offset), "decompressed size",
                         std::to_string(out.size()),   std::to_string(produced)};
    }
    return base::Ok{};
  }
  if (rc == Z_DATA_ERROR || rc == Z_NEED_DICT) return corrupt(msg.empty() ? "data error" : msg);
  return corrupt("stream ends early after " + std::to_string(produced) + " bytes");
}

}  // namespace imc::protocol
