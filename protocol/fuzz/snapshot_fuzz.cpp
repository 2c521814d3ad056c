// libFuzzer target: the snapshot blob decoder (with the hash callback). Property: a
// decoded snapshot re-encodes into a blob that decodes to the same contents.
#include <cstdlib>

#include <xxhash.h>

#include "protocol/snapshot_blob.h"

using namespace imc::protocol;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Limits limits;
  limits.max_decompressed_bytes = 4u << 20;
  const SnapshotHasher hasher = [](std::span<const std::uint8_t> raw) {
    return XXH3_64bits(raw.data(), raw.size());
  };
  imc::base::Result<SnapshotContents> r = decode_snapshot({data, size}, limits);
  if (!r.ok()) {
    (void)r.error().message();
    return 0;
  }
  (void)decode_snapshot({data, size}, limits, hasher);
  imc::base::Result<SnapshotContents> again =
      decode_snapshot(encode_snapshot(r.value(), 1), limits);
  if (!again.ok() || !(again.value() == r.value())) std::abort();
  return 0;
}
