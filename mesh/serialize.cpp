// Canonical mesh bytes: encoder and checked decoder (see serialize.h, docs/mesh_format.md).
#include "mesh/serialize.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <string>

#include "mesh/state_hash.h"
#include "mesh/validate.h"

namespace imc::mesh {

namespace {

inline void put_u32(std::uint8_t* p, std::uint32_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
  p[2] = static_cast<std::uint8_t>(v >> 16);
  p[3] = static_cast<std::uint8_t>(v >> 24);
}
inline void put_f32(std::uint8_t* p, float f) {
  put_u32(p, std::bit_cast<std::uint32_t>(f));
}
inline std::uint32_t get_u32(const std::uint8_t* p) {
  return std::uint32_t{p[0]} | (std::uint32_t{p[1]} << 8) | (std::uint32_t{p[2]} << 16) |
         (std::uint32_t{p[3]} << 24);
}
inline float get_f32(const std::uint8_t* p) {
  return std::bit_cast<float>(get_u32(p));
}

}  // namespace

void encode_header(const Mesh& m, std::uint8_t* out) {
  std::memcpy(out, kMeshMagic, 4);
  put_u32(out + 4, kMeshFormatVersion);
  const TessellationParams& p = m.params();
  put_f32(out + 8, p.edge_length);
  put_f32(out + 12, p.split_ratio);
  put_f32(out + 16, p.collapse_ratio);
  put_f32(out + 20, p.relax_weight);
  put_u32(out + 24, p.max_passes);
  put_u32(out + 28, p.max_operations);
  put_u32(out + 32, m.vertex_slots());
  put_u32(out + 36, m.halfedge_slots());
  put_u32(out + 40, m.face_slots());
  put_u32(out + 44, static_cast<std::uint32_t>(m.free_vertices().size()));
  put_u32(out + 48, static_cast<std::uint32_t>(m.free_halfedges().size()));
  put_u32(out + 52, static_cast<std::uint32_t>(m.free_faces().size()));
}

void encode_vertex(const Mesh::VertexRec& r, std::uint8_t* out) {
  put_f32(out + 0, r.position.x);
  put_f32(out + 4, r.position.y);
  put_f32(out + 8, r.position.z);
  put_f32(out + 12, r.color.r);
  put_f32(out + 16, r.color.g);
  put_f32(out + 20, r.color.b);
  put_f32(out + 24, r.color.a);
  put_f32(out + 28, r.uv.x);
  put_f32(out + 32, r.uv.y);
  put_u32(out + 36, r.out.idx);
  out[40] = r.deleted ? kFlagDeleted : 0;
}

void encode_halfedge(const Mesh::HalfEdgeRec& r, std::uint8_t* out) {
  put_u32(out + 0, r.origin.idx);
  put_u32(out + 4, r.next.idx);
  put_u32(out + 8, r.prev.idx);
  put_u32(out + 12, r.mate.idx);
  put_u32(out + 16, r.face.idx);
  out[20] = static_cast<std::uint8_t>((r.deleted ? kFlagDeleted : 0) | (r.sharp ? kFlagSharp : 0));
}

void encode_face(const Mesh::FaceRec& r, std::uint8_t* out) {
  put_u32(out + 0, r.halfedge.idx);
  out[4] = r.deleted ? kFlagDeleted : 0;
}

std::size_t serialized_size(const Mesh& m) {
  return kHeaderBytes + kVertexBytes * m.vertex_slots() + kHalfEdgeBytes * m.halfedge_slots() +
         kFaceBytes * m.face_slots() +
         kIdBytes * (m.free_vertices().size() + m.free_halfedges().size() + m.free_faces().size());
}

void serialize_into(const Mesh& m, std::vector<std::uint8_t>& out) {
  out.resize(serialized_size(m));
  serialize_to(m, out.data());
}

void serialize_to(const Mesh& m, std::uint8_t* p) {
  encode_header(m, p);
  p += kHeaderBytes;
  for (const auto& r : m.vertex_records()) {
    encode_vertex(r, p);
    p += kVertexBytes;
  }
  for (const auto& r : m.halfedge_records()) {
    encode_halfedge(r, p);
    p += kHalfEdgeBytes;
  }
  for (const auto& r : m.face_records()) {
    encode_face(r, p);
    p += kFaceBytes;
  }
  for (VertexId v : m.free_vertices()) {
    put_u32(p, v.idx);
    p += kIdBytes;
  }
  for (HalfEdgeId h : m.free_halfedges()) {
    put_u32(p, h.idx);
    p += kIdBytes;
  }
  for (FaceId f : m.free_faces()) {
    put_u32(p, f.idx);
    p += kIdBytes;
  }
}

std::vector<std::uint8_t> serialize(const Mesh& m) {
  std::vector<std::uint8_t> out;
  serialize_into(m, out);
  return out;
}

namespace {

using base::ErrorKind;

// Errors of the decoder: "mesh bytes at offset 61: half-edge 2 next: id 900 out of
// range (12 slots)".
base::Error bytes_error(ErrorKind kind, std::uint64_t offset, std::string field,
                        std::string expected, std::string got) {
  return base::Error{
      kind,          "mesh bytes", base::at_offset(offset), std::move(field), std::move(expected),
      std::move(got)};
}
base::Error bytes_error(std::uint64_t offset, std::string why) {
  return base::Error{ErrorKind::bad_value, "mesh bytes", base::at_offset(offset), std::move(why)};
}

struct Counts {
  std::uint32_t nv, nh, nf, nfv, nfh, nff;
};

// Header: magic, version, parameters, counts; each section's length against the bytes
// (in 64-bit arithmetic, before any allocation) and nothing after the last one.
base::Status decode_header(std::span<const std::uint8_t> bytes, TessellationParams& p, Counts& c) {
  const std::uint8_t* b = bytes.data();
  if (bytes.size() < kHeaderBytes) {
    return bytes_error(ErrorKind::truncated_header, 0, "header", std::to_string(kHeaderBytes),
                       std::to_string(bytes.size()));
  }
  if (std::memcmp(b, kMeshMagic, 4) != 0)
    return bytes_error(ErrorKind::bad_value, 0, "magic", "\"IMCM\"", "");
  if (const std::uint32_t v = get_u32(b + 4); v != kMeshFormatVersion) {
    return bytes_error(ErrorKind::bad_version, 4, "version", std::to_string(kMeshFormatVersion),
                       std::to_string(v));
  }
  p.edge_length = get_f32(b + 8);
  p.split_ratio = get_f32(b + 12);
  p.collapse_ratio = get_f32(b + 16);
  p.relax_weight = get_f32(b + 20);
  p.max_passes = get_u32(b + 24);
  p.max_operations = get_u32(b + 28);
  if (!(std::isfinite(p.edge_length) && p.edge_length > 0.0f)) {
    return bytes_error(ErrorKind::bad_value, 8, "edge_length", "a finite number > 0",
                       std::to_string(p.edge_length));
  }
  if (!(std::isfinite(p.split_ratio) && std::isfinite(p.collapse_ratio) &&
        p.collapse_ratio > 0.0f && p.collapse_ratio < p.split_ratio)) {
    return bytes_error(ErrorKind::bad_value, 12, "split/collapse ratios", "0 < collapse < split",
                       "");
  }
  if (!(p.relax_weight >= 0.0f && p.relax_weight <= 1.0f))
    return bytes_error(ErrorKind::bad_value, 20, "relax_weight", "a number in [0, 1]", "");
  c = {get_u32(b + 32), get_u32(b + 36), get_u32(b + 40),
       get_u32(b + 44), get_u32(b + 48), get_u32(b + 52)};
  struct Section {
    const char* name;
    std::uint64_t bytes;
  };
  const Section sections[] = {{"vertex records", std::uint64_t{kVertexBytes} * c.nv},
                              {"half-edge records", std::uint64_t{kHalfEdgeBytes} * c.nh},
                              {"face records", std::uint64_t{kFaceBytes} * c.nf},
                              {"vertex free list", std::uint64_t{kIdBytes} * c.nfv},
                              {"half-edge free list", std::uint64_t{kIdBytes} * c.nfh},
                              {"face free list", std::uint64_t{kIdBytes} * c.nff}};
  std::uint64_t offset = kHeaderBytes;
  for (const Section& s : sections) {
    if (s.bytes > bytes.size() - offset) {
      return bytes_error(ErrorKind::truncated_body, offset, s.name, std::to_string(s.bytes),
                         std::to_string(bytes.size() - offset));
    }
    offset += s.bytes;
  }
  if (offset != bytes.size()) {
    return bytes_error(ErrorKind::trailing_bytes, offset, "the face free list", "",
                       std::to_string(bytes.size() - offset));
  }
  return base::Ok{};
}

bool bad_id(std::uint32_t id, std::uint32_t slots, bool allow_invalid) {
  return id >= slots && !(allow_invalid && id == 0xFFFFFFFFu);
}
base::Error id_error(std::size_t off, const std::string& field, std::uint32_t id,
                     std::uint32_t slots) {
  return bytes_error(off, field + ": id " + std::to_string(id) + " out of range (" +
                              std::to_string(slots) + " slots)");
}
base::Error flag_error(std::size_t off, const std::string& what, std::uint8_t flags,
                       std::uint8_t allowed) {
  return bytes_error(off, what + " flags: unknown bits " + std::to_string(flags & ~allowed));
}

// The record arrays and free lists, every id in range and no unknown flag bit. Tight
// decode loops: a failed check leaves the loop and the message is built once, from the
// record's offset. `o` advances over the bytes read.
class RecordDecoder {
 public:
  RecordDecoder(const std::uint8_t* bytes, const Counts& c) : b_(bytes), c_(c) {}

