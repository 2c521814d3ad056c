// Undo and redo (replica/undo_history.h, docs/architecture.md §5 "Undo and redo"):
// property tests over seeded random edit sequences with random undo/redo interleavings
// (document hash after UNDO = before the edit, after REDO = after it, undoing all = the
// initial scene), a replica that applies the same commands and resyncs through snapshot
// bytes in the middle of strokes and undo chains, the hash equal to its full
// recomputation and to the hash of the bytes, undo across a save and a load, the redo
// branch cleared by a new edit, the depth and memory bounds, and a corrupt history caught
// at the next command.
#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <string>

#include "base/rng.h"
#include "mesh/state_hash.h"
#include "mesh/validate.h"
#include "protocol/bytes.h"
#include "replica/corruption.h"
#include "replica/scene.h"
#include "tests/replica/scene_fixture.h"

namespace imc::replica {
namespace {

using namespace protocol;
using testing::live_vertex;
using testing::make_create;
using testing::stamp;

constexpr char kOctahedron[] =
    "v 0 1.2 -0.3\nv 0 0.6 -0.3\nv 0.3 0.9 -0.3\nv -0.3 0.9 -0.3\nv 0 0.9 0\nv 0 0.9 -0.6\n"
    "f 1 5 3\nf 1 3 6\nf 1 6 4\nf 1 4 5\nf 2 3 5\nf 2 6 3\nf 2 4 6\nf 2 5 4\n";

// One edit as the model sees it: the document hash before its first command and after
// its last.
struct ModelEdit {
  std::uint64_t before = 0, after = 0;
  std::string kind;
};

// A master Scene and a replica fed the same commands (checked like the real one), plus
// the model of the undo history.
class Session {
 public:
  explicit Session(std::uint64_t seed, bool objects = false) : rng_(seed), objects_(objects) {}

  void add(Command c) {
    const Command stamped = stamp(master_, std::move(c));
    const ApplyResult r = replica_.apply(stamped);
    REQUIRE_MESSAGE(r.ok(), (r.ok() ? std::string() : r.rejection().message()));
    REQUIRE(replica_.hash() == master_.hash());
    if (rng_.below(40) == 0) resync();  // mid-stroke and mid-chain, at random
  }

  // The replica restores the master's bytes (a resync) and carries on from there.
  void resync() {
    const auto bytes = master_.to_bytes();
    auto restored = Scene::from_bytes(bytes);
    REQUIRE_MESSAGE(restored.ok(), (restored.ok() ? std::string() : restored.error().message()));
    INFO("full master ", master_.full_hash(), " full restored ", restored.value().full_hash(),
         " bytes equal ", restored.value().to_bytes() == bytes, " objects ",
         master_.objects().parked.size(), " content ", master_.content_hash(), " ",
         restored.value().content_hash(), " history ", master_.history().is_empty());
    REQUIRE(restored.value().hash() == master_.hash());
    REQUIRE(Scene::hash_of_bytes(bytes).value() == master_.hash());
    REQUIRE(restored.value().to_bytes() == bytes);
    replica_ = std::move(restored.value());
    ++resyncs_;
  }

  // Runs one edit operation and updates the model by what the history recorded.
  template <class F>
  void edit(F&& op) {
    const std::uint64_t doc_before = master_.document_hash();
    const std::uint64_t first_seq = master_.last_seq() + 1;
    op();
    const auto edits = master_.history().undo_edits();
    const bool new_edit = !edits.empty() && edits.back().first_seq >= first_seq;
    if (new_edit) {
      undo_.push_back(
          {doc_before, master_.document_hash(), std::string(edit_name(edits.back().kind))});
      redo_.clear();
      CHECK(master_.history().redo_edits().empty());
    } else {
      CHECK(master_.document_hash() == doc_before);  // no edit: nothing to undo changed
    }
    check();
  }

  void undo() {
    add(Undo{});
    if (undo_.empty()) {
      CHECK(master_.state().info.text == "Nothing to undo");
    } else {
      CHECK(master_.document_hash() == undo_.back().before);
      CHECK(master_.state().info.text == "Undo: " + undo_.back().kind);
      ++undone_[undo_.back().kind];
      redo_.push_back(undo_.back());
      undo_.pop_back();
    }
    check();
  }

  void redo() {
    add(Redo{});
    if (redo_.empty()) {
      CHECK(master_.state().info.text == "Nothing to redo");
    } else {
      CHECK(master_.document_hash() == redo_.back().after);
      CHECK(master_.state().info.text == "Redo: " + redo_.back().kind);
      undo_.push_back(redo_.back());
      redo_.pop_back();
    }
    check();
  }

