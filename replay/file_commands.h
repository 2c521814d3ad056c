// imc-replay's subcommands on capture and command-log files (record-script, info,
// chain, verify), one function each, called by replay/cli after CLI11 parsed the
// options. Each writes its report to `out` (stdout in the program), logs errors
// (replay/log.h) and returns the process exit status (replay/log.h kExit*).
// Single-threaded; reads and writes only the files it names.
#pragma once

#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "base/error.h"
#include "record/capture.h"
#include "replay/log.h"
#include "tracksim/dtrack_stream.h"

namespace imc::replay {

// Reads the capture a subcommand replays. A damaged file's damage is logged ("FILE:
// <error> (replaying the N events before it)") and `status` set to kExitDamaged; its
// intact part is returned, or nullopt when not even the header survived. An unreadable
// file: nullopt, logged, status kExitUsage.
[[nodiscard]] std::optional<record::Capture> load_capture(const std::string& path, int& status);

struct RecordOptions {
  std::string script_path;
  std::string out_path;
  // The capture's header: the room configuration (config_toml, quality, tracking rate)
  // as the caller read it; session_name and source are filled in when empty.
  record::CaptureInfo info;
  double seconds = 60.0;
  // Set: through the DTrack path (replay/dtrack_capture.h): the script as these
  // datagrams into the master's DTrack input; the capture's rate is their frame rate.
  std::optional<tracksim::DtrackStreamOptions> dtrack;
};
int record_script(const RecordOptions& o, std::FILE* out);

int info(const std::string& path, bool json, std::FILE* out);

// scene: the master's final Scene after the capture, object by object (scene mode): id,
// active, kind, shape, faces, vertices, transform, distinct vertex colours; one JSON
// object with --json.
int scene(const std::string& path, bool json, std::FILE* out);

struct ChainOptions {
  std::string path;
  bool input = false;  // the input chain of a capture instead of the master's
  bool json = false;   // one JSON object per command (replay/chain_json.h)
};
int chain(const ChainOptions& o, std::FILE* out);

// verify: the file's lines are checked by their first word: `input` (the input chain),
// `final` (the master's final content hash) and `scene` (its final Scene hash, the undo
// history included); --write writes all three.
struct VerifyOptions {
  std::string capture_path;
  std::string hash_path;    // empty: the capture's path with .capture replaced by .hash
  bool write = false;       // write the hash file instead of comparing
  bool input_only = false;  // with write: only the input chain (no master run)
};
int verify(const VerifyOptions& o, std::FILE* out);

// The hash file verify reads next to NAME.capture: NAME.hash.
[[nodiscard]] std::string hash_path_of(const std::string& capture_path);

// "seq N NAME 0x..." per command of the master's log for `capture`, then "final seq=N
// hash=0x..."; the error when the capture cannot run (run_master's).
[[nodiscard]] base::Result<std::vector<std::string>> master_chain(const record::Capture& capture);

}  // namespace imc::replay
