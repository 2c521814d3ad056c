// Corruption hooks: every kind changes the Scene's hash (so the next command is
// rejected), deterministically, and --corrupt-at parses with exact errors.
#include "replica/corruption.h"

#include <doctest/doctest.h>

#include "tests/replica/scene_fixture.h"

namespace imc::replica {
namespace {

TEST_CASE("corruption: every kind changes the hash, the same way on two copies") {
  Scene master;
  testing::scripted_session(master);
  for (CorruptionKind kind :
       {CorruptionKind::vertex, CorruptionKind::colour, CorruptionKind::freelist,
        CorruptionKind::radius, CorruptionKind::far_vertex, CorruptionKind::edit_mode,
        CorruptionKind::drag, CorruptionKind::info}) {
    CAPTURE(corruption_name(kind));
    Scene a = master, b = master;
    REQUIRE(corrupt(a, kind, 5).ok());
    REQUIRE(corrupt(b, kind, 5).ok());
    CHECK(a.hash() != master.hash());
    CHECK(a.hash() == a.full_hash());
    CHECK(a.to_bytes() == b.to_bytes());
    CHECK(parse_corruption(corruption_name(kind)) == kind);
  }
  Scene empty;
  const auto r = corrupt(empty, CorruptionKind::vertex);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message() == "corruption: vertex: expected something to corrupt, got none");
}

TEST_CASE("corruption: a corrupted gallery entry is rejected at the next command") {
  Scene master;
  testing::scripted_session(master);
  Scene none = master;
  const auto r = corrupt(none, CorruptionKind::gallery);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message() == "corruption: gallery: expected something to corrupt, got none");
  testing::stamp(master, protocol::MeshSaved{.name = "blob 1"});
  Scene replica = master;
  REQUIRE(corrupt(replica, CorruptionKind::gallery, 3).ok());
  CHECK(replica.state().gallery[0].name == "blob 1!");
  CHECK(replica.hash() != master.hash());
  CHECK(replica.hash() == replica.full_hash());
  const protocol::Command next =
      testing::stamp(master, protocol::SetCursorRadius{.radius_m = 0.2f});
  const ApplyResult applied = replica.apply(next);
  REQUIRE_FALSE(applied.ok());
  CHECK(applied.rejection().message().find("pre_state_hash") != std::string::npos);
}

TEST_CASE("corruption: far-vertex changes a vertex the ACTION check does not look at") {
  Scene master;
  testing::scripted_session(master);
  Scene c = master;
  REQUIRE(corrupt(c, CorruptionKind::far_vertex).ok());
  std::uint32_t changed = 0, which = 0;
  for (std::uint32_t i = 0; i < master.mesh().vertex_slots(); ++i) {
    const mesh::VertexId v(i);
    if (master.mesh().is_live(v) && master.mesh().position(v) != c.mesh().position(v)) {
      ++changed;
      which = i;
    }
  }
  CHECK(changed == 1);
  const glm::vec3 d =
      master.mesh().position(mesh::VertexId(which)) - master.mesh().position(mesh::VertexId(0));
  CHECK(glm::length(d) > 0.5f);  // across the landscape from where the session edited
}

TEST_CASE("corruption: --corrupt-at SEQ:WHAT") {
  CHECK(parse_corrupt_at("1832:far-vertex").value() == CorruptAt{1832, CorruptionKind::far_vertex});
  CHECK(parse_corrupt_at("7:color").value() == CorruptAt{7, CorruptionKind::colour});
  CHECK(parse_corrupt_at("7").error().message() == "corrupt-at: expected SEQ:WHAT, got 7");
  CHECK(parse_corrupt_at("x1:vertex").error().message() ==
        "corrupt-at at offset 0: seq: expected a sequence number >= 1, got x1");
  CHECK(parse_corrupt_at("12:bits").error().message() ==
        "corrupt-at at offset 3: kind: expected "
        "vertex|colour|freelist|radius|far-vertex|edit-mode|drag|info|gallery, got bits");
}

}  // namespace
}  // namespace imc::replica
