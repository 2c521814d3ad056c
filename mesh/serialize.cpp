// Canonical mesh bytes: encoder and checked decoder (see serialize.h, docs/mesh_format.md).
#include "mesh/serialize.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <string>

#include "mesh/validate.h"

namespace imc::mesh {

namespace {

inline void put_u32(std::uint8_t* p, std::uint32_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
  p[2] = static_cast<std::uint8_t>(v >> 16);
  p[3] = static_cast<std::uint8_t>(v >> 24);
}
inline void put_f32(std::uint8_t* p, float f) { put_u32(p, std::bit_cast<std::uint32_t>(f)); }
inline std::uint32_t get_u32(const std::uint8_t* p) {
  return std::uint32_t{p[0]} | (std::uint32_t{p[1]} << 8) | (std::uint32_t{p[2]} << 16) |
         (std::uint32_t{p[3]} << 24);
}
inline float get_f32(const std::uint8_t* p) { return std::bit_cast<float>(get_u32(p)); }

std::string at(std::size_t offset) { return "mesh bytes: offset " + std::to_string(offset) + ": "; }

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
  std::uint8_t* p = out.data();
  encode_header(m, p);
  p += kHeaderBytes;
  for (const auto& r : m.vertex_records()) { encode_vertex(r, p); p += kVertexBytes; }
  for (const auto& r : m.halfedge_records()) { encode_halfedge(r, p); p += kHalfEdgeBytes; }
  for (const auto& r : m.face_records()) { encode_face(r, p); p += kFaceBytes; }
  for (VertexId v : m.free_vertices()) { put_u32(p, v.idx); p += kIdBytes; }
  for (HalfEdgeId h : m.free_halfedges()) { put_u32(p, h.idx); p += kIdBytes; }
  for (FaceId f : m.free_faces()) { put_u32(p, f.idx); p += kIdBytes; }
}

std::vector<std::uint8_t> serialize(const Mesh& m) {
  std::vector<std::uint8_t> out;
  serialize_into(m, out);
  return out;
}

Result<Mesh> deserialize(std::span<const std::uint8_t> bytes) {
  using R = Result<Mesh>;
  const std::uint8_t* b = bytes.data();
  if (bytes.size() < kHeaderBytes) {
    return R::failure(at(0) + "header: truncated, need " + std::to_string(kHeaderBytes) + " bytes, got " +
                      std::to_string(bytes.size()));
  }
  if (std::memcmp(b, kMeshMagic, 4) != 0) return R::failure(at(0) + "magic: expected \"IMCM\"");
  if (const std::uint32_t v = get_u32(b + 4); v != kMeshFormatVersion) {
    return R::failure(at(4) + "version: expected " + std::to_string(kMeshFormatVersion) + ", got " + std::to_string(v));
  }
  TessellationParams p;
  p.edge_length = get_f32(b + 8);
  p.split_ratio = get_f32(b + 12);
  p.collapse_ratio = get_f32(b + 16);
  p.relax_weight = get_f32(b + 20);
  p.max_passes = get_u32(b + 24);
  p.max_operations = get_u32(b + 28);
  if (!(std::isfinite(p.edge_length) && p.edge_length > 0.0f)) {
    return R::failure(at(8) + "edge_length: expected a finite number > 0, got " + std::to_string(p.edge_length));
  }
  if (!(std::isfinite(p.split_ratio) && std::isfinite(p.collapse_ratio) && p.collapse_ratio > 0.0f &&
        p.collapse_ratio < p.split_ratio)) {
    return R::failure(at(12) + "split/collapse ratios: expected 0 < collapse < split");
  }
  if (!(p.relax_weight >= 0.0f && p.relax_weight <= 1.0f)) {
    return R::failure(at(20) + "relax_weight: expected a number in [0, 1]");
  }
  const std::uint32_t nv = get_u32(b + 32), nh = get_u32(b + 36), nf = get_u32(b + 40);
  const std::uint32_t nfv = get_u32(b + 44), nfh = get_u32(b + 48), nff = get_u32(b + 52);

  // Section sizes in 64 bits: a corrupt count can never overflow or over-allocate.
  struct Section {
    const char* name;
    std::uint64_t bytes;
  };
  const Section sections[] = {{"vertex records", std::uint64_t{kVertexBytes} * nv},
                              {"half-edge records", std::uint64_t{kHalfEdgeBytes} * nh},
                              {"face records", std::uint64_t{kFaceBytes} * nf},
                              {"vertex free list", std::uint64_t{kIdBytes} * nfv},
                              {"half-edge free list", std::uint64_t{kIdBytes} * nfh},
                              {"face free list", std::uint64_t{kIdBytes} * nff}};
  std::uint64_t offset = kHeaderBytes;
  for (const Section& s : sections) {
    if (s.bytes > bytes.size() - offset) {
      return R::failure(at(offset) + s.name + ": truncated, need " + std::to_string(s.bytes) + " bytes, got " +
                        std::to_string(bytes.size() - offset));
    }
    offset += s.bytes;
  }
  if (offset != bytes.size()) {
    return R::failure(at(offset) + "end: " + std::to_string(bytes.size() - offset) + " trailing bytes");
  }

  std::string err;
  auto check_id = [&](std::size_t off, const std::string& field, std::uint32_t id, std::uint32_t slots,
                      bool allow_invalid) {
    if (!err.empty()) return;
    if (id == 0xFFFFFFFFu && allow_invalid) return;
    if (id >= slots) {
      err = at(off) + field + ": id " + std::to_string(id) + " out of range (" + std::to_string(slots) + " slots)";
    }
  };
  auto check_flags = [&](std::size_t off, const std::string& what, std::uint8_t flags, std::uint8_t allowed) {
    if (err.empty() && (flags & ~allowed) != 0) {
      err = at(off) + what + " flags: unknown bits " + std::to_string(flags & ~allowed);
    }
  };

  std::size_t o = kHeaderBytes;
  std::vector<Mesh::VertexRec> vs(nv);
  for (std::uint32_t i = 0; i < nv && err.empty(); ++i, o += kVertexBytes) {
    Mesh::VertexRec& r = vs[i];
    const std::uint8_t* q = b + o;
    r.position = {get_f32(q), get_f32(q + 4), get_f32(q + 8)};
    r.color = {get_f32(q + 12), get_f32(q + 16), get_f32(q + 20), get_f32(q + 24)};
    r.uv = {get_f32(q + 28), get_f32(q + 32)};
    r.out = HalfEdgeId(get_u32(q + 36));
    r.deleted = (q[40] & kFlagDeleted) != 0;
    const std::string name = "vertex " + std::to_string(i);
    check_id(o + 36, name + " halfedge", r.out.idx, nh, true);
    check_flags(o + 40, name, q[40], kFlagDeleted);
  }
  std::vector<Mesh::HalfEdgeRec> hs(err.empty() ? nh : 0);
  for (std::uint32_t i = 0; i < hs.size() && err.empty(); ++i, o += kHalfEdgeBytes) {
    Mesh::HalfEdgeRec& r = hs[i];
    const std::uint8_t* q = b + o;
    r.origin = VertexId(get_u32(q));
    r.next = HalfEdgeId(get_u32(q + 4));
    r.prev = HalfEdgeId(get_u32(q + 8));
    r.mate = HalfEdgeId(get_u32(q + 12));
    r.face = FaceId(get_u32(q + 16));
    r.deleted = (q[20] & kFlagDeleted) != 0;
    r.sharp = (q[20] & kFlagSharp) != 0;
    const std::string name = "half-edge " + std::to_string(i);
    check_id(o, name + " origin", r.origin.idx, nv, true);
    check_id(o + 4, name + " next", r.next.idx, nh, true);
    check_id(o + 8, name + " prev", r.prev.idx, nh, true);
    check_id(o + 12, name + " mate", r.mate.idx, nh, true);
    check_id(o + 16, name + " face", r.face.idx, nf, true);
    check_flags(o + 20, name, q[20], kFlagDeleted | kFlagSharp);
  }
  std::vector<Mesh::FaceRec> fs(err.empty() ? nf : 0);
  for (std::uint32_t i = 0; i < fs.size() && err.empty(); ++i, o += kFaceBytes) {
    const std::uint8_t* q = b + o;
    fs[i].halfedge = HalfEdgeId(get_u32(q));
    fs[i].deleted = (q[4] & kFlagDeleted) != 0;
    const std::string name = "face " + std::to_string(i);
    check_id(o, name + " halfedge", fs[i].halfedge.idx, nh, true);
    check_flags(o + 4, name, q[4], kFlagDeleted);
  }
  auto read_list = [&](auto tag, std::uint32_t count, std::uint32_t slots, const char* name) {
    using IdT = decltype(tag);
    std::vector<IdT> list;
    if (!err.empty()) return list;
    list.reserve(count);
    for (std::uint32_t i = 0; i < count && err.empty(); ++i, o += kIdBytes) {
      list.push_back(IdT(get_u32(b + o)));
      check_id(o, std::string(name) + "[" + std::to_string(i) + "]", list.back().idx, slots, false);
    }
    return list;
  };
  auto fv = read_list(VertexId{}, nfv, nv, "vertex free list");
  auto fh = read_list(HalfEdgeId{}, nfh, nh, "half-edge free list");
  auto ff = read_list(FaceId{}, nff, nf, "face free list");
  if (!err.empty()) return R::failure(err);

  Mesh m;
  m.assign(std::move(vs), std::move(hs), std::move(fs), std::move(fv), std::move(fh), std::move(ff), p);
  const ValidationReport report = validate(m);
  if (!report.ok()) return R::failure("mesh bytes: structure: " + report.violations.front());
  return m;
}

}  // namespace imc::mesh