  base::Status vertices(std::vector<Mesh::VertexRec>& vs) {
    vs.resize(c_.nv);
    for (std::uint32_t i = 0; i < c_.nv; ++i, o_ += kVertexBytes) {
      Mesh::VertexRec& r = vs[i];
      const std::uint8_t* q = b_ + o_;
      r.position = {get_f32(q), get_f32(q + 4), get_f32(q + 8)};
      r.color = {get_f32(q + 12), get_f32(q + 16), get_f32(q + 20), get_f32(q + 24)};
      r.uv = {get_f32(q + 28), get_f32(q + 32)};
      r.out = HalfEdgeId(get_u32(q + 36));
      r.deleted = (q[40] & kFlagDeleted) != 0;
      if (bad_id(r.out.idx, c_.nh, true)) [[unlikely]] {
        return id_error(o_ + 36, "vertex " + std::to_string(i) + " halfedge", r.out.idx, c_.nh);
      }
      if ((q[40] & ~kFlagDeleted) != 0) [[unlikely]] {
        return flag_error(o_ + 40, "vertex " + std::to_string(i), q[40], kFlagDeleted);
      }
    }
    return base::Ok{};
  }

  base::Status halfedges(std::vector<Mesh::HalfEdgeRec>& hs) {
    hs.resize(c_.nh);
    for (std::uint32_t i = 0; i < c_.nh; ++i, o_ += kHalfEdgeBytes) {
      Mesh::HalfEdgeRec& r = hs[i];
      const std::uint8_t* q = b_ + o_;
      r.origin = VertexId(get_u32(q));
      r.next = HalfEdgeId(get_u32(q + 4));
      r.prev = HalfEdgeId(get_u32(q + 8));
      r.mate = HalfEdgeId(get_u32(q + 12));
      r.face = FaceId(get_u32(q + 16));
      r.deleted = (q[20] & kFlagDeleted) != 0;
      r.sharp = (q[20] & kFlagSharp) != 0;
      if (bad_id(r.origin.idx, c_.nv, true) || bad_id(r.next.idx, c_.nh, true) ||
          bad_id(r.prev.idx, c_.nh, true) || bad_id(r.mate.idx, c_.nh, true) ||
          bad_id(r.face.idx, c_.nf, true) || (q[20] & ~(kFlagDeleted | kFlagSharp)) != 0)
          [[unlikely]] {
        return halfedge_error(i, r, q);
      }
    }
    return base::Ok{};
  }

