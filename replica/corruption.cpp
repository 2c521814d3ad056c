// Deliberate, deterministic divergences for tests (see corruption.h).
#include "replica/corruption.h"

#include <bit>
#include <charconv>
#include <cstring>

namespace imc::replica {
namespace {

struct Named {
  CorruptionKind kind;
  std::string_view name;
};
constexpr Named kNames[] = {
    {CorruptionKind::vertex, "vertex"},
    {CorruptionKind::colour, "colour"},
    {CorruptionKind::freelist, "freelist"},
    {CorruptionKind::radius, "radius"},
    {CorruptionKind::far_vertex, "far-vertex"},
    {CorruptionKind::edit_mode, "edit-mode"},
    {CorruptionKind::drag, "drag"},
    {CorruptionKind::info, "info"},
    {CorruptionKind::gallery, "gallery"},
};

base::Status nothing(std::string_view what) {
  return base::Error{base::ErrorKind::bad_value, "corruption",           {},
                     std::string(what),          "something to corrupt", "none"};
}

float flip_low_bit(float f) {
  return std::bit_cast<float>(std::bit_cast<std::uint32_t>(f) ^ 1u);
}

// The region of the last edit: the drag selection's centre if any, else the live vertex
// of lowest id (deterministic on every instance).
std::optional<mesh::VertexId> anchor(const Scene& scene) {
  const mesh::Mesh& m = scene.mesh();
  if (scene.state().drag.has_selection && m.is_live(scene.state().drag.selection.centre)) {
    return scene.state().drag.selection.centre;
  }
  for (std::uint32_t i = 0; i < m.vertex_slots(); ++i) {
    if (m.is_live(mesh::VertexId(i))) return mesh::VertexId(i);
  }
  return std::nullopt;
}

// The `salt`-th live vertex (mod count), counting in id order from the anchor.
std::optional<mesh::VertexId> near_vertex(const Scene& scene, std::uint64_t salt) {
  const mesh::Mesh& m = scene.mesh();
  auto a = anchor(scene);
  if (!a || m.vertex_count() == 0) return std::nullopt;
  std::uint64_t skip = salt % m.vertex_count();
  for (std::uint32_t k = 0; k < m.vertex_slots(); ++k) {
    const mesh::VertexId v((a->idx + k) % m.vertex_slots());
    if (!m.is_live(v)) continue;
    if (skip == 0) return v;
    --skip;
  }
  return a;
}

mesh::VertexId farthest_from(const mesh::Mesh& m, mesh::VertexId a) {
  const glm::vec3 p = m.position(a);
  mesh::VertexId best = a;
  float best_d = -1;
  for (std::uint32_t i = 0; i < m.vertex_slots(); ++i) {
    const mesh::VertexId v(i);
    if (!m.is_live(v)) continue;
    const glm::vec3 d = m.position(v) - p;
    const float dd = glm::dot(d, d);
    if (dd > best_d) {
      best_d = dd;
      best = v;
    }
  }
  return best;
}

}  // namespace

std::string_view corruption_name(CorruptionKind kind) {
  for (const Named& n : kNames) {
    if (n.kind == kind) return n.name;
  }
  return "unknown";
}

std::optional<CorruptionKind> parse_corruption(std::string_view name) {
  if (name == "color") return CorruptionKind::colour;
  for (const Named& n : kNames) {
    if (n.name == name) return n.kind;
  }
  return std::nullopt;
}

base::Result<CorruptAt> parse_corrupt_at(std::string_view text) {
  auto error = [&](std::uint64_t at, const char* field, std::string expected,
                   std::string_view got) {
    return base::Error{base::ErrorKind::bad_value, "corrupt-at",    base::at_offset(at), field,
                       std::move(expected),        std::string(got)};
  };
  const std::size_t colon = text.find(':');
  if (colon == std::string_view::npos) {  // the whole text is at fault, no one place
    return base::Error{base::ErrorKind::bad_value, "corrupt-at", {}, "", "SEQ:WHAT",
                       std::string(text)};
  }
  const std::string_view seq_text = text.substr(0, colon);
  std::uint64_t seq = 0;
  const auto [end, ec] = std::from_chars(seq_text.data(), seq_text.data() + seq_text.size(), seq);
  if (ec != std::errc() || end != seq_text.data() + seq_text.size() || seq == 0) {
    return error(0, "seq", "a sequence number >= 1", seq_text);
  }
  const std::string_view what = text.substr(colon + 1);
  const auto kind = parse_corruption(what);
  if (!kind) {
    std::string names;
    for (const Named& n : kNames) names.append(names.empty() ? "" : "|").append(n.name);
    return error(colon + 1, "kind", names, what);
  }
  return CorruptAt{seq, *kind};
}

base::Status corrupt(Scene& scene, CorruptionKind kind, std::uint64_t salt) {
  mesh::Mesh& m = scene.mutable_mesh_for_corruption();
  ModellerState& s = scene.mutable_state_for_corruption();
  switch (kind) {
    case CorruptionKind::vertex: {
      auto v = near_vertex(scene, salt);
      if (!v) return nothing("vertex");
      glm::vec3 p = m.position(*v);
      p[static_cast<int>(salt % 3)] = flip_low_bit(p[static_cast<int>(salt % 3)]);
      m.set_position(*v, p);
      return base::Ok{};
    }
    case CorruptionKind::colour: {
      auto v = near_vertex(scene, salt);
      if (!v) return nothing("colour");
      glm::vec4 c = m.color(*v);
      c[static_cast<int>(salt % 4)] = flip_low_bit(c[static_cast<int>(salt % 4)]);
      m.set_color(*v, c);
      return base::Ok{};
    }
    case CorruptionKind::freelist: {
      // Takes two slots off the vertex free list (or new ones) and frees them in the
      // order taken, so the top two entries swap (or free slots appear).
      const mesh::VertexId a = m.new_vertex();
      const mesh::VertexId b = m.new_vertex();
      m.delete_vertex(a);
      m.delete_vertex(b);
      return base::Ok{};
    }
    case CorruptionKind::radius:
      s.cursor_radius_m = flip_low_bit(s.cursor_radius_m);
      return base::Ok{};
    case CorruptionKind::far_vertex: {
      auto a = anchor(scene);
      if (!a) return nothing("far-vertex");
      const mesh::VertexId v = farthest_from(m, *a);
      glm::vec3 p = m.position(v);
      p.x = flip_low_bit(p.x);
      m.set_position(v, p);
      return base::Ok{};
    }
    case CorruptionKind::edit_mode:
      s.edit_mode =
          static_cast<protocol::EditMode>((static_cast<int>(s.edit_mode) + 1 + salt % 2) % 3);
      return base::Ok{};
    case CorruptionKind::drag:
      s.drag.dragging = !s.drag.dragging;
      return base::Ok{};
    case CorruptionKind::info:
      s.info.text += "!";
      return base::Ok{};
    case CorruptionKind::gallery:
      if (s.gallery.empty()) return nothing("gallery");
      s.gallery[salt % s.gallery.size()].name += "!";
      return base::Ok{};
  }
  return nothing("kind");
}

}  // namespace imc::replica
