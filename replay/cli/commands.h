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
};
int record_script(const RecordOptions& o);

int info(const std::string& path, bool json);

struct ChainOptions {
  std::string path;
  bool input = false;  // the input chain of a capture even when the master is built
  bool json = false;   // one JSON object per command (replay/chain_json.h)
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
