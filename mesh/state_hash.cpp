// Chunked XXH3 state hash (see state_hash.h and docs/mesh_format.md §4).
#include "mesh/state_hash.h"

#include <array>
#include <bit>
#include <cstring>
#include <string>
#include <vector>

#include <xxhash.h>

#include "mesh/serialize.h"

namespace imc::mesh {

namespace {

constexpr std::uint32_t kChunk = Mesh::kHashChunk;

void put_u64(std::uint8_t* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

// Hash of chunk `c` of a record array, encoding at most kChunk records into a buffer.
template <class Rec, class Enc>
std::uint64_t hash_chunk(std::span<const Rec> recs, std::size_t c, std::size_t rec_bytes, Enc enc) {
  std::array<std::uint8_t, kChunk * kVertexBytes> buf;  // the largest record
  const std::size_t begin = c * kChunk;
  const std::size_t end = std::min(recs.size(), begin + kChunk);
  std::uint8_t* p = buf.data();
  for (std::size_t i = begin; i < end; ++i, p += rec_bytes) enc(recs[i], p);
  return XXH3_64bits(buf.data(), static_cast<std::size_t>(p - buf.data()));
}

template <class IdT>
void encode_id(const IdT& id, std::uint8_t* p) {
  p[0] = static_cast<std::uint8_t>(id.idx);
  p[1] = static_cast<std::uint8_t>(id.idx >> 8);
  p[2] = static_cast<std::uint8_t>(id.idx >> 16);
  p[3] = static_cast<std::uint8_t>(id.idx >> 24);
}

std::size_t chunks(std::size_t n) {
  return (n + kChunk - 1) / kChunk;
}

// Brings one cache up to date (rehashing only dirty chunks).
template <class Rec, class Enc>
void refresh(Mesh::ChunkHashes& cache, std::span<const Rec> recs, std::size_t rec_bytes, Enc enc) {
  const std::size_t n = chunks(recs.size());
  cache.hash.resize(n, 0);
  cache.dirty.resize(n, 1);
  for (std::size_t c = 0; c < n; ++c) {
    if (cache.dirty[c]) {
      cache.hash[c] = hash_chunk(recs, c, rec_bytes, enc);
      cache.dirty[c] = 0;
    }
  }
}

// Appends the chunk hashes of one array to the manifest, from scratch.
template <class Rec, class Enc>
void append_fresh(std::span<const Rec> recs, std::size_t rec_bytes, Enc enc,
                  std::vector<std::uint8_t>& manifest) {
  const std::size_t n = chunks(recs.size());
  const std::size_t at = manifest.size();
  manifest.resize(at + 8 * n);
  for (std::size_t c = 0; c < n; ++c)
    put_u64(manifest.data() + at + 8 * c, hash_chunk(recs, c, rec_bytes, enc));
}

std::uint64_t compute_fresh(const Mesh& m) {
  std::vector<std::uint8_t> manifest(kHeaderBytes);
  encode_header(m, manifest.data());
  append_fresh(m.vertex_records(), kVertexBytes, encode_vertex, manifest);
  append_fresh(m.halfedge_records(), kHalfEdgeBytes, encode_halfedge, manifest);
  append_fresh(m.face_records(), kFaceBytes, encode_face, manifest);
  append_fresh(m.free_vertices(), kIdBytes, encode_id<VertexId>, manifest);
  append_fresh(m.free_halfedges(), kIdBytes, encode_id<HalfEdgeId>, manifest);
  append_fresh(m.free_faces(), kIdBytes, encode_id<FaceId>, manifest);
  return XXH3_64bits(manifest.data(), manifest.size());
}

std::uint64_t compute_cached(const Mesh& m) {
  Mesh::HashCache& cache = m.hash_cache();
  refresh(cache.vertices, m.vertex_records(), kVertexBytes, encode_vertex);
  refresh(cache.halfedges, m.halfedge_records(), kHalfEdgeBytes, encode_halfedge);
  refresh(cache.faces, m.face_records(), kFaceBytes, encode_face);
  refresh(cache.free_vertices, m.free_vertices(), kIdBytes, encode_id<VertexId>);
  refresh(cache.free_halfedges, m.free_halfedges(), kIdBytes, encode_id<HalfEdgeId>);
  refresh(cache.free_faces, m.free_faces(), kIdBytes, encode_id<FaceId>);
  const Mesh::ChunkHashes* arrays[] = {&cache.vertices,       &cache.halfedges,
                                       &cache.faces,          &cache.free_vertices,
                                       &cache.free_halfedges, &cache.free_faces};
  std::array<std::uint8_t, kHeaderBytes> header;
  encode_header(m, header.data());
  // XXH3 streaming equals the one-shot hash of the concatenation. On a little-endian
  // host the cached u64 arrays already are the manifest bytes.
  XXH3_state_t state;
  XXH3_64bits_reset(&state);
  XXH3_64bits_update(&state, header.data(), header.size());
  std::vector<std::uint8_t> le;
  for (const Mesh::ChunkHashes* a : arrays) {
    if constexpr (std::endian::native == std::endian::little) {
      XXH3_64bits_update(&state, a->hash.data(), 8 * a->hash.size());
    } else {
      le.resize(8 * a->hash.size());
      for (std::size_t c = 0; c < a->hash.size(); ++c) put_u64(le.data() + 8 * c, a->hash[c]);
      XXH3_64bits_update(&state, le.data(), le.size());
    }
  }
  return XXH3_64bits_digest(&state);
}

std::uint32_t get_u32(const std::uint8_t* p) {
  return std::uint32_t{p[0]} | (std::uint32_t{p[1]} << 8) | (std::uint32_t{p[2]} << 16) |
         (std::uint32_t{p[3]} << 24);
}

}  // namespace

std::uint64_t state_hash(const Mesh& mesh) {
  return compute_cached(mesh);
}

std::uint64_t full_state_hash(const Mesh& mesh) {
  return compute_fresh(mesh);
}

base::Result<std::uint64_t> hash_of_bytes(std::span<const std::uint8_t> bytes) {
  if (bytes.size() < kHeaderBytes) {
    return base::Error{base::ErrorKind::truncated_header,
                       "mesh bytes",
                       base::at_offset(0),
                       "header",
                       std::to_string(kHeaderBytes),
                       std::to_string(bytes.size())};
  }
  const std::uint64_t counts[6] = {get_u32(bytes.data() + 32), get_u32(bytes.data() + 36),
                                   get_u32(bytes.data() + 40), get_u32(bytes.data() + 44),
                                   get_u32(bytes.data() + 48), get_u32(bytes.data() + 52)};
  const std::uint64_t sizes[6] = {kVertexBytes, kHalfEdgeBytes, kFaceBytes,
                                  kIdBytes,     kIdBytes,       kIdBytes};
  std::uint64_t total = kHeaderBytes;
  for (int s = 0; s < 6; ++s) total += counts[s] * sizes[s];
  if (total != bytes.size()) {
    return base::Error{base::ErrorKind::size_mismatch,
                       "mesh bytes",
                       base::at_offset(32),
                       "size",
                       std::to_string(total),
                       std::to_string(bytes.size())};
  }
  std::vector<std::uint8_t> manifest(bytes.begin(), bytes.begin() + kHeaderBytes);
  std::size_t o = kHeaderBytes;
  for (int s = 0; s < 6; ++s) {
    for (std::uint64_t begin = 0; begin < counts[s]; begin += kChunk) {
      const std::uint64_t n = std::min<std::uint64_t>(kChunk, counts[s] - begin);
      const std::size_t len = static_cast<std::size_t>(n * sizes[s]);
      const std::size_t at = manifest.size();
      manifest.resize(at + 8);
      put_u64(manifest.data() + at, XXH3_64bits(bytes.data() + o, len));
      o += len;
    }
  }
  return XXH3_64bits(manifest.data(), manifest.size());
}

void seed_state_hash(const Mesh& m, std::span<const std::uint8_t> bytes) {
  Mesh::HashCache& cache = m.hash_cache();
  Mesh::ChunkHashes* arrays[] = {&cache.vertices,      &cache.halfedges,      &cache.faces,
                                 &cache.free_vertices, &cache.free_halfedges, &cache.free_faces};
  const std::size_t counts[6] = {
      m.vertex_slots(),         m.halfedge_slots(),        m.face_slots(),
      m.free_vertices().size(), m.free_halfedges().size(), m.free_faces().size()};
  const std::size_t sizes[6] = {kVertexBytes, kHalfEdgeBytes, kFaceBytes,
                                kIdBytes,     kIdBytes,       kIdBytes};
  std::size_t o = kHeaderBytes;
  for (int s = 0; s < 6; ++s) {
    Mesh::ChunkHashes& a = *arrays[s];
    const std::size_t n = chunks(counts[s]);
    a.hash.resize(n);
    a.dirty.assign(n, 0);
    for (std::size_t c = 0; c < n; ++c) {
      const std::size_t len = std::min<std::size_t>(kChunk, counts[s] - c * kChunk) * sizes[s];
      a.hash[c] = o + len <= bytes.size() ? XXH3_64bits(bytes.data() + o, len) : 0;
      if (o + len > bytes.size()) a.dirty[c] = 1;  // not the mesh's bytes: leave it to refresh
      o += len;
    }
  }
}

}  // namespace imc::mesh
