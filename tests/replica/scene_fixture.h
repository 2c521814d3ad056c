// Test helpers for replica/: a "master" Scene that stamps commands with check data
// (seq, pre-state hash, ACTION vertex check) and applies them, as MasterCore does.
#pragma once

#include <vector>

#include <doctest/doctest.h>

#include "protocol/command.h"
#include "replica/scene.h"

namespace imc::replica::testing {

using protocol::BlobShape;
using protocol::ModellerKind;

inline protocol::Command make_create(protocol::ModellerKind kind, protocol::BlobShape shape,
                                     protocol::Vec3 centre, float size_m) {
  protocol::Create c;
  c.kind = kind;
  c.shape = shape;
  c.centre = centre;
  c.size_m = size_m;
  return c;
}

inline void fill_vertex(const Scene& s, protocol::Action& a) {
  const mesh::VertexId v(a.vertex_id);
  if (a.vertex_id == protocol::kNoVertex || !s.mesh().is_live(v)) {
    a.vertex_id = protocol::kNoVertex;
    return;
  }
  const glm::vec3 p = s.mesh().position(v);
  a.vertex_position = {p.x, p.y, p.z};
  a.vertex_degree = s.mesh().degree(v);
}

// Stamps `c` from `master`'s pre-state, applies it there (must succeed) and returns it.
inline protocol::Command stamp(Scene& master, protocol::Command c) {
  protocol::set_check_data(c, master.last_seq() + 1, master.hash());
  if (auto* a = std::get_if<protocol::Action>(&c)) fill_vertex(master, *a);
  if (auto* e = std::get_if<protocol::PipeEdit>(&c)) {
    const mesh::VertexId v(e->vertex_id);
    if (e->vertex_id != protocol::kNoVertex && master.mesh().is_live(v)) {
      const glm::vec3 p = master.mesh().position(v);
      e->vertex_position = {p.x, p.y, p.z};
      e->vertex_degree = master.mesh().degree(v);
    } else {
      e->vertex_id = protocol::kNoVertex;
    }
  }
  const ApplyResult r = master.apply(c);
  REQUIRE_MESSAGE(r.ok(), (r.ok() ? std::string() : r.rejection().message()));
  return c;
}

// The first live vertex at or after id `from` (wrapping), for picking in tests.
inline std::uint32_t live_vertex(const Scene& s, std::uint32_t from) {
  const mesh::Mesh& m = s.mesh();
  for (std::uint32_t k = 0; k < m.vertex_slots(); ++k) {
    const std::uint32_t i = (from + k) % m.vertex_slots();
    if (m.is_live(mesh::VertexId(i))) return i;
  }
  return protocol::kNoVertex;
}

// A short modelling session on `master`: quality, a sphere blob, a drag, sculpt
// steps, paint, then a landscape raised and dragged; returns the stamped commands.
inline std::vector<protocol::Command> scripted_session(Scene& master) {
  using namespace protocol;
  std::vector<Command> out;
  auto add = [&](Command c) { out.push_back(stamp(master, std::move(c))); };
  add(SetQuality{.edge_length_m = 0.06f});
  add(SetCursorRadius{.radius_m = 0.15f});
  add(make_create(ModellerKind::blob, BlobShape::sphere, {0, 1.1f, -0.3f}, 0.3f));
  const std::uint32_t v = live_vertex(master, 7);
  Action begin{.button = 1, .radius = 0.15f, .vertex_id = v, .phase = DragPhase::begin};
  add(begin);
  for (int i = 1; i <= 5; ++i) {
    Action move{.button = 1,
                .radius = 0.15f,
                .vertex_id = v,
                .phase = i == 5 ? DragPhase::end : DragPhase::move,
                .drag_displacement = {0.01f * i, 0.02f * i, 0.0f}};
    add(move);
  }
  for (int i = 0; i < 4; ++i) {
    add(Action{.button = 2,
               .radius = 0.12f,
               .vertex_id = live_vertex(master, 20 + 3 * i),
               .sculpt = i % 2 ? SculptDirection::inward : SculptDirection::outward,
               .strength = 0.01f});
  }
  add(SetEditMode{.mode = EditMode::paint});
  add(SetColor{.color = {0.9f, 0.1f, 0.1f, 1}});
  add(Action{.button = 1,
             .radius = 0.1f,
             .vertex_id = live_vertex(master, 40),
             .strength = 0.5f,
             .color = {0.9f, 0.1f, 0.1f, 1}});
  add(make_create(ModellerKind::landscape, BlobShape::none, {0, 0.8f, -0.2f}, 0.5f));
  add(SetEditMode{.mode = EditMode::drag});
  for (int i = 0; i < 3; ++i) {
    add(Action{.button = 2,
               .radius = 0.2f,
               .vertex_id = live_vertex(master, 60 + 11 * i),
               .sculpt = SculptDirection::outward,
               .strength = 0.02f});
  }
  const std::uint32_t h = live_vertex(master, 90);
  add(Action{.button = 1, .radius = 0.2f, .vertex_id = h, .phase = DragPhase::begin});
  add(Action{.button = 1,
             .radius = 0.2f,
             .vertex_id = h,
             .phase = DragPhase::move,
             .drag_displacement = {0.05f, 0.1f, 0}});
  add(Action{.button = 1,
             .radius = 0.2f,
             .vertex_id = h,
             .phase = DragPhase::end,
             .drag_displacement = {0.05f, 0.15f, 0}});
  add(InfoMessage{.text = "done", .duration_ms = 2000});
  return out;
}

}  // namespace imc::replica::testing
