// Canonical bytes, deserialisation errors and the state hash (mesh/serialize.h,
// mesh/state_hash.h).
#include <doctest/doctest.h>

#include <cstring>

#include "base/rng.h"
#include "mesh/serialize.h"
#include "mesh/state_hash.h"
#include "mesh/validate.h"
#include "tests/mesh/core_fixtures.h"

using namespace imc::mesh;

namespace {

Mesh sample() {
  Mesh m = fixtures::grid(3);
  m.set_color(VertexId(5), {0.25f, 0.5f, 0.75f, 1.0f});
  m.set_uv(VertexId(6), {0.125f, -2.0f});
  m.set_sharp(m.find_halfedge(VertexId(5), VertexId(6)), true);
  const VertexId extra = m.add_vertex({9, 9, 9});
  m.delete_vertex(extra);
  TessellationParams p = m.params();
  p.max_passes = 9;
  m.set_params(p);
  return m;
}

void put_u32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}

std::string error_of(const std::vector<std::uint8_t>& b) {
  return deserialize(b).error().message();
}

}  // namespace

TEST_CASE("serialize: layout and size") {
  const Mesh m = sample();
  const auto bytes = serialize(m);
  CHECK(bytes.size() == serialized_size(m));
  CHECK(bytes.size() == 56 + 41 * 17 + 21 * 54 + 5 * 18 + 4 * 1);
  CHECK(std::memcmp(bytes.data(), "IMCM", 4) == 0);
  CHECK(bytes[4] == 1);
  // Vertex 5 colour green channel at record offset 16: 0.5f = 0x3F000000.
  const std::size_t v5 = 56 + 41 * 5;
  CHECK(bytes[v5 + 16 + 3] == 0x3F);
  CHECK(bytes[v5 + 16 + 2] == 0x00);
}

TEST_CASE("serialize: round trip is bit-identical and keeps every field") {
  const Mesh m = sample();
  const auto bytes = serialize(m);
  auto back = deserialize(bytes);
  REQUIRE(back.ok());
  CHECK(serialize(*back) == bytes);
  CHECK(back->params() == m.params());
  CHECK(back->color(VertexId(5)) == glm::vec4(0.25f, 0.5f, 0.75f, 1.0f));
  CHECK(back->is_sharp(back->find_halfedge(VertexId(6), VertexId(5))));
  CHECK(std::vector<VertexId>(back->free_vertices().begin(), back->free_vertices().end()) ==
        std::vector<VertexId>{VertexId(16)});
  CHECK(state_hash(*back) == state_hash(m));
  // Reuse order of free slots survives the round trip.
  Mesh a = m, b = *back;
  CHECK(a.add_vertex({1, 2, 3}) == b.add_vertex({1, 2, 3}));
  CHECK(serialize(a) == serialize(b));
}

TEST_CASE("serialize: equal states give equal bytes, any change differs") {
  CHECK(serialize(sample()) == serialize(sample()));
  Mesh m = sample();
  const auto h0 = state_hash(m);
  m.set_position(VertexId(3), m.position(VertexId(3)) + glm::vec3(0, 1e-7f, 0));
  CHECK(state_hash(m) != h0);
  Mesh n = sample();
  TessellationParams p = n.params();
  p.edge_length *= 2.0f;
  n.set_params(p);
  CHECK(state_hash(n) != h0);
}

