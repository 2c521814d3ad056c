// libFuzzer target: the streaming frame decoder and the separated (Table 3.2) stream.
// The first byte picks the chunk size, so splits land everywhere, mid-header included.
// Property: chunking never changes what is decoded.
#include <cstdlib>

#include "protocol/separator.h"

using namespace imc::protocol;

namespace {

Limits fuzz_limits() {
  Limits limits;
  limits.max_frame_bytes = 64u << 10;  // small limits keep each run fast
  limits.max_decompressed_bytes = 256u << 10;
  limits.max_blob_bytes = 256u << 10;
  limits.max_senders = 8;
  return limits;
}

// Every frame's payload (or error text) in order, as one byte string.
Bytes frames_of(std::span<const std::uint8_t> in, std::size_t chunk) {
  FrameDecoder dec(fuzz_limits());
  Bytes out;
  for (std::size_t at = 0; at < in.size(); at += chunk) {
    dec.feed(in.subspan(at, std::min(chunk, in.size() - at)));
    while (auto f = dec.next()) {
      if (f->ok()) {
        out.insert(out.end(), f->value().payload.begin(), f->value().payload.end());
        imc::base::Result<Command> c = decode_command(f->value(), fuzz_limits(), Peer::client);
        if (c.ok()) out.push_back(static_cast<std::uint8_t>(c.value().index()));
      } else {
        const std::string m = f->error().message();
        out.insert(out.end(), m.begin(), m.end());
      }
    }
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t chunk = 1 + data[0] % 17;
  const std::span<const std::uint8_t> in(data + 1, size - 1);
  if (frames_of(in, chunk) != frames_of(in, in.size() + 1)) std::abort();

  SeparatedStreamDecoder merged(fuzz_limits());
  for (std::size_t at = 0; at < in.size(); at += chunk) {
    merged.feed(in.subspan(at, std::min(chunk, in.size() - at)));
    while (auto e = merged.next()) {
      if (e->frame.ok()) (void)decode_command(e->frame.value(), fuzz_limits(), Peer::client);
    }
  }
  return 0;
}
