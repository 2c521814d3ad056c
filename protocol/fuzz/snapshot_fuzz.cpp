// libFuzzer target: the snapshot blob decoder (with the hash callback). Property: a
// decoded snapshot re-encodes into a blob that decodes to the same contents, plainly
// and with its bytes from offset 3 on split into 13-byte records of every column op
// (version 3 column segments; a tail that is not whole records falls back to plain).
#include <cstdlib>

#include <xxhash.h>

#include "protocol/snapshot_blob.h"

using namespace imc::protocol;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Limits limits;
  limits.max_snapshot_raw_bytes = 4u << 20;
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
  const std::vector<SnapshotSection> sections = {{3,
                                                  {{4, ColumnOp::delta},
                                                   {4, ColumnOp::delta_index},
                                                   {4, ColumnOp::xor_prev},
                                                   {1, ColumnOp::plain}}}};
  again = decode_snapshot(encode_snapshot(r.value(), 1, sections), limits);
  if (!again.ok() || !(again.value() == r.value())) std::abort();
  return 0;
}
