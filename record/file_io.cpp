#include "record/file_io.h"

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace imc::record {

namespace {

protocol::Error io_error(const std::string& path, std::string what, std::string why) {
  return protocol::Error{
      protocol::ErrorKind::bad_value, path, {}, std::move(what), "success", std::move(why)};
}

}  // namespace

Result<Bytes> read_file(const std::string& path, std::uint64_t max_bytes) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return io_error(path, "open", std::strerror(errno));
  Bytes out;
  std::uint8_t buf[1 << 16];
  while (true) {
    const std::size_t n = std::fread(buf, 1, sizeof buf, f);
    if (out.size() + n > max_bytes) {
      std::fclose(f);
      return protocol::Error{protocol::ErrorKind::over_limit, path,
                             base::at_offset(out.size()),     "file size",
                             std::to_string(max_bytes),       "more"};
    }
    out.insert(out.end(), buf, buf + n);
    if (n < sizeof buf) break;
  }
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) return io_error(path, "read", "I/O error");
  return out;
}

protocol::Status write_file(const std::string& path, std::span<const std::uint8_t> bytes) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) return io_error(tmp, "open", std::strerror(errno));
  const bool wrote = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  const bool closed = std::fclose(f) == 0;
  if (!wrote || !closed) {
    std::remove(tmp.c_str());
    return io_error(tmp, "write", "short write");
  }
  std::remove(path.c_str());  // Windows rename does not replace an existing file
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    return io_error(path, "rename", std::strerror(errno));
  return protocol::Ok{};
}

}  // namespace imc::record