  base::Status faces(std::vector<Mesh::FaceRec>& fs) {
    fs.resize(c_.nf);
    for (std::uint32_t i = 0; i < c_.nf; ++i, o_ += kFaceBytes) {
      const std::uint8_t* q = b_ + o_;
      fs[i].halfedge = HalfEdgeId(get_u32(q));
      fs[i].deleted = (q[4] & kFlagDeleted) != 0;
      if (bad_id(fs[i].halfedge.idx, c_.nh, true)) [[unlikely]] {
        return id_error(o_, "face " + std::to_string(i) + " halfedge", fs[i].halfedge.idx, c_.nh);
      }
      if ((q[4] & ~kFlagDeleted) != 0) [[unlikely]]
        return flag_error(o_ + 4, "face " + std::to_string(i), q[4], kFlagDeleted);
    }
    return base::Ok{};
  }

  template <class IdT>
  base::Status free_list(std::vector<IdT>& list, std::uint32_t count, std::uint32_t slots,
                         const char* name) {
    list.resize(count);
    for (std::uint32_t i = 0; i < count; ++i, o_ += kIdBytes) {
      list[i] = IdT(get_u32(b_ + o_));
      if (bad_id(list[i].idx, slots, false)) [[unlikely]]
        return id_error(o_, std::string(name) + "[" + std::to_string(i) + "]", list[i].idx, slots);
    }
    return base::Ok{};
  }

