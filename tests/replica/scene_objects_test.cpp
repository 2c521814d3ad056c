// Scene mode (replica/scene_objects.h, docs/scene_format.md §8): OBJECT's semantics,
// its checks with the exact rejection texts, the bytes (a Scene of one default object
// keeps its old bytes; version 3 round-trips; a corrupt objects section is an error
// naming what and where) and a replica that follows the master through object edits.
#include <doctest/doctest.h>

#include <string>

#include "protocol/bytes.h"
#include "replica/scene.h"
#include "tests/replica/scene_fixture.h"

namespace imc::replica {
namespace {

using namespace protocol;
using testing::make_create;
using testing::stamp;

ObjectCommand object(ObjectOp op, std::uint32_t id, Transform t = {}) {
  return ObjectCommand{.op = op, .object_id = id, .transform = t};
}

// Quality, a sphere, then a second object (a cube) beside it.
Scene two_objects() {
  Scene s;
  stamp(s, SetQuality{.edge_length_m = 0.06f});
  stamp(s, make_create(ModellerKind::blob, BlobShape::sphere, {0, 1.1f, -0.3f}, 0.25f));
  stamp(s, object(ObjectOp::add, 1, Transform{{0.5f, 0, 0}, {1, 0, 0, 0}, 1}));
  stamp(s, make_create(ModellerKind::blob, BlobShape::cube, {0, 1.1f, -0.3f}, 0.2f));
  return s;
}

TEST_CASE("scene objects: add parks the active object and the next CREATE builds the new one") {
  Scene s = two_objects();
  REQUIRE(s.objects().parked.size() == 1);
  CHECK(s.objects().active_id == 1);
  CHECK(s.objects().next_id == 2);
  CHECK(s.objects().active_transform.position[0] == 0.5f);
  CHECK(s.creation().shape == BlobShape::cube);
  CHECK(s.objects().parked[0].creation.shape == BlobShape::sphere);
  CHECK(s.objects().parked[0].mesh.face_count() > 0);
  // One undo removes the cube object whole (the add and its CREATE are one edit).
  stamp(s, Undo{});
  CHECK(s.state().info.text == "Undo: new object");
  CHECK(s.objects().is_default());
  CHECK(s.creation().shape == BlobShape::sphere);
  stamp(s, Redo{});
  CHECK(s.objects().active_id == 1);
  CHECK(s.creation().shape == BlobShape::cube);
}

TEST_CASE("scene objects: select, grab, duplicate and remove") {
  Scene s = two_objects();
  const std::uint64_t sphere_faces = s.objects().parked[0].mesh.face_count();
  stamp(s, object(ObjectOp::select, 0));
  CHECK(s.objects().active_id == 0);
  CHECK(s.mesh().face_count() == sphere_faces);
  CHECK(s.objects().parked[0].id == 1);
  // A grab: its first move opens one edit, the later moves join it.
  stamp(s, object(ObjectOp::grab, 1, Transform{{0.6f, 0, 0}, {1, 0, 0, 0}, 1}));
  stamp(s, object(ObjectOp::transform, 1, Transform{{0.7f, 0.1f, 0}, {1, 0, 0, 0}, 2}));
  CHECK(s.objects().parked[0].transform.scale == 2);
  const std::size_t edits = s.history().undo_edits().size();
  stamp(s, Undo{});
  CHECK(s.state().info.text == "Undo: move object");
  CHECK(s.objects().parked[0].transform.position[0] == 0.5f);
  CHECK(s.history().undo_edits().size() == edits - 1);
  stamp(s, Redo{});
  stamp(s, object(ObjectOp::duplicate, 0, Transform{{-0.5f, 0, 0}, {1, 0, 0, 0}, 1}));
  CHECK(s.objects().active_id == 2);
  CHECK(s.mesh().face_count() == sphere_faces);
  CHECK(s.creation().shape == BlobShape::sphere);
  // Removing the active object makes the newest other one active.
  stamp(s, object(ObjectOp::remove, 2));
  CHECK(s.objects().active_id == 1);
  CHECK(s.objects().parked.size() == 1);
  // Removing the last one leaves a new, empty object.
  stamp(s, object(ObjectOp::remove, 0));
  stamp(s, object(ObjectOp::remove, 1));
  CHECK(s.objects().parked.empty());
  CHECK(s.objects().active_id == 3);
  CHECK(s.mesh().face_count() == 0);
  stamp(s, Undo{});
  CHECK(s.state().info.text == "Undo: delete object");
  CHECK(s.objects().active_id == 1);
}

TEST_CASE("scene objects: OBJECT is checked against the object it names") {
  Scene s = two_objects();
  auto rejection = [&](Command c) {
    set_check_data(c, s.last_seq() + 1, s.hash());
    const ApplyResult r = s.apply(c);
    REQUIRE_FALSE(r.ok());
    return r.rejection().message();
  };
  const std::string seq = "seq " + std::to_string(s.last_seq() + 1) + " OBJECT rejected: ";
  CHECK(rejection(object(ObjectOp::select, 7)) ==
        seq + "object_id expected an object of the scene found 7");
  CHECK(rejection(object(ObjectOp::select, 1)) ==
        seq + "object_id expected an object that is not the active one found 1");
  CHECK(rejection(object(ObjectOp::add, 5)) == seq + "object_id expected 2 (the next id) found 5");
  CHECK(rejection(object(ObjectOp::grab, 0, Transform{{0, 0, 0}, {2, 0, 0, 0}, 1})) ==
        seq + "transform expected a unit quaternion found other");
  CHECK(rejection(object(ObjectOp::transform, 0, Transform{{0, 0, 0}, {1, 0, 0, 0}, 0})) ==
        seq + "transform expected a scale in [1/64, 64] found other");
  ObjectCommand c = object(ObjectOp::select, 0);
  c.vertex_id = 0;
  c.vertex_position = {9, 9, 9};
  c.vertex_degree = 99;
  const std::string text = rejection(c);
  CHECK(text.find("vertex_position expected 9 (0x41100000) found") != std::string::npos);
  CHECK(text.find("vertex_degree expected 99 found") != std::string::npos);
}

TEST_CASE("scene objects: bytes: version 1 without objects, version 3 round trip, errors") {
  Scene plain;
  stamp(plain, InfoMessage{.text = "hello", .duration_ms = 100});
  CHECK(load_u32(plain.to_bytes().data() + 4) == 1);
  Scene s = two_objects();
  // The history holds the edits; without it the bytes are still version 3.
  const Bytes b = s.to_bytes();
  CHECK(load_u32(b.data() + 4) == 3);
  auto back = Scene::from_bytes(b);
  REQUIRE_MESSAGE(back.ok(), (back.ok() ? std::string() : back.error().message()));
  CHECK(back.value().hash() == s.hash());
  CHECK(back.value().full_hash() == s.hash());
  CHECK(back.value().to_bytes() == b);
  CHECK(Scene::hash_of_bytes(b).value() == s.hash());
  // The objects section is last; its header's active id must be below next_id.
  const std::size_t objects_at = b.size() - static_cast<std::size_t>(load_u64(b.data() + 36));
  Bytes bad = b;
  bad[objects_at] = 9;
  auto e = Scene::from_bytes(bad);
  REQUIRE_FALSE(e.ok());
  CHECK(e.error().message() == "scene at offset " + std::to_string(objects_at) +
                                   ": active_id: expected < next_id 2, got 9");
  Bytes cut(b.begin(), b.end() - 5);
  CHECK_FALSE(Scene::from_bytes(cut).ok());
}

TEST_CASE("scene objects: a replica follows object edits and resyncs between them") {
  Scene master = two_objects();
  auto restored = Scene::from_bytes(master.to_bytes());
  REQUIRE(restored.ok());
  Scene replica = std::move(restored.value());
  for (Command c : {Command{object(ObjectOp::select, 0)},
                    Command{object(ObjectOp::grab, 1, Transform{{0, 0.2f, 0}, {1, 0, 0, 0}, 1})},
                    Command{Undo{}}, Command{object(ObjectOp::duplicate, 1)}, Command{Undo{}},
                    Command{Redo{}}}) {
    const Command stamped = stamp(master, std::move(c));
    const ApplyResult r = replica.apply(stamped);
    REQUIRE_MESSAGE(r.ok(), (r.ok() ? std::string() : r.rejection().message()));
    CHECK(replica.hash() == master.hash());
  }
  CHECK(replica.to_bytes() == master.to_bytes());
}

}  // namespace
}  // namespace imc::replica
