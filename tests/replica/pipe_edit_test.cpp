// PIPE_EDIT through Scene::apply (replica/scene_modelling.cpp, docs/architecture.md §5
// "Pipe editing"): a replica applying the master's edits stays bit-identical, each edit
// is refused by a replica whose vertex check data or pre-state differ, a refused edit
// only says why on the info screen, and every edit is one undo step that UNDO / REDO
// restore bit for bit, also through the Scene's bytes.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "mesh/pipe_edit.h"
#include "mesh/state_hash.h"
#include "mesh/validate.h"
#include "replica/scene.h"
#include "tests/replica/scene_fixture.h"

namespace imc::replica {
namespace {

using namespace protocol;
using testing::make_create;
using testing::stamp;

// Master and replica through the same commands; the replica must accept each.
struct Pair {
  Scene master, replica;
  void send(Command c) {
    const Command stamped = stamp(master, std::move(c));
    const ApplyResult r = replica.apply(stamped);
    REQUIRE_MESSAGE(r.ok(), (r.ok() ? std::string() : r.rejection().message()));
    REQUIRE(replica.hash() == master.hash());
  }
  // A straight stroke along +x at height y, 5 cm segments.
  void stroke(float y, int moves) {
    send(Action{.button = 1, .position = {0, y, 0}, .radius = 0.02f, .phase = DragPhase::begin});
    for (int i = 1; i <= moves; ++i)
      send(Action{.button = 1,
                  .position = {0.1f * static_cast<float>(i), y, 0},
                  .radius = 0.02f,
                  .phase = i == moves ? DragPhase::end : DragPhase::move});
  }
  std::uint32_t ring_vertex(std::uint32_t pipe) const {
    return master.state().pipes.set.pipes[pipe].back.ring[0].idx;
  }
};

void start(Pair& p) {
  p.send(SetQuality{.edge_length_m = 0.04f});
  p.send(make_create(ModellerKind::pipes, BlobShape::none, {}, 0));
  p.stroke(1.0f, 8);  // pipe 0: 15 segments
  p.stroke(1.3f, 4);  // pipe 1: 7 segments
}

void check_closed(const Scene& s) {
  const auto report = mesh::validate(s.mesh());
  CHECK_MESSAGE(report.ok(), report.text());
  CHECK(s.mesh().border_loops().empty());
}

}  // namespace

TEST_CASE("PIPE_EDIT: the replica follows every edit bit for bit") {
  Pair p;
  start(p);
  REQUIRE(p.master.state().pipes.set.pipes.size() == 2);
  REQUIRE(mesh::segment_count(p.master.state().pipes.set.pipes[0]) == 15);
  p.send(PipeEdit{.op = PipeEditOp::cut, .pipe_id = 0, .first = 5, .vertex_id = p.ring_vertex(0)});
  CHECK(p.master.state().pipes.set.pipes.size() == 3);
  p.send(PipeEdit{.op = PipeEditOp::shorten, .pipe_id = 2, .first = 3, .from_front = true});
  p.send(
      PipeEdit{.op = PipeEditOp::radius, .pipe_id = 1, .first = 2, .last = 5, .radius_m = 0.01f});
  p.send(
      PipeEdit{.op = PipeEditOp::radius, .pipe_id = 0, .first = 0, .last = 5, .radius_m = 0.03f});
  CHECK(p.master.state().pipes.set.pipes[0].radius_m == 0.03f);
  p.send(PipeEdit{.op = PipeEditOp::remove, .pipe_id = 1, .vertex_id = p.ring_vertex(1)});
  CHECK(p.master.state().pipes.set.pipes[1] == mesh::Pipe{});
  check_closed(p.master);
  CHECK(mesh::full_state_hash(p.replica.mesh()) == mesh::full_state_hash(p.master.mesh()));
  CHECK(p.replica.state().pipes == p.master.state().pipes);
  // A stroke after the edits still extends the cut part's new end.
  const glm::vec3 end = mesh::end_point(p.master.state().pipes.set.pipes[0], mesh::PipeSide::back);
  p.send(Action{
      .button = 1, .position = {end.x, end.y, end.z}, .radius = 0.02f, .phase = DragPhase::begin});
  p.send(Action{.button = 1,
                .position = {end.x, end.y + 0.3f, end.z},
                .radius = 0.02f,
                .phase = DragPhase::end});
  check_closed(p.master);
  CHECK(mesh::pipe_rings(p.master.state().pipes.set, p.master.mesh(), 0).ok());
}

TEST_CASE("PIPE_EDIT: a replica whose check data or pre-state differ rejects it") {
  Pair p;
  start(p);
  Command c = PipeEdit{.op = PipeEditOp::remove, .pipe_id = 0, .vertex_id = p.ring_vertex(0)};
  protocol::set_check_data(c, p.master.last_seq() + 1, p.master.hash());
  PipeEdit& e = std::get<PipeEdit>(c);
  const glm::vec3 at = p.master.mesh().position(mesh::VertexId(e.vertex_id));
  e.vertex_position = {at.x, at.y, at.z};
  e.vertex_degree = p.master.mesh().degree(mesh::VertexId(e.vertex_id)) + 1;
  const std::uint64_t before = p.replica.hash();
  const ApplyResult r = p.replica.apply(c);
  REQUIRE_FALSE(r.ok());
  CHECK(r.rejection().message() ==
        "seq " + std::to_string(e.seq) + " PIPE_EDIT rejected: vertex_degree expected " +
            std::to_string(e.vertex_degree) + " found " + std::to_string(e.vertex_degree - 1));
  CHECK(p.replica.hash() == before);
  e.vertex_degree -= 1;
  e.pre_state_hash ^= 1;
  const ApplyResult stale = p.replica.apply(c);
  REQUIRE_FALSE(stale.ok());
  CHECK(stale.rejection().differences.at(0).field == "pre_state_hash");
  e.pre_state_hash ^= 1;
  CHECK(p.replica.apply(c).ok());  // the right check data
}

TEST_CASE("PIPE_EDIT: a refused edit changes only the info screen, the same everywhere") {
  Pair p;
  start(p);
  const std::uint64_t mesh_before = mesh::full_state_hash(p.master.mesh());
  const auto pipes_before = p.master.state().pipes;
  p.send(PipeEdit{.op = PipeEditOp::cut, .pipe_id = 0, .first = 0});
  CHECK(p.master.state().info.text == "pipe 0: cut segment must be in 1..13, got 0");
  p.send(PipeEdit{.op = PipeEditOp::remove, .pipe_id = 9});
  CHECK(p.master.state().info.text == "pipe edit: no pipe 9 (2 pipes)");
  p.send(PipeEdit{.op = PipeEditOp::radius, .pipe_id = 1, .first = 0, .last = 8, .radius_m = 2});
  CHECK(p.master.state().info.text == "pipe edit: radius_m must be in (0, 1], got 2");
  CHECK(mesh::full_state_hash(p.master.mesh()) == mesh_before);
  CHECK(p.master.state().pipes == pipes_before);
  p.send(make_create(ModellerKind::landscape, BlobShape::none, {0, 0.8f, 0}, 0.3f));
  p.send(PipeEdit{.op = PipeEditOp::remove, .pipe_id = 0});
  CHECK(p.master.state().info.text == "PIPE_EDIT: the active modeller is not the pipe modeller");
}

TEST_CASE("PIPE_EDIT: each edit is one undo step, restored bit for bit, bytes included") {
  Pair p;
  start(p);
  const std::vector<Command> edits = {
      PipeEdit{.op = PipeEditOp::cut, .pipe_id = 0, .first = 7},  // pipe 2: 7 segments
      PipeEdit{.op = PipeEditOp::shorten, .pipe_id = 1, .first = 2},
      PipeEdit{.op = PipeEditOp::radius, .pipe_id = 2, .first = 0, .last = 7, .radius_m = 0.04f},
      PipeEdit{.op = PipeEditOp::remove, .pipe_id = 0},
  };
  const std::vector<std::string> names = {"cut pipe", "shorten pipe", "pipe radius", "delete pipe"};
  std::vector<std::uint64_t> docs{p.master.document_hash()};
  for (const Command& c : edits) {
    p.send(c);
    REQUIRE(p.master.document_hash() != docs.back());  // not refused
    docs.push_back(p.master.document_hash());
  }
  for (std::size_t k = edits.size(); k-- > 0;) {
    p.send(Undo{});
    CHECK(p.master.state().info.text == "Undo: " + names[k]);
    CHECK(p.master.document_hash() == docs[k]);
    check_closed(p.master);
  }
  // Through the Scene's bytes in the middle of the redo chain.
  p.send(Redo{});
  p.send(Redo{});
  auto copy = Scene::from_bytes(p.master.to_bytes());
  REQUIRE(copy.ok());
  p.replica = std::move(copy.value());
  CHECK(p.replica.hash() == p.master.hash());
  p.send(Redo{});
  p.send(Redo{});
  CHECK(p.master.document_hash() == docs.back());
  CHECK(p.master.state().pipes.set.pipes[0] == mesh::Pipe{});
  check_closed(p.master);
}

}  // namespace imc::replica