TEST_CASE("state hash: incremental, full and from-bytes agree; golden value") {
  Mesh m = sample();
  const auto bytes = serialize(m);
  CHECK(state_hash(m) == full_state_hash(m));
  CHECK(hash_of_bytes(bytes).value() == full_state_hash(m));
  // Regression golden: the hash of sample() in format version 1. It changes only if
  // the canonical format or the fixture changes; then bump the format version.
  CHECK(full_state_hash(m) == 0x7204b9576e5c6981ull);
  imc::base::Rng rng(7);
  for (int i = 0; i < 3000; ++i) {
    const VertexId v(rng.below(m.vertex_slots()));
    switch (rng.below(4)) {
      case 0:
        if (m.is_live(v)) m.set_position(v, {rng.unit(), rng.unit(), rng.unit()});
        break;
      case 1:
        if (m.is_live(v)) m.set_color(v, {rng.unit(), 0, 0, 1});
        break;
      case 2:
        m.delete_vertex(m.add_vertex({rng.unit(), 0, 0}));
        break;
      default:
        (void)m.add_vertex({0, rng.unit(), 0});
        break;
    }
    if (i % 97 == 0) REQUIRE(state_hash(m) == full_state_hash(m));
  }
  CHECK(state_hash(m) == full_state_hash(m));
  CHECK(hash_of_bytes(serialize(m)).value() == state_hash(m));
  const Mesh copy = m;
  CHECK(state_hash(copy) == state_hash(m));
}

TEST_CASE("deserialize: header errors name offset and field") {
  const auto good = serialize(sample());
  CHECK(error_of(std::vector<std::uint8_t>(good.begin(), good.begin() + 20)) ==
        "mesh bytes at offset 0: truncated header: need 56 bytes for header, 20 left");
  auto b = good;
  b[1] = 'X';
  CHECK(error_of(b) == "mesh bytes at offset 0: magic: expected \"IMCM\"");
  b = good;
  put_u32(b, 4, 7);
  CHECK(error_of(b) == "mesh bytes at offset 4: unsupported version: expected 1, got 7");
  b = good;
  put_u32(b, 8, 0xBF800000u);  // -1.0f
  CHECK(error_of(b) ==
        "mesh bytes at offset 8: edge_length: expected a finite number > 0, got -1.000000");
  b = good;
  put_u32(b, 16, 0x40000000u);  // collapse ratio 2 > split ratio
  CHECK(error_of(b) ==
        "mesh bytes at offset 12: split/collapse ratios: expected 0 < collapse < split");
}

TEST_CASE("deserialize: section sizes, ids and flags") {
  const auto good = serialize(sample());
  CHECK(error_of(std::vector<std::uint8_t>(good.begin(), good.end() - 3)) ==
        "mesh bytes at offset 1977: truncated body: need 4 bytes for vertex free list, 1 left");
  auto b = good;
  put_u32(b, 32, 0x7FFFFFFFu);  // absurd vertex count: rejected before any allocation
  CHECK(error_of(b) ==
        "mesh bytes at offset 56: truncated body: need 88046829527 bytes for vertex records, "
        "1925 left");
  b = good;
  b.push_back(0);
  CHECK(error_of(b) == "mesh bytes at offset 1981: 1 trailing bytes after the face free list");
  b = good;
  const std::size_t h2 = 56 + 41 * 17 + 21 * 2;
  put_u32(b, h2 + 4, 900);
  CHECK(error_of(b) == "mesh bytes at offset " + std::to_string(h2 + 4) +
                           ": half-edge 2 next: id 900 out of range (54 slots)");
  b = good;
  b[h2 + 20] = 0x80;
  CHECK(error_of(b) == "mesh bytes at offset " + std::to_string(h2 + 20) +
                           ": half-edge 2 flags: unknown bits 128");
  b = good;
  put_u32(b, good.size() - 4, 3);  // free list names a live vertex
  CHECK(error_of(b) == "mesh bytes: structure: vertex free list[0]: vertex 3 is not deleted");
  b = good;
  put_u32(b, h2 - 21 + 12, 0xFFFFFFFFu);  // drop the mate of interior half-edge 1
  CHECK(error_of(b) == "mesh bytes: structure: half-edge 3: mate(mate) is invalid, expected 3");
}