  void check() {
    CHECK(master_.hash() == master_.full_hash());
    CHECK(master_.history().undo_edits().size() == undo_.size());
    CHECK(master_.history().redo_edits().size() == redo_.size());
    CHECK(validate(master_.mesh()).ok());
  }

  // ---- edit operations ------------------------------------------------------------
  std::uint32_t vertex() { return live_vertex(master_, rng_.below(1u << 16)); }
  bool pipes() const { return master_.creation().kind == ModellerKind::pipes; }

  void drag() {
    if (pipes()) return pipe();
    const std::uint32_t v = vertex();
    if (v == kNoVertex) return;
    add(SetInUse{.in_use = true});
    add(Action{.button = 1, .radius = 0.15f, .vertex_id = v, .phase = DragPhase::begin});
    const int steps = 1 + static_cast<int>(rng_.below(4));
    for (int i = 1; i <= steps; ++i) {
      const float d = 0.01f * static_cast<float>(i) * (0.5f + rng_.unit());
      add(Action{.button = 1,
                 .radius = 0.15f,
                 .vertex_id = v,
                 .phase = i == steps ? DragPhase::end : DragPhase::move,
                 .drag_displacement = {d, 2 * d, -d}});
    }
    add(SetInUse{.in_use = false});
  }
  void press(bool paint) {
    if (pipes() && !paint) return;
    if (paint) add(SetEditMode{.mode = EditMode::paint});
    const int steps = 1 + static_cast<int>(rng_.below(4));
    for (int i = 0; i < steps; ++i) {
      const std::uint32_t v = vertex();
      if (v == kNoVertex) break;
      Action a{.button = static_cast<std::uint8_t>(paint ? 1 : 2),
               .radius = 0.12f,
               .vertex_id = v,
               .phase = i == 0 ? DragPhase::begin : DragPhase::move,
               .strength = paint ? 0.5f : 0.01f,
               .color = {rng_.unit(), rng_.unit(), rng_.unit(), 1}};
      if (!paint) a.sculpt = rng_.below(2) ? SculptDirection::outward : SculptDirection::inward;
      add(a);
    }
    if (paint) add(SetEditMode{.mode = EditMode::drag});
  }
  void pipe() {
    if (!pipes()) return;
    const Vec3 start{rng_.unit() - 0.5f, 1.0f + 0.3f * rng_.unit(), -0.3f};
    add(Action{.button = 1, .position = start, .radius = 0.03f, .phase = DragPhase::begin});
    const int steps = 2 + static_cast<int>(rng_.below(3));
    for (int i = 1; i <= steps; ++i) {
      const Vec3 p{start[0] + 0.08f * static_cast<float>(i), start[1], start[2]};
      add(Action{.button = 1,
                 .position = p,
                 .radius = 0.03f,
                 .phase = i == steps ? DragPhase::end : DragPhase::move});
    }
  }
  void modeller() {
    const std::uint32_t k = rng_.below(4);
    if (k == 0) return add(make_create(ModellerKind::pipes, BlobShape::none, {}, 0));
    if (k == 1)
      return add(make_create(ModellerKind::landscape, BlobShape::none, {0, 0.8f, -0.2f}, 0.4f));
    const BlobShape shapes[] = {BlobShape::sphere, BlobShape::cube, BlobShape::cone};
    add(make_create(ModellerKind::blob, shapes[rng_.below(3)], {0, 1.1f, -0.3f}, 0.25f));
  }
  void load() {
    const std::string obj = kOctahedron;
    add(LoadMesh{
        .format = MeshFormat::obj, .name = "octa.obj", .bytes = Bytes(obj.begin(), obj.end())});
  }
  void noise() {  // session commands: they change no document
    switch (rng_.below(4)) {
      case 0:
        return add(InfoMessage{.text = "hello", .duration_ms = 100});
      case 1:
        return add(ToolHighlight{.tool_id = rng_.below(20), .highlighted = true});
      case 2:
        return add(SetCursorRadius{.radius_m = 0.1f + 0.1f * rng_.unit()});
      default:
        return add(MeshSaved{.name = "save"});
    }
  }

