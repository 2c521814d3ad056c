// libFuzzer target: the UDP SyncBuffer decoder and the receiver filter, fed the input
// as a run of 128-byte datagrams. Properties: a datagram that decodes re-encodes to
// the same bytes; the filter's counters add up to the datagrams it saw.
#include <cstdlib>

#include "protocol/sync_buffer.h"

using namespace imc::protocol;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  SyncFilter filter;
  std::uint64_t seen = 0;
  for (std::size_t at = 0; at < size; at += kSyncBufferBytes) {
    const std::span<const std::uint8_t> d(data + at, std::min(kSyncBufferBytes, size - at));
    imc::base::Result<SyncBuffer> r = decode_sync_buffer(d);
    if (r.ok()) {
      const Bytes again = encode_sync_buffer(r.value());
      if (!std::equal(again.begin(), again.end(), d.begin(), d.end())) std::abort();
    }
    (void)filter.accept(d);
    ++seen;
    const SyncCounters& c = filter.counters();
    if (c.accepted + c.garbled + c.stale + c.duplicate + c.out_of_order != seen) std::abort();
  }
  return 0;
}
