// imc-replay's captures from the session log on NATS JetStream (docs/nats.md): a path
// nats://HOST:PORT[,...]/SESSION is the capture a publishing master wrote to the stream,
// fetched into a temporary file that every subcommand then reads as it reads a file
// (removed at exit). Built without libnats, such a path is an error.
#pragma once

#include <string>

#include "base/error.h"

namespace imc::replay::cli {

// Leaves other paths alone; a nats:// one becomes the temporary file's path.
[[nodiscard]] base::Status resolve_nats_path(std::string& path);

}  // namespace imc::replay::cli
