// Durable sessions (docs/architecture.md §5 "Durable sessions"): every master run is a
// session folder under the sessions root ([session] dir, --session-dir; default
// $XDG_STATE_HOME/imc/sessions) holding
//   session.capture   the capture of the run (resumed runs: resume-<seq>.capture),
//   master.clog       the write-ahead command log (record/command_log.h, one file
//                     across resumes): each batch of commands is written (write(2))
//                     before any of it is sent; with wal_flush "tick" a writer thread
//                     fdatasyncs the file after every batch,
//   keyframe-*.snap   Scene keyframes (record/keyframe_file.h), every few seconds or
//                     few hundred commands, encoded and written by a keyframe thread
//                     from canonical bytes taken between two ticks; the newest two kept.
// resume_session() rebuilds the Scene from the newest keyframe the log agrees with
// plus the log's tail, checking the hash chain, and cuts a torn or corrupt tail at its
// last intact record. The threads touch only bytes and files, never the Scene.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "base/error.h"
#include "master/net/live_master.h"
#include "record/capture.h"
#include "record/command_log.h"
#include "record/session_files.h"

namespace imc::master::net {

struct SessionOptions {
  std::string root;              // the sessions root; empty: default_session_root()
  bool wal_sync = true;          // [session] wal_flush = "tick" (false: "off")
  int wal_sync_interval_ms = 0;  // [session] wal_sync_interval_ms: at most one sync per this
  double keyframe_interval_s = 5.0;
  std::uint32_t keyframe_commands = 300;
  std::uint32_t keep = 20;                        // session folders kept, the new one included
  std::uint64_t max_total_bytes = 2048ull << 20;  // older folders deleted beyond this
};

inline constexpr const char* kWalFileName = "master.clog";

// $XDG_STATE_HOME/imc/sessions, else $HOME/.local/state/imc/sessions, else
// ./imc-sessions.
[[nodiscard]] std::string default_session_root();
// The newest session folder under root (names sort by start time): "<root>: no session
// folder" when there is none.
[[nodiscard]] base::Result<std::string> newest_session(const std::string& root);
// Deletes the oldest session folders (those holding master.clog) beyond `keep` and,
// oldest first, while the total exceeds max_total_bytes; never `current`. The deleted
// folders, oldest first.
std::vector<std::string> rotate_sessions(const std::string& root, std::uint32_t keep,
                                         std::uint64_t max_total_bytes, const std::string& current);

// An append-only file whose fdatasync runs on its own thread (request_sync returns at
// once; a sync covers every byte appended before it started).
class WalFile {
 public:
  WalFile() = default;
  WalFile(const WalFile&) = delete;
  WalFile& operator=(const WalFile&) = delete;
  ~WalFile();
  // Opens (creating) path; truncated to `keep_bytes` (0: emptied) and appended to.
  // With `sync`, the thread syncs after each request_sync(), but at most once per
  // `min_interval_ms` (0: no bound; a write waits behind an fdatasync of its page).
  [[nodiscard]] base::Status open(const std::string& path, std::uint64_t keep_bytes, bool sync,
                                  int min_interval_ms = 0);
  [[nodiscard]] base::Status append(std::span<const std::uint8_t> bytes);
  void request_sync();
  // Joins the thread after a last sync; the first error seen.
  [[nodiscard]] base::Status close();
  [[nodiscard]] std::uint64_t syncs() const;

 private:
  void sync_loop();
  int fd_ = -1;
  std::string path_;
  bool sync_ = false;
  int min_interval_ms_ = 0;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool pending_ = false, quit_ = false;
  std::uint64_t syncs_ = 0;
  std::optional<base::Error> error_;
  std::thread thread_;
};

// Encodes and writes keyframes on its own thread; a keyframe submitted while one is
// still being written replaces the one waiting (only the newest matters).
class KeyframeWriter {
 public:
  explicit KeyframeWriter(std::string dir);
  KeyframeWriter(const KeyframeWriter&) = delete;
  KeyframeWriter& operator=(const KeyframeWriter&) = delete;
  ~KeyframeWriter();
  void submit(record::Keyframe keyframe);
  // Waits for the one being written and the one waiting; the first error seen.
  [[nodiscard]] base::Status close();
  [[nodiscard]] std::uint64_t written() const;

 private:
  void loop();
  std::string dir_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<record::Keyframe> waiting_;
  bool quit_ = false, busy_ = false;
  std::uint64_t written_ = 0;
  std::optional<base::Error> error_;
  std::thread thread_;
};

// What resume_session() found.
struct ResumedSession {
  std::string dir;
  std::shared_ptr<ResumePoint> point;
  record::CommandLogRead read;     // the log as read (before the cut)
  std::uint64_t keyframe_seq = 0;  // the keyframe it started from
  std::optional<std::string> cut;  // the message of a torn tail, when cut
};

// Reads dir's log and keyframes and rebuilds the state. A torn or corrupt tail is not
// an error: `cut` says where the log was cut ("<dir>/master.clog: command log chunk 7
// at offset 1234: bad checksum: ...; cut at byte 1234 after seq 57, the last intact
// record"). Errors: no log, no header, no keyframe the log agrees with, a chain break.
[[nodiscard]] base::Result<ResumedSession> resume_session(const std::string& dir);

// The running session folder: capture, write-ahead log, keyframes.
class DurableSession {
 public:
  // A new folder "<root>/<YYYYMMDD-HHMMSS>-<pid>" (rotation first), or, with `resumed`,
  // that folder again: the log truncated to its intact part and continued.
  [[nodiscard]] static base::Result<std::unique_ptr<DurableSession>> open(
      const SessionOptions& options, const record::CaptureInfo& info, const replica::Scene& initial,
      const ResumedSession* resumed);
  ~DurableSession();
  // Chains its hooks in front of those already set (on_input, on_operator, on_command,
  // before_send, after_send).
  void install(LiveMasterHooks& hooks);
  // Writes the end chunks, syncs, joins the threads; the first error seen.
  [[nodiscard]] base::Status finish();
  // Tests: syncs and joins the threads but writes no end chunk and does not finish the
  // capture, leaving the files as a SIGKILL after the last batch would.
  void stop_as_killed();
  [[nodiscard]] const std::string& dir() const { return dir_; }

 private:
  DurableSession(SessionOptions options, std::string dir);
  void on_command(const protocol::Command& command, std::uint64_t post_hash);
  void before_send();
  void after_send(const MasterCore& core);
  void fail(base::Error e) {
    if (!error_) error_ = std::move(e);
  }

  SessionOptions options_;
  std::string dir_;
  record::SessionFiles capture_;
  std::optional<record::CommandLogWriter> log_;
  WalFile wal_;
  std::unique_ptr<KeyframeWriter> keyframes_;
  std::uint64_t last_keyframe_seq_ = 0;
  std::chrono::steady_clock::time_point last_keyframe_time_;
  std::optional<base::Error> error_;
  bool finished_ = false;
};

}  // namespace imc::master::net