  // Scene mode: a random OBJECT (a new object with its modeller, another active one, a
  // grab of one to four moves, a copy, a deletion).
  Transform transform() {
    const float a = rng_.unit() - 0.5f;  // a rotation about y, normalised as the master does
    const float n = std::sqrt(1.0f + a * a);
    return Transform{{rng_.unit() - 0.5f, rng_.unit(), -rng_.unit()},
                     {1.0f / n, 0.0f, a / n, 0.0f},
                     0.5f + rng_.unit()};
  }
  std::uint32_t some_object() {
    const ObjectTable& t = master_.objects();
    const std::uint32_t k = rng_.below(static_cast<std::uint32_t>(t.parked.size()) + 1);
    return k == t.parked.size() ? t.active_id : t.parked[k].id;
  }
  void object_op() {
    const ObjectTable& t = master_.objects();
    switch (rng_.below(5)) {
      case 0:
        add(ObjectCommand{.op = ObjectOp::add, .object_id = t.next_id, .transform = transform()});
        return modeller();
      case 1:
        if (t.parked.empty()) return;
        {
          const auto n = static_cast<std::uint32_t>(t.parked.size());
          return add(ObjectCommand{
              .op = ObjectOp::select, .object_id = t.parked[rng_.below(n)].id, .transform = {}});
        }
      case 2: {
        const std::uint32_t id = some_object();
        const int moves = 1 + static_cast<int>(rng_.below(4));
        for (int i = 0; i < moves; ++i) {
          add(ObjectCommand{.op = i == 0 ? ObjectOp::grab : ObjectOp::transform,
                            .object_id = id,
                            .transform = transform()});
        }
        return;
      }
      case 3:
        return add(ObjectCommand{
            .op = ObjectOp::duplicate, .object_id = some_object(), .transform = transform()});
      default:
        return add(
            ObjectCommand{.op = ObjectOp::remove, .object_id = some_object(), .transform = {}});
    }
  }

  // One random step: an edit, an undo, a redo or session commands.
  void step() {
    const std::uint32_t r = rng_.below(100);
    if (objects_ && rng_.below(4) == 0) return edit([&] { object_op(); });
    if (r < 18) return undo();
    if (r < 28) return redo();
    if (r < 34) return noise();
    edit([&] {
      if (r < 50) return drag();
      if (r < 60) return press(false);
      if (r < 68) return press(true);
      if (r < 74) return pipe();
      if (r < 79) return add(Reset{});
      if (r < 86) return modeller();
      if (r < 90) return load();
      if (r < 96) return add(SetColor{.color = {rng_.unit(), rng_.unit(), rng_.unit(), 1}});
      add(SetQuality{.edge_length_m = 0.05f + 0.03f * rng_.unit()});
    });
  }

  Scene& master() { return master_; }
  Scene& replica() { return replica_; }
  base::Rng& rng() { return rng_; }
  std::size_t model_undos() const { return undo_.size(); }
  int resyncs() const { return resyncs_; }
  const std::map<std::string, int>& undone() const { return undone_; }

