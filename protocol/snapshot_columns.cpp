#include "protocol/snapshot_columns.h"

namespace imc::protocol {

namespace {

// Values are w-byte unsigned integers; differences wrap modulo 2^(8w) and are zigzagged
// (0, -1, 1, -2, ... -> 0, 1, 2, 3, ...) so that small negative residuals have zero
// high bytes as small positive ones do.
template <class T>
T zigzag(T d) {
  constexpr int kTop = 8 * sizeof(T) - 1;
  return static_cast<T>(static_cast<T>(d << 1) ^ static_cast<T>(T{0} - static_cast<T>(d >> kTop)));
}

template <class T>
T unzigzag(T z) {
  return static_cast<T>(static_cast<T>(z >> 1) ^ static_cast<T>(T{0} - static_cast<T>(z & 1u)));
}

template <class T>
T load_le(const std::uint8_t* p) {
  T v = 0;
  for (std::size_t b = 0; b < sizeof(T); ++b) v = static_cast<T>(v | (T{p[b]} << (8 * b)));
  return v;
}

template <class T>
void store_le(T v, std::uint8_t* p) {
  for (std::size_t b = 0; b < sizeof(T); ++b) p[b] = static_cast<std::uint8_t>(v >> (8 * b));
}

// One column of n records of `stride` bytes at `field` <-> sizeof(T) planes of n bytes.
template <class T>
void split_one(const std::uint8_t* field, std::size_t stride, std::size_t n, ColumnOp op,
               std::uint32_t first, std::uint8_t* planes) {
  T prev = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const T v = load_le<T>(field + i * stride);
    T r = v;
    switch (op) {
      case ColumnOp::plain:
        break;
      case ColumnOp::delta:
        r = zigzag<T>(static_cast<T>(v - prev));
        break;
      case ColumnOp::delta_index:
        r = zigzag<T>(static_cast<T>(v - static_cast<T>(first + i)));
        break;
      case ColumnOp::xor_prev:
        r = static_cast<T>(v ^ prev);
        break;
    }
    prev = v;
    for (std::size_t b = 0; b < sizeof(T); ++b)
      planes[b * n + i] = static_cast<std::uint8_t>(r >> (8 * b));
  }
}

template <class T>
void join_one(const std::uint8_t* planes, std::size_t n, ColumnOp op, std::uint32_t first,
              std::uint8_t* field, std::size_t stride) {
  T prev = 0;
  for (std::size_t i = 0; i < n; ++i) {
    T r = 0;
    for (std::size_t b = 0; b < sizeof(T); ++b)
      r = static_cast<T>(r | (T{planes[b * n + i]} << (8 * b)));
    T v = r;
    switch (op) {
      case ColumnOp::plain:
        break;
      case ColumnOp::delta:
        v = static_cast<T>(prev + unzigzag<T>(r));
        break;
      case ColumnOp::delta_index:
        v = static_cast<T>(static_cast<T>(first + i) + unzigzag<T>(r));
        break;
      case ColumnOp::xor_prev:
        v = static_cast<T>(r ^ prev);
        break;
    }
    prev = v;
    store_le<T>(v, field + i * stride);
  }
}

}  // namespace

std::size_t record_bytes(std::span<const SnapshotColumn> columns) {
  std::size_t n = 0;
  for (const SnapshotColumn& c : columns) n += c.width;
  return n;
}

std::uint8_t column_code(SnapshotColumn c) {
  return static_cast<std::uint8_t>((static_cast<unsigned>(c.op) << 4) | c.width);
}

bool column_from_code(std::uint8_t code, SnapshotColumn& out) {
  const std::uint8_t width = code & 0x0f, op = code >> 4;
  if ((width != 1 && width != 4) || op >= kColumnOpCount) return false;
  out = {width, static_cast<ColumnOp>(op)};
  return true;
}

void split_columns(std::span<const std::uint8_t> raw, std::span<const SnapshotColumn> columns,
                   std::uint32_t first_index, std::uint8_t* out) {
  const std::size_t stride = record_bytes(columns);
  if (stride == 0) return;
  const std::size_t n = raw.size() / stride;
  std::size_t field = 0;
  for (const SnapshotColumn& c : columns) {
    std::uint8_t* planes = out + field * n;
    if (c.width == 4) {
      split_one<std::uint32_t>(raw.data() + field, stride, n, c.op, first_index, planes);
    } else {
      split_one<std::uint8_t>(raw.data() + field, stride, n, c.op, first_index, planes);
    }
    field += c.width;
  }
}

void join_columns(std::span<const std::uint8_t> planes, std::span<const SnapshotColumn> columns,
                  std::uint32_t first_index, std::uint8_t* out) {
  const std::size_t stride = record_bytes(columns);
  if (stride == 0) return;
  const std::size_t n = planes.size() / stride;
  std::size_t field = 0;
  for (const SnapshotColumn& c : columns) {
    const std::uint8_t* in = planes.data() + field * n;
    if (c.width == 4) {
      join_one<std::uint32_t>(in, n, c.op, first_index, out + field, stride);
    } else {
      join_one<std::uint8_t>(in, n, c.op, first_index, out + field, stride);
    }
    field += c.width;
  }
}

}  // namespace imc::protocol
