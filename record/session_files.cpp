#include "record/session_files.h"

namespace imc::record {

namespace {

base::Error cannot_write(const std::string& path, const char* what) {
  return base::Error{base::ErrorKind::io, path, {}, what};
}

void write(std::ofstream& out, const Bytes& bytes) {
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}
}  // namespace

base::Status SessionFiles::open(const std::string& capture_path, const std::string& log_path,
                                const CaptureInfo& info, std::uint64_t initial_hash,
                                std::span<const std::uint8_t> initial_scene) {
  if (!capture_path.empty()) {
    capture_out_.open(capture_path, std::ios::binary | std::ios::trunc);
    if (!capture_out_) return cannot_write(capture_path, "cannot open for writing");
    capture_path_ = capture_path;
    // An empty initial scene means the master's default start scene (record/capture.h).
    capture_ = std::make_unique<CaptureWriter>(info, std::span<const std::uint8_t>{});
  }
  if (!log_path.empty()) {
    log_out_.open(log_path, std::ios::binary | std::ios::trunc);
    if (!log_out_) return cannot_write(log_path, "cannot open for writing");
    log_path_ = log_path;
    log_ = std::make_unique<CommandLogWriter>(info.session_name, initial_hash);
    if (auto s = log_->add_keyframe(initial_hash, initial_scene); !s)
      return std::move(s).error().within(log_path);
  }
  flush();
  return base::Ok{};
}

void SessionFiles::on_input(std::uint64_t tick_us, bool timeout, const std::string& line) {
  if (!capture_) return;
  InputEvent e;
  e.time_us = tick_us;
  e.kind = timeout ? EventKind::tracking_timeout : EventKind::tracking_reply;
  if (!timeout) e.reply = line;
  if (auto s = capture_->add(e); !s)
    fail(std::move(s).error().within(capture_path_ + ": event at " + std::to_string(tick_us) +
                                     " us"));
  flush();
}

void SessionFiles::on_operator(const InputEvent& e) {
  if (!capture_) return;
  if (auto s = capture_->add(e); !s) {
    fail(std::move(s).error().within(capture_path_ + ": operator event at " +
                                     std::to_string(e.time_us) + " us"));
  }
  flush();
}

void SessionFiles::on_command(const protocol::Command& command, std::uint64_t post_hash) {
  if (!log_) return;
  if (auto s = log_->add(command, post_hash); !s) fail(std::move(s).error().within(log_path_));
  flush();
}

void SessionFiles::flush() {
  if (capture_) write(capture_out_, capture_->take_bytes());
  if (log_) write(log_out_, log_->take_bytes());
}

base::Status SessionFiles::finish() {
  if (capture_) capture_->finish();
  if (log_) log_->finish();
  flush();
  if (capture_) {
    capture_out_.close();
    if (!capture_out_) fail(cannot_write(capture_path_, "write failed"));
  }
  if (log_) {
    log_out_.close();
    if (!log_out_) fail(cannot_write(log_path_, "write failed"));
  }
  if (error_) return *error_;
  return base::Ok{};
}

}  // namespace imc::record
