// The subcommands of imc-replay, one function each, called by main.cpp after CLI11
// parsed the options. Each returns the process exit status (replay/log.h kExit*).
#pragma once

#include <cstdint>
#include <string>

#include "replay/log.h"

namespace imc::replay::cli {

struct RecordOptions {
  std::string script_path;
  std::string out_path;
  std::string config_path;  // empty: the bundled default
  std::string name;         // empty: the script's file name
  double seconds = 60.0;
  // Through the DTrack path (replay/dtrack_capture.h) with the configuration's
  // [tracking.dtrack] mapping and frame rate, and these seeded datagram faults.
  bool dtrack = false;
  std::uint32_t dtrack_duplicate_ppm = 0;
  std::uint32_t dtrack_reorder_ppm = 0;
  std::uint64_t dtrack_seed = 1;
};
int record_script(const RecordOptions& o);

int info(const std::string& path, bool json);

struct ChainOptions {
  std::string path;
  bool input = false;  // the input chain of a capture even when the master is built
};
int chain(const ChainOptions& o);

struct VerifyOptions {
  std::string capture_path;
  std::string hash_path;    // empty: the capture's path with .capture replaced by .hash
  bool write = false;       // write the hash file instead of comparing
  bool input_only = false;  // with write: only the input chain (no master run)
};
int verify(const VerifyOptions& o);

}  // namespace imc::replay::cli
