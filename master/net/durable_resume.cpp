// resume_session() and DurableSession (durable_session.h): the reading and the
// writing side of a session folder.
#include <spdlog/spdlog.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <system_error>

#include "master/net/durable_session.h"
#include "protocol/bytes.h"
#include "record/file_io.h"
#include "record/keyframe_file.h"

namespace imc::master::net {

namespace fs = std::filesystem;

namespace {

// "<YYYYMMDD-HHMMSS>-<pid>" in UTC: folder names sort by start time.
std::string folder_name_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d%02d%02d-%02d%02d%02d-%ld", tm.tm_year + 1900, tm.tm_mon + 1,
                tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<long>(::getpid()));
  return buf;
}

base::Error resume_error(const std::string& dir, std::string what) {
  return base::Error{base::ErrorKind::bad_value, dir, {}, std::move(what)};
}

// The post-state hash the log has for `seq` (0: the initial one).
std::uint64_t log_hash_at(const record::CommandLog& log, std::uint64_t seq) {
  return seq == 0 ? log.initial_hash : log.entries[seq - 1].post_hash;
}

// The newest keyframe (its files first, then the log's own) the log agrees with,
// restored and verified; the skipped ones are logged with their reason.
base::Result<std::pair<replica::Scene, std::uint64_t>> restore_keyframe(
    const std::string& dir, const record::CommandLog& log) {
  std::vector<record::Keyframe> candidates;
  std::error_code ec;
  std::vector<fs::path> files;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind("keyframe-", 0) == 0 && it->path().extension() == ".snap")
      files.push_back(it->path());
  }
  std::sort(files.rbegin(), files.rend());
  for (const fs::path& f : files) {
    auto bytes = record::read_file(f.string());
    auto k = bytes ? record::read_keyframe_file(bytes.value())
                   : base::Result<record::Keyframe>(bytes.error());
    if (!k) {
      spdlog::warn("imc-master: resume: {}: skipped: {}", f.string(), k.error().message());
      continue;
    }
    candidates.push_back(std::move(k.value()));
  }
  for (auto it = log.keyframes.rbegin(); it != log.keyframes.rend(); ++it)
    candidates.push_back(*it);
  for (const record::Keyframe& k : candidates) {
    if (k.seq > log.last_seq()) {
      spdlog::warn("imc-master: resume: keyframe at seq {} is past the log's end (seq {}); skipped",
                   k.seq, log.last_seq());
      continue;
    }
    if (k.hash != log_hash_at(log, k.seq)) {
      spdlog::warn("imc-master: resume: keyframe at seq {} has hash {}, the log {}; skipped", k.seq,
                   protocol::hex64(k.hash), protocol::hex64(log_hash_at(log, k.seq)));
      continue;
    }
    auto scene = replica::Scene::from_bytes(k.scene);
    if (!scene || scene.value().hash() != k.hash) {
      spdlog::warn(
          "imc-master: resume: keyframe at seq {} does not restore: {}; skipped", k.seq,
          scene ? "hash " + protocol::hex64(scene.value().hash()) : scene.error().message());
      continue;
    }
    return std::pair<replica::Scene, std::uint64_t>{std::move(scene.value()), k.seq};
  }
  return resume_error(dir, "no keyframe the command log agrees with");
}

}  // namespace

