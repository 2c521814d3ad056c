// The column filter of snapshot segments (blob version 3, method 2,
// docs/wire/snapshot.md): a reversible rearrangement of fixed-size records before
// deflate. Each record field is a column (1 or 4 bytes, little-endian) with a predictor
// (none, the previous record's value, the record's index, or XOR with the previous),
// whose residuals are written as byte planes: all records' byte 0 of the column, then
// byte 1, ... Mesh records (ids that count up, floats whose sign and exponent bytes
// repeat) deflate to far less that way. Exact: join_columns(split_columns(x)) == x for
// every input. Pure functions, no state; the protocol knows nothing of what the
// records mean, the caller (replica::Scene::snapshot_sections) names the columns.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace imc::protocol {

enum class ColumnOp : std::uint8_t {
  plain = 0,        // the value as it is
  delta = 1,        // value - previous record's value (the first: - 0), zigzag
  delta_index = 2,  // value - (first index + record index), zigzag: ids that follow slots
  xor_prev = 3,     // value ^ previous record's value (the first: ^ 0)
};
inline constexpr std::uint8_t kColumnOpCount = 4;

struct SnapshotColumn {
  std::uint8_t width = 4;  // bytes: 1 or 4
  ColumnOp op = ColumnOp::plain;
  bool operator==(const SnapshotColumn&) const = default;
};
inline constexpr std::size_t kMaxSnapshotColumns = 16;

// A section of the raw bytes that starts at `begin` (the snapshot cuts a segment there)
// and, when `columns` is not empty, holds records of those fields back to back.
struct SnapshotSection {
  std::size_t begin = 0;
  std::vector<SnapshotColumn> columns;
};

[[nodiscard]] std::size_t record_bytes(std::span<const SnapshotColumn> columns);
// One byte per column in the blob: op << 4 | width.
[[nodiscard]] std::uint8_t column_code(SnapshotColumn c);
// False for a byte no column encodes to.
[[nodiscard]] bool column_from_code(std::uint8_t code, SnapshotColumn& out);

// `raw` holds n whole records; `out` gets the same number of bytes as planes. The
// first record's index is `first_index` (for delta_index).
void split_columns(std::span<const std::uint8_t> raw, std::span<const SnapshotColumn> columns,
                   std::uint32_t first_index, std::uint8_t* out);
// The exact inverse: planes back to records.
void join_columns(std::span<const std::uint8_t> planes, std::span<const SnapshotColumn> columns,
                  std::uint32_t first_index, std::uint8_t* out);

}  // namespace imc::protocol
