// Patch bytes and digest (see patch_codec.h, docs/scene_format.md §7.3-7.4).
#include "mesh/patch_codec.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <string>

#include <xxhash.h>

#include "mesh/serialize.h"

namespace imc::mesh {

namespace {

constexpr std::size_t kParamsBytes = 24;
constexpr std::size_t kChunk = 64;

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void put_u64(std::uint8_t* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void put_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
std::uint32_t get_u32(const std::uint8_t* p) {
  return std::uint32_t{p[0]} | (std::uint32_t{p[1]} << 8) | (std::uint32_t{p[2]} << 16) |
         (std::uint32_t{p[3]} << 24);
}
float get_f32(const std::uint8_t* p) {
  return std::bit_cast<float>(get_u32(p));
}

void encode_params(const TessellationParams& p, std::uint8_t* out) {
  put_u32(out, std::bit_cast<std::uint32_t>(p.edge_length));
  put_u32(out + 4, std::bit_cast<std::uint32_t>(p.split_ratio));
  put_u32(out + 8, std::bit_cast<std::uint32_t>(p.collapse_ratio));
  put_u32(out + 12, std::bit_cast<std::uint32_t>(p.relax_weight));
  put_u32(out + 16, p.max_passes);
  put_u32(out + 20, p.max_operations);
}

// Record encoders with the id in front, as the patch lists hold them.
struct VertexItem {
  static constexpr std::size_t kBytes = 4 + kVertexBytes;
  static void encode(std::uint32_t id, const Mesh::VertexRec& r, std::uint8_t* out) {
    put_u32(out, id);
    encode_vertex(r, out + 4);
  }
};
struct HalfEdgeItem {
  static constexpr std::size_t kBytes = 4 + kHalfEdgeBytes;
  static void encode(std::uint32_t id, const Mesh::HalfEdgeRec& r, std::uint8_t* out) {
    put_u32(out, id);
    encode_halfedge(r, out + 4);
  }
};
struct FaceItem {
  static constexpr std::size_t kBytes = 4 + kFaceBytes;
  static void encode(std::uint32_t id, const Mesh::FaceRec& r, std::uint8_t* out) {
    put_u32(out, id);
    encode_face(r, out + 4);
  }
};

template <class Item, class Rec, class IdT>
std::size_t array_size(const Mesh::PatchArray<Rec, IdT>& a) {
  return 4 + Item::kBytes * a.ids.size() + 4 + 4 + 4 * a.free_tail.size();
}

template <class Item, class Rec, class IdT>
void encode_array(const Mesh::PatchArray<Rec, IdT>& a, std::vector<std::uint8_t>& out) {
  put_u32(out, static_cast<std::uint32_t>(a.ids.size()));
  const std::size_t at = out.size();
  out.resize(at + Item::kBytes * a.ids.size());
  for (std::size_t i = 0; i < a.ids.size(); ++i)
    Item::encode(a.ids[i], a.records[i], out.data() + at + Item::kBytes * i);
  put_u32(out, a.free_keep);
  put_u32(out, static_cast<std::uint32_t>(a.free_tail.size()));
  for (IdT id : a.free_tail) put_u32(out, id.idx);
}

// XXH3 over the chunk hashes of `n` items of `item_bytes` each, encoded by enc(i, out);
// full chunks' hashes are kept in `cache` (when given) and reused.
template <class Enc>
std::uint64_t list_digest(std::size_t n, std::size_t item_bytes, Enc&& enc,
                          std::vector<std::uint64_t>* cache) {
  std::vector<std::uint64_t> local;
  std::vector<std::uint64_t>& chunks = cache ? *cache : local;
  const std::size_t full = n / kChunk;
  if (chunks.size() > full) chunks.resize(full);  // a shorter list than cached: recompute
  std::array<std::uint8_t, kChunk*(4 + kVertexBytes)> buf;
  auto hash_chunk = [&](std::size_t c) {
    const std::size_t begin = c * kChunk, end = std::min(n, begin + kChunk);
    for (std::size_t i = begin; i < end; ++i) enc(i, buf.data() + (i - begin) * item_bytes);
    return XXH3_64bits(buf.data(), (end - begin) * item_bytes);
  };
  while (chunks.size() < full) chunks.push_back(hash_chunk(chunks.size()));
  std::vector<std::uint8_t> manifest(8 * (full + 1));
  for (std::size_t c = 0; c < full; ++c) put_u64(manifest.data() + 8 * c, chunks[c]);
  if (n % kChunk != 0) {
    put_u64(manifest.data() + 8 * full, hash_chunk(full));
  } else {
    manifest.resize(8 * full);
  }
  return XXH3_64bits(manifest.data(), manifest.size());
}

template <class Item, class Rec, class IdT>
void digest_array(const Mesh::PatchArray<Rec, IdT>& a, std::vector<std::uint64_t>* rec_cache,
                  std::vector<std::uint64_t>* tail_cache, std::vector<std::uint8_t>& manifest) {
  const std::size_t n = std::min(a.ids.size(), a.records.size());
  const std::uint64_t records = list_digest(
      n, Item::kBytes,
      [&](std::size_t i, std::uint8_t* out) { Item::encode(a.ids[i], a.records[i], out); },
      rec_cache);
  const std::uint64_t tail = list_digest(
      a.free_tail.size(), 4,
      [&](std::size_t i, std::uint8_t* out) { put_u32(out, a.free_tail[i].idx); }, tail_cache);
  const std::size_t at = manifest.size();
  manifest.resize(at + 32);
  put_u32(manifest.data() + at, a.slots);
  put_u32(manifest.data() + at + 4, static_cast<std::uint32_t>(n));
  put_u32(manifest.data() + at + 8, a.free_keep);
  put_u32(manifest.data() + at + 12, static_cast<std::uint32_t>(a.free_tail.size()));
  put_u64(manifest.data() + at + 16, records);
  put_u64(manifest.data() + at + 24, tail);
}

// ---- decoding ---------------------------------------------------------------------

class PatchReader {
 public:
  PatchReader(std::span<const std::uint8_t> b, std::uint64_t base) : b_(b), base_(base) {}

  base::Status need(std::size_t n, const char* what) {
    if (b_.size() - o_ >= n) return base::Ok{};
    return error(base::ErrorKind::truncated_body, what, std::to_string(n),
                 std::to_string(b_.size() - o_));
  }
  std::uint32_t u32() {
    const std::uint32_t v = get_u32(b_.data() + o_);
    o_ += 4;
    return v;
  }
  const std::uint8_t* here() const { return b_.data() + o_; }
  void skip(std::size_t n) { o_ += n; }
  std::size_t offset() const { return o_; }
  std::size_t left() const { return b_.size() - o_; }

  base::Error error(base::ErrorKind kind, std::string field, std::string expected, std::string got,
                    std::size_t at = SIZE_MAX) const {
    return base::Error{kind,
                       "undo patch",
                       base::at_offset(base_ + (at == SIZE_MAX ? o_ : at)),
                       std::move(field),
                       std::move(expected),
                       std::move(got)};
  }
  base::Error id_error(std::size_t at, const std::string& field, std::uint32_t id,
                       std::uint32_t slots) const {
    return base::Error{base::ErrorKind::bad_value, "undo patch", base::at_offset(base_ + at),
                       field + ": id " + std::to_string(id) + " out of range (" +
                           std::to_string(slots) + " slots)"};
  }

 private:
  std::span<const std::uint8_t> b_;
  std::uint64_t base_;
  std::size_t o_ = 0;
};

bool bad_id(std::uint32_t id, std::uint32_t slots, bool allow_invalid) {
  return id >= slots && !(allow_invalid && id == 0xFFFFFFFFu);
}

struct Slots {
  std::uint32_t v = 0, h = 0, f = 0;
};

base::Status decode_vertex(PatchReader& r, const Slots& s, std::uint32_t i, Mesh::VertexRec& v) {
  const std::uint8_t* q = r.here() + 4;
  v.position = {get_f32(q), get_f32(q + 4), get_f32(q + 8)};
  v.color = {get_f32(q + 12), get_f32(q + 16), get_f32(q + 20), get_f32(q + 24)};
  v.uv = {get_f32(q + 28), get_f32(q + 32)};
  v.out = HalfEdgeId(get_u32(q + 36));
  v.deleted = (q[40] & kFlagDeleted) != 0;
  const std::string name = "vertex " + std::to_string(i);
  if (bad_id(v.out.idx, s.h, true))
    return r.id_error(r.offset() + 40, name + " halfedge", v.out.idx, s.h);
  if ((q[40] & ~kFlagDeleted) != 0)
    return r.error(base::ErrorKind::bad_value, name + " flags", "0 or 1", std::to_string(q[40]),
                   r.offset() + 44);
  return base::Ok{};
}

base::Status decode_halfedge(PatchReader& r, const Slots& s, std::uint32_t i,
                             Mesh::HalfEdgeRec& h) {
  const std::uint8_t* q = r.here() + 4;
  h.origin = VertexId(get_u32(q));
  h.next = HalfEdgeId(get_u32(q + 4));
  h.prev = HalfEdgeId(get_u32(q + 8));
  h.mate = HalfEdgeId(get_u32(q + 12));
  h.face = FaceId(get_u32(q + 16));
  h.deleted = (q[20] & kFlagDeleted) != 0;
  h.sharp = (q[20] & kFlagSharp) != 0;
  const std::string name = "half-edge " + std::to_string(i);
  const std::size_t at = r.offset() + 4;
  if (bad_id(h.origin.idx, s.v, true)) return r.id_error(at, name + " origin", h.origin.idx, s.v);
  if (bad_id(h.next.idx, s.h, true)) return r.id_error(at + 4, name + " next", h.next.idx, s.h);
  if (bad_id(h.prev.idx, s.h, true)) return r.id_error(at + 8, name + " prev", h.prev.idx, s.h);
  if (bad_id(h.mate.idx, s.h, true)) return r.id_error(at + 12, name + " mate", h.mate.idx, s.h);
  if (bad_id(h.face.idx, s.f, true)) return r.id_error(at + 16, name + " face", h.face.idx, s.f);
  if ((q[20] & ~(kFlagDeleted | kFlagSharp)) != 0)
    return r.error(base::ErrorKind::bad_value, name + " flags", "0..3", std::to_string(q[20]),
                   at + 20);
  return base::Ok{};
}

base::Status decode_face(PatchReader& r, const Slots& s, std::uint32_t i, Mesh::FaceRec& f) {
  const std::uint8_t* q = r.here() + 4;
  f.halfedge = HalfEdgeId(get_u32(q));
  f.deleted = (q[4] & kFlagDeleted) != 0;
  const std::string name = "face " + std::to_string(i);
  if (bad_id(f.halfedge.idx, s.h, true))
    return r.id_error(r.offset() + 4, name + " halfedge", f.halfedge.idx, s.h);
  if ((q[4] & ~kFlagDeleted) != 0)
    return r.error(base::ErrorKind::bad_value, name + " flags", "0 or 1", std::to_string(q[4]),
                   r.offset() + 8);
  return base::Ok{};
}

template <std::size_t ItemBytes, class Rec, class IdT, class Dec>
base::Status decode_array(PatchReader& r, const Slots& s, std::uint32_t slots, const char* name,
                          Mesh::PatchArray<Rec, IdT>& a, Dec&& dec) {
  a.slots = slots;
  if (auto st = r.need(4, name); !st) return st;
  const std::uint32_t n = r.u32();
  if (static_cast<std::uint64_t>(n) * ItemBytes > r.left()) {
    return r.error(base::ErrorKind::truncated_body, std::string(name) + " records",
                   std::to_string(static_cast<std::uint64_t>(n) * ItemBytes),
                   std::to_string(r.left()));
  }
  a.ids.resize(n);
  a.records.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t id = get_u32(r.here());
    if (id >= slots) return r.id_error(r.offset(), std::string(name) + " slot", id, slots);
    a.ids[i] = id;
    if (auto st = dec(r, s, id, a.records[i]); !st) return st;
    r.skip(ItemBytes);
  }
  if (auto st = r.need(8, name); !st) return st;
  a.free_keep = r.u32();
  const std::uint32_t m = r.u32();
  if (a.free_keep > slots) {
    return r.error(base::ErrorKind::bad_value, std::string(name) + " free keep",
                   "at most " + std::to_string(slots), std::to_string(a.free_keep), r.offset() - 8);
  }
  if (static_cast<std::uint64_t>(m) * 4 > r.left()) {
    return r.error(base::ErrorKind::truncated_body, std::string(name) + " free tail",
                   std::to_string(static_cast<std::uint64_t>(m) * 4), std::to_string(r.left()));
  }
  a.free_tail.resize(m);
  for (std::uint32_t i = 0; i < m; ++i) {
    const std::uint32_t id = r.u32();
    if (id >= slots) return r.id_error(r.offset() - 4, std::string(name) + " free tail", id, slots);
    a.free_tail[i] = IdT(id);
  }
  return base::Ok{};
}

}  // namespace

std::size_t patch_size(const Mesh::Patch& p) {
  return kParamsBytes + 12 + array_size<VertexItem>(p.vertices) +
         array_size<HalfEdgeItem>(p.halfedges) + array_size<FaceItem>(p.faces);
}

void encode_patch(const Mesh::Patch& p, std::vector<std::uint8_t>& out) {
  out.reserve(out.size() + patch_size(p));
  const std::size_t at = out.size();
  out.resize(at + kParamsBytes);
  encode_params(p.params, out.data() + at);
  put_u32(out, p.vertices.slots);
  put_u32(out, p.halfedges.slots);
  put_u32(out, p.faces.slots);
  encode_array<VertexItem>(p.vertices, out);
  encode_array<HalfEdgeItem>(p.halfedges, out);
  encode_array<FaceItem>(p.faces, out);
}

base::Result<Mesh::Patch> decode_patch(std::span<const std::uint8_t> bytes,
                                       std::uint64_t base_offset) {
  PatchReader r(bytes, base_offset);
  if (auto st = r.need(kParamsBytes + 12, "patch header"); !st) return std::move(st).error();
  Mesh::Patch p;
  TessellationParams& t = p.params;
  t.edge_length = get_f32(r.here());
  t.split_ratio = get_f32(r.here() + 4);
  t.collapse_ratio = get_f32(r.here() + 8);
  t.relax_weight = get_f32(r.here() + 12);
  t.max_passes = get_u32(r.here() + 16);
  t.max_operations = get_u32(r.here() + 20);
  if (!(std::isfinite(t.edge_length) && t.edge_length > 0.0f && std::isfinite(t.split_ratio) &&
        std::isfinite(t.collapse_ratio) && t.collapse_ratio > 0.0f &&
        t.collapse_ratio < t.split_ratio && t.relax_weight >= 0.0f && t.relax_weight <= 1.0f)) {
    return r.error(base::ErrorKind::bad_value, "params", "the ranges of mesh bytes", "");
  }
  r.skip(kParamsBytes);
  Slots s;
  s.v = r.u32();
  s.h = r.u32();
  s.f = r.u32();
  base::Status st =
      decode_array<VertexItem::kBytes>(r, s, s.v, "vertex", p.vertices, decode_vertex);
  if (st)
    st = decode_array<HalfEdgeItem::kBytes>(r, s, s.h, "half-edge", p.halfedges, decode_halfedge);
  if (st) st = decode_array<FaceItem::kBytes>(r, s, s.f, "face", p.faces, decode_face);
  if (!st) return std::move(st).error();
  if (r.left() != 0) {
    return r.error(base::ErrorKind::trailing_bytes, "patch", "", std::to_string(r.left()));
  }
  return p;
}

std::uint64_t patch_digest(const Mesh::Patch& p, PatchDigestCache* cache) {
  std::vector<std::uint8_t> manifest(kParamsBytes);
  encode_params(p.params, manifest.data());
  auto c = [&](int i) { return cache ? &cache->chunks[i] : nullptr; };
  digest_array<VertexItem>(p.vertices, c(0), c(3), manifest);
  digest_array<HalfEdgeItem>(p.halfedges, c(1), c(4), manifest);
  digest_array<FaceItem>(p.faces, c(2), c(5), manifest);
  return XXH3_64bits(manifest.data(), manifest.size());
}

}  // namespace imc::mesh