base::Result<ResumedSession> resume_session(const std::string& dir) {
  const std::string path = dir + "/" + kWalFileName;
  auto bytes = record::read_file(path);
  if (!bytes) return std::move(bytes).error().within("resume");
  ResumedSession out;
  out.dir = dir;
  out.read = record::read_command_log(bytes.value());
  record::CommandLogRead& read = out.read;
  if (!read.has_header) {
    return resume_error(path, "no command log header: " +
                                  (read.error ? read.error->message() : std::string("empty")));
  }
  const bool shut_down =
      !read.log.entries.empty() &&
      std::holds_alternative<protocol::ServerShutdown>(read.log.entries.back().command);
  if (read.ended || shut_down) {
    return resume_error(path, "the session ended at seq " + std::to_string(read.log.last_seq()) +
                                  (shut_down ? " (SERVER_SHUTDOWN)" : " (its log is finished)") +
                                  "; nothing to resume");
  }
  if (read.damaged(bytes.value().size())) {
    out.cut = path + ": " + read.error->message() + "; cut at byte " +
              std::to_string(read.intact_bytes) + " after seq " +
              std::to_string(read.log.last_seq()) + ", the last intact record";
  }
  auto restored = restore_keyframe(dir, read.log);
  if (!restored) return restored.error();
  replica::Scene scene = std::move(restored.value().first);
  out.keyframe_seq = restored.value().second;
  for (std::uint64_t seq = out.keyframe_seq + 1; seq <= read.log.last_seq(); ++seq) {
    const record::LogEntry& e = read.log.entries[seq - 1];
    const replica::ApplyResult applied = scene.apply(e.command);
    if (!applied) {
      return resume_error(
          path, "seq " + std::to_string(seq) + " does not apply: " + applied.rejection().message());
    }
    if (scene.hash() != e.post_hash) {
      return resume_error(path, "seq " + std::to_string(seq) + " post hash: expected " +
                                    protocol::hex64(e.post_hash) + ", got " +
                                    protocol::hex64(scene.hash()));
    }
  }
  out.point = std::make_shared<ResumePoint>();
  out.point->scene = std::move(scene);
  out.point->log = std::move(read.log);
  read.log = record::CommandLog{};
  return out;
}

// ---- DurableSession ----

DurableSession::DurableSession(SessionOptions options, std::string dir)
    : options_(std::move(options)),
      dir_(std::move(dir)),
      last_keyframe_time_(std::chrono::steady_clock::now()) {}

DurableSession::~DurableSession() {
  (void)finish();
}

base::Result<std::unique_ptr<DurableSession>> DurableSession::open(const SessionOptions& options,
                                                                   const record::CaptureInfo& info,
                                                                   const replica::Scene& initial,
                                                                   const ResumedSession* resumed) {
  std::string dir;
  std::error_code ec;
  if (resumed) {
    dir = resumed->dir;
  } else {
    const std::string root = options.root.empty() ? default_session_root() : options.root;
    fs::create_directories(root, ec);
    if (ec) return base::Error{base::ErrorKind::io, root, {}, "cannot create: " + ec.message()};
    dir = root + "/" + folder_name_now();
    fs::create_directories(dir, ec);
    if (ec) return base::Error{base::ErrorKind::io, dir, {}, "cannot create: " + ec.message()};
  }
  std::unique_ptr<DurableSession> s(new DurableSession(options, dir));
  const std::string wal = dir + "/" + kWalFileName;
  if (!resumed) {
    if (auto o = s->wal_.open(wal, 0, options.wal_sync, options.wal_sync_interval_ms); !o)
      return o.error();
    s->log_.emplace(info.session_name, initial.hash());
    if (auto k = s->log_->add_keyframe(initial.hash(), initial.to_bytes()); !k) return k.error();
  } else {
    const record::CommandLogRead& r = resumed->read;
    const auto& entries = resumed->point->log.entries;
    const std::size_t n = std::min(r.intact_entries, entries.size());
    if (auto o = s->wal_.open(wal, r.intact_bytes, options.wal_sync, options.wal_sync_interval_ms);
        !o)
      return o.error();
    s->log_.emplace(record::CommandLogWriter::continuing(
        r.intact_chunks, r.intact_bytes, n ? entries[n - 1].seq() : 0,
        n ? entries[n - 1].post_hash : resumed->point->log.initial_hash));
    for (std::size_t i = n; i < entries.size(); ++i) {  // the intact records of a torn chunk
      if (auto a = s->log_->add(entries[i].command, entries[i].post_hash); !a) return a.error();
    }
    s->log_->flush_commands();
    s->last_keyframe_seq_ = resumed->point->log.last_seq();
  }
  if (auto w = s->wal_.append(s->log_->take_bytes()); !w) return w.error();
  s->wal_.request_sync();
  const std::string capture =
      dir + "/" +
      (resumed ? "resume-" + std::to_string(resumed->point->log.last_seq()) + ".capture"
               : std::string("session.capture"));
  if (auto c = s->capture_.open(capture, "", info, initial.hash(), {}); !c) return c.error();
  s->keyframes_ = std::make_unique<KeyframeWriter>(dir);
  if (!resumed) {
    const auto removed = rotate_sessions(fs::path(dir).parent_path().string(), options.keep,
                                         options.max_total_bytes, dir);
    for (const auto& r : removed) spdlog::info("session: deleted {} (rotation)", r);
  }
  return s;
}

