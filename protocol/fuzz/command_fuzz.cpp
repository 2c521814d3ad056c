// libFuzzer target: the command decoder. Property: whatever decodes re-encodes to the
// very same bytes (the encoding is canonical), from either peer's point of view.
#include <cstdlib>

#include "protocol/command.h"

using namespace imc::protocol;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Limits limits;
  limits.max_blob_bytes = 1u << 20;
  const std::span<const std::uint8_t> in(data, size);
  for (Peer peer : {Peer::server, Peer::client}) {
    imc::base::Result<Command> r = decode(in, DecodeOptions{limits, peer, 0});
    if (!r.ok()) {
      (void)r.error().message();
      continue;
    }
    if (peer == Peer::client && is_server_only(r.value())) std::abort();
    const Bytes again = encode(r.value());
    if (again.size() != size || !std::equal(again.begin(), again.end(), data)) std::abort();
  }
  return 0;
}