 private:
  base::Rng rng_;
  bool objects_ = false;
  Scene master_, replica_;
  std::vector<ModelEdit> undo_, redo_;
  int resyncs_ = 0;
  std::map<std::string, int> undone_;  // real undos by edit kind
};

TEST_CASE("undo: random edits and undo/redo interleavings restore the document bit for bit") {
  int resyncs = 0;
  std::map<std::string, int> undone;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    CAPTURE(seed);
    Session s(seed);
    const std::uint64_t initial = s.master().document_hash();
    s.edit([&] { s.add(SetQuality{.edge_length_m = 0.06f}); });
    s.edit([&] {
      s.add(make_create(ModellerKind::blob, BlobShape::sphere, {0, 1.1f, -0.3f}, 0.25f));
    });
    for (int i = 0; i < 90; ++i) s.step();
    // Undo all: the initial scene's document, then nothing more to undo.
    while (s.model_undos() > 0) s.undo();
    CHECK(s.master().document_hash() == initial);
    s.undo();
    CHECK(s.master().state().info.text == "Nothing to undo");
    CHECK(s.master().document_hash() == initial);
    resyncs += s.resyncs();
    for (const auto& [kind, n] : s.undone()) undone[kind] += n;
  }
  CHECK(resyncs > 5);
  for (const char* kind :
       {"drag", "sculpt", "paint", "pipe", "reset", "modeller", "load", "colour", "quality"}) {
    CAPTURE(kind);
    CHECK(undone[kind] >= 3);
  }
}

TEST_CASE("undo: a replica restored in the middle of a stroke undoes it like the master") {
  Session s(99);
  s.edit([&] { s.add(SetQuality{.edge_length_m = 0.06f}); });
  s.edit([&] {
    s.add(make_create(ModellerKind::blob, BlobShape::sphere, {0, 1.1f, -0.3f}, 0.25f));
  });
  const std::uint32_t v = live_vertex(s.master(), 5);
  const std::uint64_t before = s.master().document_hash();
  s.add(Action{.button = 1, .radius = 0.15f, .vertex_id = v, .phase = DragPhase::begin});
  s.add(Action{.button = 1,
               .radius = 0.15f,
               .vertex_id = v,
               .phase = DragPhase::move,
               .drag_displacement = {0.05f, 0.05f, 0}});
  REQUIRE(s.master().history().is_open());
  REQUIRE(s.master().mesh().is_recording());
  s.resync();  // the open edit travels in the bytes, its recording resumes
  REQUIRE(s.replica().mesh().is_recording());
  s.add(Action{.button = 1,
               .radius = 0.15f,
               .vertex_id = v,
               .phase = DragPhase::end,
               .drag_displacement = {0.09f, 0.05f, 0}});
  s.add(Undo{});
  CHECK(s.master().document_hash() == before);
  CHECK(s.replica().document_hash() == before);
  s.resync();  // in the middle of an undo chain
  s.add(Undo{});
  s.add(Redo{});
  s.add(Redo{});
  CHECK(s.replica().hash() == s.master().hash());
  CHECK(s.master().state().info.text == "Redo: drag");
}

TEST_CASE("undo: a save and a load are undone like any edit") {
  Session s(5);
  s.add(SetQuality{.edge_length_m = 0.06f});
  s.add(make_create(ModellerKind::blob, BlobShape::cube, {0, 1.1f, -0.3f}, 0.25f));
  s.drag();
  s.add(MeshSaved{.name = "blob 1"});  // a save is no edit: undo goes past it
  const std::uint64_t saved = s.master().document_hash();
  const std::uint64_t saved_content = s.master().content_hash();
  s.load();
  CHECK(s.master().creation().mesh_name == "octa.obj");
  s.add(Undo{});
  CHECK(s.master().state().info.text == "Undo: load");
  CHECK(s.master().document_hash() == saved);
  CHECK(s.master().creation().kind == ModellerKind::blob);
  CHECK(s.master().state().gallery.size() == 1);      // the gallery is the session's: kept
  CHECK(s.master().content_hash() != saved_content);  // seq and info screen moved on
  s.add(Undo{});
  CHECK(s.master().state().info.text == "Undo: drag");
  s.add(Redo{});
  s.add(Redo{});
  CHECK(s.master().state().info.text == "Redo: load");
  CHECK(s.master().creation().mesh_name == "octa.obj");
}

TEST_CASE("undo: a new edit after undos clears the redo branch") {
  Session s(6);
  s.add(SetQuality{.edge_length_m = 0.06f});
  s.add(SetColor{.color = {1, 0, 0, 1}});
  s.add(SetColor{.color = {0, 1, 0, 1}});
  s.add(Undo{});
  s.add(Undo{});
  CHECK(s.master().history().redo_edits().size() == 2);
  s.add(InfoMessage{.text = "no edit"});  // session commands keep the redo branch
  CHECK(s.master().history().redo_edits().size() == 2);
  s.add(SetColor{.color = {0, 0, 1, 1}});
  CHECK(s.master().history().redo_edits().empty());
  const std::uint64_t doc = s.master().document_hash();
  s.add(Redo{});
  CHECK(s.master().state().info.text == "Nothing to redo");
  CHECK(s.master().document_hash() == doc);
  s.add(Undo{});
  CHECK(s.master().state().color == Rgba{0.8f, 0.8f, 0.8f, 1.0f});  // before both colours
}

TEST_CASE("undo: at least 100 edits deep, the oldest dropped at the edit and byte bounds") {
  Session s(7);
  s.add(SetQuality{.edge_length_m = 0.06f});
  s.add(make_create(ModellerKind::blob, BlobShape::sphere, {0, 1.1f, -0.3f}, 0.25f));
  for (int i = 0; i < 120; ++i) s.drag();
  CHECK(s.master().history().undo_edits().size() == 122);  // quality, modeller, 120 drags
  s.add(SetUndoLimits{.max_edits = 100, .max_bytes = std::uint64_t{64} << 20});
  const auto edits = s.master().history().undo_edits();
  REQUIRE(edits.size() == 100);
  CHECK(edits.front().kind == EditKind::drag);  // the oldest 22 went first
  for (int i = 0; i < 100; ++i) s.add(Undo{});
  CHECK(s.master().state().info.text == "Undo: drag");
  s.add(Undo{});
  CHECK(s.master().state().info.text == "Nothing to undo");
  // The byte bound: whole meshes of 1,000s of faces against the 1 MiB minimum.
  for (int i = 0; i < 30; ++i) s.add(Reset{});
  const UndoHistory& h = s.master().history();
  CHECK(h.limits().max_bytes == std::uint64_t{64} << 20);
  s.add(SetUndoLimits{.max_edits = 100, .max_bytes = 1});  // clamped to 1 MiB
  CHECK(h.limits().max_bytes == kMinUndoBytes);
  CHECK(h.bytes() <= kMinUndoBytes);
  CHECK(h.undo_edits().size() < 30);
  CHECK(h.undo_edits().size() > 0);
  for (int i = 0; i < 5; ++i) s.add(Reset{});
  CHECK(h.bytes() <= kMinUndoBytes);
  CHECK(s.replica().hash() == s.master().hash());
}

TEST_CASE("undo: a corrupt history is rejected at the next command, and a snapshot heals it") {
  Session s(8);
  s.add(SetQuality{.edge_length_m = 0.06f});
  s.add(make_create(ModellerKind::blob, BlobShape::sphere, {0, 1.1f, -0.3f}, 0.25f));
  s.drag();
  s.drag();
  Scene& replica = s.replica();
  const std::uint64_t before = replica.hash();
  REQUIRE(corrupt(replica, CorruptionKind::history, 3).ok());
  CHECK(replica.hash() != before);
  CHECK(replica.hash() == replica.full_hash());
  CHECK(replica.content_hash() == s.master().content_hash());  // only the history differs
  Command next = SetCursorRadius{.radius_m = 0.2f};
  set_check_data(next, s.master().last_seq() + 1, s.master().hash());
  const ApplyResult r = replica.apply(next);
  REQUIRE_FALSE(r.ok());
  CHECK(r.rejection().message().find("pre_state_hash") != std::string::npos);
  s.resync();
  s.add(Undo{});
  CHECK(s.replica().hash() == s.master().hash());
}

TEST_CASE("undo: a scene without history keeps version 1 bytes and its hash") {
  Scene s;
  CHECK(s.history().is_empty());
  CHECK(s.hash() == s.content_hash());
  const auto bytes = s.to_bytes();
  CHECK(protocol::load_u32(bytes.data() + 4) == 1);
  stamp(s, SetCursorRadius{.radius_m = 0.2f});  // a session command opens no edit
  CHECK(s.history().is_empty());
  CHECK(s.hash() == s.content_hash());
  stamp(s, SetColor{.color = {1, 0, 0, 1}});
  CHECK_FALSE(s.history().is_empty());
  CHECK(s.hash() != s.content_hash());
  CHECK(protocol::load_u32(s.to_bytes().data() + 4) == kSceneFormatHistory);
}

}  // namespace
}  // namespace imc::replica