 private:
  base::Error halfedge_error(std::uint32_t i, const Mesh::HalfEdgeRec& r, const std::uint8_t* q) {
    const std::string name = "half-edge " + std::to_string(i);
    if (bad_id(r.origin.idx, c_.nv, true))
      return id_error(o_, name + " origin", r.origin.idx, c_.nv);
    if (bad_id(r.next.idx, c_.nh, true)) return id_error(o_ + 4, name + " next", r.next.idx, c_.nh);
    if (bad_id(r.prev.idx, c_.nh, true)) return id_error(o_ + 8, name + " prev", r.prev.idx, c_.nh);
    if (bad_id(r.mate.idx, c_.nh, true))
      return id_error(o_ + 12, name + " mate", r.mate.idx, c_.nh);
    if (bad_id(r.face.idx, c_.nf, true))
      return id_error(o_ + 16, name + " face", r.face.idx, c_.nf);
    return flag_error(o_ + 20, name, q[20], kFlagDeleted | kFlagSharp);
  }

  const std::uint8_t* b_;
  const Counts& c_;
  std::size_t o_ = kHeaderBytes;
};

}  // namespace

base::Result<Mesh> deserialize(std::span<const std::uint8_t> bytes) {
  return deserialize(bytes, Mesh{});
}

base::Result<Mesh> deserialize(std::span<const std::uint8_t> bytes, Mesh&& spare) {
  TessellationParams p;
  Counts c{};
  if (base::Status header = decode_header(bytes, p, c); !header) return std::move(header).error();

  std::vector<Mesh::VertexRec> vs;
  std::vector<Mesh::HalfEdgeRec> hs;
  std::vector<Mesh::FaceRec> fs;
  spare.release_storage(vs, hs, fs);  // its capacity: no fresh pages to fault in
  std::vector<VertexId> fv;
  std::vector<HalfEdgeId> fh;
  std::vector<FaceId> ff;
  RecordDecoder d(bytes.data(), c);
  base::Status s = d.vertices(vs);
  if (s) s = d.halfedges(hs);
  if (s) s = d.faces(fs);
  if (s) s = d.free_list(fv, c.nfv, c.nv, "vertex free list");
  if (s) s = d.free_list(fh, c.nfh, c.nh, "half-edge free list");
  if (s) s = d.free_list(ff, c.nff, c.nf, "face free list");
  if (!s) return std::move(s).error();
  // The structure: validate()'s invariants on the decoded arrays (mesh/validate.h),
  // bounds-checked, stopping at the first violation.
  const ValidationReport structure =
      validate_records({vs, hs, fs, fv, fh, ff, std::nullopt}, ValidateOptions{true, 1, true});
  if (!structure.ok()) {
    return base::Error{
        ErrorKind::bad_structure, "mesh bytes", {}, "structure: " + structure.violations.front()};
  }

  Mesh& m = spare;
  m.assign(std::move(vs), std::move(hs), std::move(fs), std::move(fv), std::move(fh), std::move(ff),
           p);
  // The bytes just read are serialize(m) exactly (every field round-trips and unknown
  // flag bits were refused), so the state hash's chunk hashes come from them directly.
  seed_state_hash(m, bytes);
  return std::move(m);
}

}  // namespace imc::mesh
