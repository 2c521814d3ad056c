// imc-replay session DIR: a session folder of imc-master (master/net/durable_session.h)
// checked offline. Its write-ahead log (master.clog) is applied in-process from its
// initial keyframe, every post hash compared (a torn tail is reported, the intact part
// checked); then the first run's capture (session.capture) is replayed through the
// in-process master and its commands compared with the log's, command by command (the
// first difference printed as `seq N: log has NAME 0x..., replay has NAME 0x...`). A
// killed run's capture lacks its last unwritten events, so its replay covers a prefix
// of the log (its missing end chunk is then no error); the captures of resumed runs
// (resume-<seq>.capture) are listed, not replayed (a replay from a rebuilt state is not built).
// Prints `final seq=N hash=0x...` of the log (the content hash, as the programs' final lines).
#pragma once

#include <cstdio>
#include <string>

namespace imc::replay {

// The exit status: kExitOk, kExitMismatch (a difference), kExitDamaged (a torn log or
// capture, the rest identical), kExitUsage (no readable log).
int session(const std::string& dir, std::FILE* out);

}  // namespace imc::replay
