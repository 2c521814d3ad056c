// Edit recording and patches (mesh.h "edit recording and patches", mesh/patch_codec.h):
// after seeded random edits, applying the recorded before-image restores the bytes of
// the mesh before them, applying the result again the bytes after; the incremental hash
// stays equal to the full one; the bytes round-trip; the digest's cache changes nothing;
// corrupt bytes are refused with the offset.
#include <doctest/doctest.h>

#include "base/rng.h"
#include "mesh/operations.h"
#include "mesh/patch_codec.h"
#include "mesh/serialize.h"
#include "mesh/state_hash.h"
#include "mesh/validate.h"
#include "tests/mesh/core_fixtures.h"

using namespace imc::mesh;

namespace {

// One random edit: split, collapse, flip, centre, move, colour or sharp flag.
void random_edit(Mesh& m, imc::base::Rng& rng) {
  const int kind = static_cast<int>(rng.below(7));
  const HalfEdgeId h(rng.below(m.halfedge_slots()));
  const VertexId v(rng.below(m.vertex_slots()));
  switch (kind) {
    case 0:
      if (m.is_live(h) && m.face_count() < 1500) (void)split_edge(m, h, 0.5f);
      break;
    case 1:
      if (m.is_live(h)) {
        const glm::vec3 p = (m.position(m.target(h)) + m.position(m.origin(h))) * 0.5f;
        (void)collapse_edge(m, h, p);
      }
      break;
    case 2:
      if (m.is_live(h)) (void)flip_edge(m, h);
      break;
    case 3:
      if (m.is_live(v)) (void)center_vertex(m, v, 0.5f);
      break;
    case 4:
      if (m.is_live(v)) m.set_position(v, m.position(v) + glm::vec3(0.01f * rng.unit(), 0, 0));
      break;
    case 5:
      if (m.is_live(v)) m.set_color(v, {rng.unit(), rng.unit(), rng.unit(), 1.0f});
      break;
    default:
      if (m.is_live(h)) m.set_sharp(h, !m.is_sharp(h));
      break;
  }
}

}  // namespace

TEST_CASE("patch: the recorded before-image swaps the mesh back and forth bit for bit") {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    CAPTURE(seed);
    Mesh m = fixtures::icosphere(2);
    imc::base::Rng rng(seed);
    for (int i = 0; i < 200; ++i) random_edit(m, rng);  // free lists with entries
    for (int round = 0; round < 6; ++round) {
      const auto before = serialize(m);
      const std::uint64_t before_hash = state_hash(m);
      m.begin_recording();
      const int edits = 1 + static_cast<int>(rng.below(seed % 3 == 0 ? 400 : 40));
      for (int i = 0; i < edits; ++i) random_edit(m, rng);
      if (round == 2) {  // the last slot's tessellation parameters as well
        TessellationParams p = m.params();
        p.edge_length *= 1.5f;
        m.set_params(p);
      }
      Mesh::Patch patch = m.end_recording();
      const auto after = serialize(m);
      const std::uint64_t after_hash = state_hash(m);
      // Back to the state before the edits.
      m.apply_patch(patch);
      CHECK(serialize(m) == before);
      CHECK(state_hash(m) == before_hash);
      CHECK(state_hash(m) == full_state_hash(m));
      CHECK(validate(m).ok());
      // The patch now holds the other side: forward again.
      m.apply_patch(patch);
      CHECK(serialize(m) == after);
      CHECK(state_hash(m) == after_hash);
      CHECK(state_hash(m) == full_state_hash(m));
      CHECK(m.sharp_halfedge_count() == deserialize(after).value().sharp_halfedge_count());
    }
  }
}

TEST_CASE("patch: nothing recorded without writes; an unchanged recording says so") {
  Mesh m = fixtures::icosphere(1);
  m.begin_recording();
  CHECK(m.is_recording());
  CHECK_FALSE(m.recording_changed());
  m.set_halfedge(VertexId(0), m.halfedge(VertexId(0)));  // the same value: no write
  CHECK_FALSE(m.recording_changed());
  m.set_position(VertexId(3), m.position(VertexId(3)));  // a write, even of the same bits
  CHECK(m.recording_changed());
  const Mesh::Patch p = m.end_recording();
  CHECK_FALSE(m.is_recording());
  CHECK(p.vertices.ids == std::vector<std::uint32_t>{3});
  CHECK(p.vertices.slots == m.vertex_slots());
}

TEST_CASE("patch: bytes round-trip, and the cached digest equals the fresh one") {
  Mesh m = fixtures::icosphere(2);
  imc::base::Rng rng(7);
  for (int i = 0; i < 100; ++i) random_edit(m, rng);
  m.begin_recording();
  PatchDigestCache cache;
  std::uint64_t last = 0;
  for (int step = 0; step < 30; ++step) {
    for (int i = 0; i < 20; ++i) random_edit(m, rng);
    const std::uint64_t cached = patch_digest(m.recording(), &cache);
    CHECK(cached == patch_digest(m.recording()));
    CHECK(cached != last);
    last = cached;
  }
  const Mesh::Patch p = m.end_recording();
  std::vector<std::uint8_t> bytes;
  encode_patch(p, bytes);
  CHECK(bytes.size() == patch_size(p));
  auto back = decode_patch(bytes);
  REQUIRE_MESSAGE(back.ok(), (back.ok() ? "" : back.error().message()));
  std::vector<std::uint8_t> again;
  encode_patch(back.value(), again);
  CHECK(again == bytes);
  CHECK(patch_digest(back.value()) == patch_digest(p));
}

TEST_CASE("patch: corrupt bytes are refused with the offset") {
  Mesh m = fixtures::icosphere(1);
  m.begin_recording();
  m.set_position(VertexId(2), {1, 2, 3});
  const Mesh::Patch p = m.end_recording();
  std::vector<std::uint8_t> bytes;
  encode_patch(p, bytes);
  auto error_of = [](const std::vector<std::uint8_t>& b) {
    auto r = decode_patch(b, 1000);
    REQUIRE_FALSE(r.ok());
    return r.error().message();
  };
  CHECK(error_of({1, 2, 3}) ==
        "undo patch at offset 1000: truncated body: need 36 bytes for patch header, 3 left");
  auto b = bytes;
  b[40] = 200;  // the vertex record's slot id (after params, slots and the count)
  CHECK(error_of(b) == "undo patch at offset 1040: vertex slot: id 200 out of range (" +
                           std::to_string(m.vertex_slots()) + " slots)");
  b = bytes;
  b.push_back(0);
  CHECK(error_of(b) == "undo patch at offset " + std::to_string(1000 + bytes.size()) +
                           ": 1 trailing bytes after patch");
  b = bytes;
  b[0] = 0;  // edge length 0
  b[1] = 0;
  b[2] = 0;
  b[3] = 0;
  CHECK(error_of(b).find("undo patch at offset 1000: params:") == 0);
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    CHECK_FALSE(decode_patch(std::span(bytes).first(n)).ok());
  }
}