void DurableSession::install(LiveMasterHooks& hooks) {
  auto chain = [](auto& slot, auto mine) {
    auto prev = slot;
    slot = [prev, mine](auto&&... args) {
      mine(args...);
      if (prev) prev(args...);
    };
  };
  chain(hooks.on_input, [this](std::uint64_t t, bool timeout, const std::string& line) {
    capture_.on_input(t, timeout, line);
  });
  chain(hooks.on_operator, [this](const record::InputEvent& e) { capture_.on_operator(e); });
  chain(hooks.on_command,
        [this](const protocol::Command& c, std::uint64_t post) { on_command(c, post); });
  chain(hooks.before_send, [this] { before_send(); });
  chain(hooks.after_send, [this](const MasterCore& core) { after_send(core); });
}

void DurableSession::on_command(const protocol::Command& command, std::uint64_t post_hash) {
  if (auto a = log_->add(command, post_hash); !a)
    fail(std::move(a).error().within(dir_ + "/" + kWalFileName));
}

void DurableSession::before_send() {
  // "tick": the batch is one chunk, in the file before any of it is sent, and synced
  // by the writer thread right after; "off": chunks of 64 as they fill, never synced.
  if (options_.wal_sync) log_->flush_commands();
  const record::Bytes bytes = log_->take_bytes();
  if (bytes.empty()) return;
  if (auto w = wal_.append(bytes); !w) fail(w.error());
  wal_.request_sync();
}

void DurableSession::after_send(const MasterCore& core) {
  const std::uint64_t seq = core.last_seq();
  if (seq == last_keyframe_seq_) return;
  const auto now = std::chrono::steady_clock::now();
  const bool due_commands = seq - last_keyframe_seq_ >= options_.keyframe_commands;
  const bool due_time = std::chrono::duration<double>(now - last_keyframe_time_).count() >=
                        options_.keyframe_interval_s;
  if (!due_commands && !due_time) return;
  last_keyframe_seq_ = seq;
  last_keyframe_time_ = now;
  // The copy is the only part on the command path; encoding and writing run on the
  // keyframe thread.
  keyframes_->submit(record::Keyframe{seq, core.scene().hash(), core.scene().to_bytes()});
}

void DurableSession::stop_as_killed() {
  if (finished_ || !log_ || !keyframes_) return;
  finished_ = true;
  (void)wal_.close();
  (void)keyframes_->close();
}

base::Status DurableSession::finish() {
  if (!finished_ && log_ && keyframes_) {
    finished_ = true;
    log_->finish();
    if (auto w = wal_.append(log_->take_bytes()); !w) fail(w.error());
    if (auto c = wal_.close(); !c) fail(c.error());
    if (auto k = keyframes_->close(); !k) fail(k.error());
    if (auto c = capture_.finish(); !c) fail(c.error());
  }
  if (error_) return *error_;
  return base::Ok{};
}

}  // namespace imc::master::net
