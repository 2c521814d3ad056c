#include "master/net/durable_session.h"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "protocol/bytes.h"
#include "record/file_io.h"
#include "record/keyframe_file.h"

namespace imc::master::net {

namespace fs = std::filesystem;

namespace {

base::Error io_error(const std::string& path, const std::string& what) {
  return base::Error{base::ErrorKind::io, path, {}, what + ": " + std::strerror(errno)};
}

// Session folders under root, oldest first (their names begin with the start time).
std::vector<fs::path> session_folders(const std::string& root) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (fs::directory_iterator it(root, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->is_directory(ec) && fs::exists(it->path() / kWalFileName, ec))
      out.push_back(it->path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::uint64_t folder_bytes(const fs::path& dir) {
  std::uint64_t total = 0;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->is_regular_file(ec)) total += it->file_size(ec);
  }
  return total;
}

// Keyframe files in dir, newest (highest seq) first.
std::vector<fs::path> keyframe_files(const std::string& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind("keyframe-", 0) == 0 && it->path().extension() == ".snap")
      out.push_back(it->path());
  }
  std::sort(out.rbegin(), out.rend());
  return out;
}

}  // namespace

std::string default_session_root() {
  if (const char* x = std::getenv("XDG_STATE_HOME"); x && *x)
    return std::string(x) + "/imc/sessions";
  if (const char* h = std::getenv("HOME"); h && *h)
    return std::string(h) + "/.local/state/imc/sessions";
  return "imc-sessions";
}

base::Result<std::string> newest_session(const std::string& root) {
  const auto folders = session_folders(root);
  if (folders.empty())
    return base::Error{base::ErrorKind::io, root, {}, "no session folder (none holds master.clog)"};
  return folders.back().string();
}

std::vector<std::string> rotate_sessions(const std::string& root, std::uint32_t keep,
                                         std::uint64_t max_total_bytes,
                                         const std::string& current) {
  auto folders = session_folders(root);
  std::vector<std::uint64_t> sizes;
  std::uint64_t total = 0;
  for (const auto& f : folders) total += sizes.emplace_back(folder_bytes(f));
  std::vector<std::string> removed;
  std::size_t count = folders.size();
  for (std::size_t i = 0; i < folders.size(); ++i) {
    if (count <= keep && total <= max_total_bytes) break;
    if (fs::equivalent(folders[i], current)) continue;
    std::error_code ec;
    fs::remove_all(folders[i], ec);
    if (ec) {
      spdlog::warn("session: cannot delete {}: {}", folders[i].string(), ec.message());
      continue;
    }
    removed.push_back(folders[i].string());
    total -= sizes[i];
    --count;
  }
  return removed;
}

// ---- WalFile ----

WalFile::~WalFile() {
  (void)close();
}

base::Status WalFile::open(const std::string& path, std::uint64_t keep_bytes, bool sync,
                           int min_interval_ms) {
  path_ = path;
  sync_ = sync;
  min_interval_ms_ = min_interval_ms;
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) return io_error(path, "cannot open for writing");
  if (::ftruncate(fd_, static_cast<off_t>(keep_bytes)) != 0)
    return io_error(path, "cannot truncate to " + std::to_string(keep_bytes) + " bytes");
  if (::lseek(fd_, 0, SEEK_END) < 0) return io_error(path, "cannot seek");
  if (sync_) thread_ = std::thread([this] { sync_loop(); });
  return base::Ok{};
}

base::Status WalFile::append(std::span<const std::uint8_t> bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      base::Error e = io_error(path_, "cannot append " + std::to_string(bytes.size()) + " bytes");
      std::lock_guard lock(mutex_);
      if (!error_) error_ = e;
      return e;
    }
    done += static_cast<std::size_t>(n);
  }
  return base::Ok{};
}

void WalFile::request_sync() {
  if (!sync_) return;
  {
    std::lock_guard lock(mutex_);
    pending_ = true;
  }
  wake_.notify_one();
}

void WalFile::sync_loop() {
  std::unique_lock lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return pending_ || quit_; });
    if (!pending_ && quit_) return;
    pending_ = false;
    lock.unlock();
    const auto started = std::chrono::steady_clock::now();
    const bool ok = ::fdatasync(fd_) == 0;
    const std::string why = ok ? "" : std::strerror(errno);
    lock.lock();
    ++syncs_;
    if (min_interval_ms_ > 0 && !quit_) {  // the next sync no sooner (quit: at once)
      wake_.wait_until(lock, started + std::chrono::milliseconds(min_interval_ms_),
                       [this] { return quit_; });
    }
    if (!ok && !error_) error_ = base::Error{base::ErrorKind::io, path_, {}, "fdatasync: " + why};
  }
}

base::Status WalFile::close() {
  if (fd_ < 0) return base::Ok{};
  if (thread_.joinable()) {
    {
      std::lock_guard lock(mutex_);
      pending_ = true;  // a last sync of everything appended
      quit_ = true;
    }
    wake_.notify_one();
    thread_.join();
  }
  if (::close(fd_) != 0 && !error_) error_ = io_error(path_, "cannot close");
  fd_ = -1;
  if (error_) return *error_;
  return base::Ok{};
}

std::uint64_t WalFile::syncs() const {
  std::lock_guard lock(mutex_);
  return syncs_;
}

// ---- KeyframeWriter ----

KeyframeWriter::KeyframeWriter(std::string dir) : dir_(std::move(dir)) {
  thread_ = std::thread([this] { loop(); });
}

KeyframeWriter::~KeyframeWriter() {
  (void)close();
}

void KeyframeWriter::submit(record::Keyframe keyframe) {
  {
    std::lock_guard lock(mutex_);
    waiting_ = std::move(keyframe);
  }
  wake_.notify_one();
}

void KeyframeWriter::loop() {
  std::unique_lock lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return waiting_.has_value() || quit_; });
    if (!waiting_) return;
    record::Keyframe k = std::move(*waiting_);
    waiting_.reset();
    busy_ = true;
    lock.unlock();
    const std::string path = dir_ + "/" + record::keyframe_file_name(k.seq);
    base::Status written = record::write_file(path, record::encode_keyframe_file(k));
    if (written) {
      // The newest two stay: one may be half-replaced when the machine dies.
      const auto files = keyframe_files(dir_);
      for (std::size_t i = 2; i < files.size(); ++i) {
        std::error_code ec;
        fs::remove(files[i], ec);
      }
    }
    lock.lock();
    busy_ = false;
    if (written) {
      ++written_;
    } else if (!error_) {
      error_ = written.error();
    }
  }
}

base::Status KeyframeWriter::close() {
  if (thread_.joinable()) {
    {
      std::lock_guard lock(mutex_);
      quit_ = true;
    }
    wake_.notify_one();
    thread_.join();
  }
  std::lock_guard lock(mutex_);
  if (error_) return *error_;
  return base::Ok{};
}

std::uint64_t KeyframeWriter::written() const {
  std::lock_guard lock(mutex_);
  return written_;
}

}  // namespace imc::master::net