TEST_CASE("deserialize: random corruption never crashes and never yields an invalid mesh") {
  const auto good = serialize(fixtures::icosphere(1));
  imc::base::Rng rng(11);
  int accepted = 0;
  for (int i = 0; i < 3000; ++i) {
    auto b = good;
    const int flips = 1 + static_cast<int>(rng.below(4));
    for (int k = 0; k < flips; ++k)
      b[rng.below(static_cast<std::uint32_t>(b.size()))] ^=
          static_cast<std::uint8_t>(1u << rng.below(8));
    if (rng.below(4) == 0) b.resize(rng.below(static_cast<std::uint32_t>(b.size())));
    auto r = deserialize(b);
    if (r.ok()) {
      ++accepted;
      CHECK(validate(*r).ok());
      CHECK(serialize(*r) == b);
      CHECK(state_hash(*r) == full_state_hash(*r));  // chunk hashes seeded from the bytes
    } else {
      CHECK(r.error().message().starts_with("mesh bytes"));
    }
  }
  CHECK(accepted < 3000);
}

TEST_CASE("deserialize: seeded hash chunks and a spare mesh's memory give the same mesh") {
  Mesh m = fixtures::icosphere(3);
  imc::base::Rng rng(5);
  for (int i = 0; i < 40; ++i)
    m.delete_vertex(m.add_vertex({rng.unit(), 0, 0}));  // free-list entries
  const auto bytes = serialize(m);
  auto plain = deserialize(bytes);
  REQUIRE(plain.ok());
  CHECK(state_hash(*plain) == full_state_hash(m));
  CHECK(hash_of_bytes(bytes).value() == state_hash(*plain));
  // Into a bigger spare and into a smaller one: same bytes, same hash, valid.
  for (Mesh spare : {fixtures::icosphere(4), fixtures::icosphere(1)}) {
    auto r = deserialize(bytes, std::move(spare));
    REQUIRE(r.ok());
    CHECK(serialize(*r) == bytes);
    CHECK(state_hash(*r) == full_state_hash(*r));
    CHECK(validate(*r).ok());
  }
  // A structural error reads as validate()'s first violation.
  auto b = bytes;
  const std::size_t f0 =
      kHeaderBytes + kVertexBytes * m.vertex_slots() + kHalfEdgeBytes * m.halfedge_slots();
  put_u32(b, f0, 0xFFFFFFFFu);  // face 0 loses its half-edge
  auto r = deserialize(b);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message().starts_with("mesh bytes: structure: half-edge "));
}

TEST_CASE(
    "deserialize: a structural error is validate_records' first violation on the same "
    "arrays") {
  const Mesh m = fixtures::icosphere(1);
  const auto good = serialize(m);
  const std::size_t h0 = kHeaderBytes + kVertexBytes * m.vertex_slots();
  imc::base::Rng rng(17);
  int structural = 0;
  for (int i = 0; i < 2000; ++i) {
    // One in-range id of one half-edge record replaced, in the bytes and in a copy of
    // the mesh's arrays.
    const std::uint32_t h = rng.below(m.halfedge_slots());
    const std::uint32_t field = rng.below(5);  // origin, next, prev, mate, face
    const std::uint32_t slots = field == 0   ? m.vertex_slots()
                                : field == 4 ? m.face_slots()
                                             : m.halfedge_slots();
    const std::uint32_t value = rng.below(slots);
    auto b = good;
    put_u32(b, h0 + kHalfEdgeBytes * h + 4 * field, value);
    std::vector<Mesh::HalfEdgeRec> hs(m.halfedge_records().begin(), m.halfedge_records().end());
    Mesh::HalfEdgeRec& r = hs[h];
    if (field == 0) r.origin = VertexId(value);
    if (field == 1) r.next = HalfEdgeId(value);
    if (field == 2) r.prev = HalfEdgeId(value);
    if (field == 3) r.mate = HalfEdgeId(value);
    if (field == 4) r.face = FaceId(value);
    const ValidationReport report =
        validate_records({m.vertex_records(), hs, m.face_records(), m.free_vertices(),
                          m.free_halfedges(), m.free_faces(), std::nullopt},
                         ValidateOptions{true, 1, true});
    auto decoded = deserialize(b);
    REQUIRE(decoded.ok() == report.ok());
    if (!report.ok()) {
      ++structural;
      CHECK(decoded.error().message() == "mesh bytes: structure: " + report.violations.front());
    }
  }
  CHECK(structural > 1000);
}