namespace imc::replica {
namespace {

TEST_CASE("undo: scene mode: random object edits among the others undo and redo bit for bit") {
  int resyncs = 0;
  std::map<std::string, int> undone;
  for (std::uint64_t seed = 11; seed <= 16; ++seed) {
    CAPTURE(seed);
    Session s(seed, true);
    const std::uint64_t initial = s.master().document_hash();
    s.edit([&] { s.add(SetQuality{.edge_length_m = 0.06f}); });
    s.edit([&] {
      s.add(make_create(ModellerKind::blob, BlobShape::sphere, {0, 1.1f, -0.3f}, 0.25f));
    });
    for (int i = 0; i < 120; ++i) s.step();
    CHECK(s.master().to_bytes() == s.replica().to_bytes());
    while (s.model_undos() > 0) s.undo();
    CHECK(s.master().document_hash() == initial);
    CHECK(s.master().objects().is_default());
    resyncs += s.resyncs();
    for (const auto& [kind, n] : s.undone()) undone[kind] += n;
  }
  CHECK(resyncs > 3);
  for (const char* kind :
       {"new object", "select object", "move object", "duplicate", "delete object"}) {
    CAPTURE(kind);
    CHECK(undone[kind] >= 2);
  }
}

}  // namespace
}  // namespace imc::replica
