#include "record/file_io.h"

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace imc::record {

namespace {

// "<path>: cannot open: No such file or directory"
base::Error io_error(const std::string& path, const std::string& what) {
  return base::Error{base::ErrorKind::io, path, {}, what};
}

std::string errno_text() {
  return errno != 0 ? std::string(std::strerror(errno)) : std::string("I/O error");
}

}  // namespace

base::Result<Bytes> read_file(const std::string& path, std::uint64_t max_bytes) {
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return io_error(path, "cannot open: " + errno_text());
  Bytes out;
  std::uint8_t buf[1 << 16];
  while (true) {
    const std::size_t n = std::fread(buf, 1, sizeof buf, f);
    if (out.size() + n > max_bytes) {
      std::fclose(f);
      return base::Error{base::ErrorKind::over_limit,
                         path,
                         {},
                         "larger than the " + std::to_string(max_bytes) + " bytes a read takes"};
    }
    out.insert(out.end(), buf, buf + n);
    if (n < sizeof buf) break;
  }
  const bool failed = std::ferror(f) != 0;
  const std::string why = failed ? errno_text() : "";
  std::fclose(f);
  if (failed) return io_error(path, "cannot read: " + why);
  return out;
}

base::Status write_file(const std::string& path, std::span<const std::uint8_t> bytes) {
  const std::string tmp = path + ".tmp";
  errno = 0;
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) return io_error(tmp, "cannot open for writing: " + errno_text());
  const bool wrote = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  const std::string why = wrote ? "" : errno_text();
  const bool closed = std::fclose(f) == 0;
  if (!wrote || !closed) {
    const std::string reason = !wrote ? why : errno_text();
    std::remove(tmp.c_str());
    return io_error(tmp, "cannot write " + std::to_string(bytes.size()) + " bytes: " + reason);
  }
  std::remove(path.c_str());  // Windows rename does not replace an existing file
  errno = 0;
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    return io_error(path, "cannot rename " + tmp + " to it: " + errno_text());
  return base::Ok{};
}

}  // namespace imc::record
