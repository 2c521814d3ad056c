// `imc-replay chain --json`: one JSON object per command of a log, replayed through a
// Scene from the initial one, so a script can check undo's exactness on any capture:
// after UNDO the document hash equals the one after seq first_seq - 1 of the edit it
// undid, after REDO the one after its last_seq (docs/architecture.md §5 "Undo and
// redo"). Pure, single-threaded; replays replicated state.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "base/error.h"
#include "record/command_log.h"

namespace imc::replay {

// The first line describes seq 0 (the initial Scene), then one per entry:
// {"seq":N,"command":"NAME","post_hash":"0x...","content_hash":"0x...",
//  "document_hash":"0x...","undo_depth":U,"redo_depth":R[,"edit":{...}]}
// where "edit" (UNDO / REDO that changed something) names the edit's kind, first_seq
// and last_seq. Fails (naming the seq) when a command does not apply or its post hash
// is not the one recorded.
[[nodiscard]] base::Result<std::vector<std::string>> chain_json(
    std::span<const record::LogEntry> log);

}  // namespace imc::replay
