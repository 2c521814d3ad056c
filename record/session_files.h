// SessionFiles: what `imc-master --record FILE` and `--command-log FILE` write while the
// session runs: the capture (record/capture.h: every tracking event at its tick time and
// every operator input from the GUI at its place between them, so
// `imc-replay` rebuilds the identical command log) and the command log (record/command_log.h:
// the hash chain the master produced). Streams to the file as chunks fill; finish() writes
// the end chunk. Writes files, so it sits at the edge of record (the codecs own no I/O).
// Single-threaded.
#pragma once

#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include "base/error.h"
#include "protocol/command.h"
#include "record/capture.h"
#include "record/command_log.h"

namespace imc::record {

class SessionFiles {
 public:
  // Opens the files that have a path (empty: not written); the error names the path.
  [[nodiscard]] base::Status open(const std::string& capture_path, const std::string& log_path,
                                  const CaptureInfo& info, std::uint64_t initial_hash,
                                  std::span<const std::uint8_t> initial_scene);
  void on_input(std::uint64_t tick_us, bool timeout, const std::string& line);
  // An operator input (LiveMasterHooks::on_operator): recorded as it comes.
  void on_operator(const InputEvent& event);
  void on_command(const protocol::Command& command, std::uint64_t post_hash);
  // Writes the end chunks and closes; the first error seen (of any call), if any.
  [[nodiscard]] base::Status finish();

 private:
  void flush();
  void fail(base::Error error) {
    if (!error_) error_ = std::move(error);
  }

  std::unique_ptr<CaptureWriter> capture_;
  std::unique_ptr<CommandLogWriter> log_;
  std::ofstream capture_out_;
  std::ofstream log_out_;
  std::string capture_path_;
  std::string log_path_;
  std::optional<base::Error> error_;
};

}  // namespace imc::record
