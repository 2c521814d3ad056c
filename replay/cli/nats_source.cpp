#include "replay/cli/nats_source.h"

#if IMC_REPLAY_HAS_NATS
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <vector>

#include "publish/archive.h"
#endif

namespace imc::replay::cli {

#if IMC_REPLAY_HAS_NATS
namespace {

// The temporary files, removed when the program exits.
std::vector<std::string>& temporary_files() {
  static std::vector<std::string> files;
  return files;
}

void remove_temporary_files() {
  for (const auto& f : temporary_files()) std::remove(f.c_str());
}

}  // namespace
#endif

base::Status resolve_nats_path(std::string& path) {
  if (path.rfind("nats://", 0) != 0) return base::Ok{};
#if IMC_REPLAY_HAS_NATS
  auto bytes = publish::fetch_capture(path);
  if (!bytes) return std::move(bytes).error();
  const char* dir = std::getenv("TMPDIR");
  std::string name =
      std::string(dir != nullptr && *dir != '\0' ? dir : "/tmp") + "/imc-replay-nats.XXXXXX";
  const int fd = mkstemp(name.data());
  if (fd < 0) return base::Error(base::ErrorKind::io, name, {}, "cannot create");
  if (temporary_files().empty()) std::atexit(remove_temporary_files);
  temporary_files().push_back(name);
  const auto& b = bytes.value();
  std::size_t written = 0;
  while (written < b.size()) {
    const ssize_t n = write(fd, b.data() + written, b.size() - written);
    if (n <= 0) break;
    written += static_cast<std::size_t>(n);
  }
  close(fd);
  if (written != b.size()) return base::Error(base::ErrorKind::io, name, {}, "write failed");
  path = name;
  return base::Ok{};
#else
  return base::Error(base::ErrorKind::unsupported, path, {},
                     "this build has no NATS JetStream (built without libnats)");
#endif
}

}  // namespace imc::replay::cli
