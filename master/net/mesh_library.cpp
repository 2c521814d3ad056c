#include "master/net/mesh_library.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "record/file_io.h"

namespace imc::master::net {

namespace {

namespace fs = std::filesystem;

base::Error io_error(const std::string& path, const std::string& what) {
  return base::Error{base::ErrorKind::io, path, {}, what};
}

std::string errno_text(int e) {
  return e != 0 ? std::string(std::strerror(e)) : std::string("I/O error");
}

// Writes the whole buffer to fd (short writes and EINTR retried).
bool write_all(int fd, std::span<const std::uint8_t> bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

base::Status sync_directory(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return io_error(dir, "cannot open the directory to flush it: " + errno_text(errno));
  const bool ok = ::fsync(fd) == 0;
  const int e = errno;
  ::close(fd);
  if (!ok) return io_error(dir, "cannot flush the directory: " + errno_text(e));
  return base::Ok{};
}

bool is_mesh_file(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".ply" || ext == ".obj";
}

protocol::MeshFormat format_of(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".obj" ? protocol::MeshFormat::obj : protocol::MeshFormat::ply;
}

}  // namespace

std::string default_mesh_dir() {
  if (const char* x = std::getenv("XDG_DATA_HOME"); x && *x) return std::string(x) + "/imc/meshes";
  if (const char* h = std::getenv("HOME"); h && *h)
    return std::string(h) + "/.local/share/imc/meshes";
  return "imc-meshes";
}

base::Status write_library_file(const std::string& dir, const std::string& name,
                                std::span<const std::uint8_t> bytes) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return io_error(dir, "cannot create the directory: " + ec.message());
  const std::string path = dir + "/" + name;
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return io_error(tmp, "cannot open for writing: " + errno_text(errno));
  const bool wrote = write_all(fd, bytes);
  int e = errno;
  const bool synced = wrote && ::fsync(fd) == 0;
  if (wrote && !synced) e = errno;
  const bool closed = ::close(fd) == 0;
  if (wrote && synced && !closed) e = errno;
  if (!wrote || !synced || !closed) {
    ::unlink(tmp.c_str());
    return io_error(tmp,
                    "cannot write " + std::to_string(bytes.size()) + " bytes: " + errno_text(e));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    e = errno;
    ::unlink(tmp.c_str());
    return io_error(path, "cannot rename " + tmp + " to it: " + errno_text(e));
  }
  return sync_directory(dir);
}

LibraryListing newest_library_meshes(const std::string& dir, std::size_t count) {
  LibraryListing out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  struct Entry {
    fs::file_time_type time;
    std::string name;
  };
  std::vector<Entry> entries;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code e2;
    if (!it->is_regular_file(e2) || !is_mesh_file(it->path())) continue;
    const auto t = it->last_write_time(e2);
    if (e2) continue;
    entries.push_back({t, it->path().filename().string()});
  }
  if (ec) out.skipped.push_back(io_error(dir, "cannot list the directory: " + ec.message()));
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    return a.time != b.time ? a.time > b.time : a.name > b.name;
  });
  for (const Entry& e : entries) {
    if (out.meshes.size() >= count) break;
    auto bytes = record::read_file(dir + "/" + e.name);
    if (!bytes) {
      out.skipped.push_back(std::move(bytes).error());
      continue;
    }
    out.meshes.push_back(SavedMesh{e.name, format_of(e.name), std::move(bytes.value())});
  }
  return out;
}

std::string gallery_name(const std::string& file_name) {
  return fs::path(file_name).stem().string();
}

}  // namespace imc::master::net
