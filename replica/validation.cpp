// Command validation before apply (DESIGN.md §5); see validation.h.
#include "replica/validation.h"

#include <algorithm>
#include <bit>
#include <cstdio>
#include <functional>

#include "protocol/bytes.h"
#include "replica/scene.h"
#include "replica/scene_objects.h"

namespace imc::replica {
namespace {

std::string float_bits(float f) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.9g (0x%08x)", static_cast<double>(f),
                std::bit_cast<std::uint32_t>(f));
  return buf;
}

std::string vec_bits(const protocol::Vec3& v) {
  std::string out;
  out.append("(").append(float_bits(v[0])).append(", ").append(float_bits(v[1]));
  out.append(", ").append(float_bits(v[2])).append(")");
  return out;
}

std::uint32_t be32(const protocol::Bytes& b, std::size_t at) {
  return (std::uint32_t{b[at]} << 24) | (std::uint32_t{b[at + 1]} << 16) |
         (std::uint32_t{b[at + 2]} << 8) | std::uint32_t{b[at + 3]};
}

// INFO TEXTURE's inline image: empty (a bundled image id) or a PNG within the bounds of
// protocol/command.h, judged by its signature and IHDR chunk (the pixels are decoded
// where they are drawn, view/scene_view.h, which shows nothing and keeps the reason if
// they are broken).
void check_info_image(const protocol::Bytes& b,
                      const std::function<void(std::string, std::string, std::string)>& differ) {
  if (b.empty()) return;
  if (b.size() > protocol::kMaxInfoImageBytes) {
    differ("image_bytes", "at most " + std::to_string(protocol::kMaxInfoImageBytes) + " bytes",
           std::to_string(b.size()) + " bytes");
    return;
  }
  static constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  // signature, IHDR's length and type, width, height: 24 bytes at least
  if (b.size() < 24 || !std::equal(kSignature, kSignature + 8, b.begin()) || be32(b, 8) != 13 ||
      b[12] != 'I' || b[13] != 'H' || b[14] != 'D' || b[15] != 'R') {
    differ("image_bytes", "a PNG (signature and IHDR)",
           std::to_string(b.size()) + " bytes that are not");
    return;
  }
  const std::uint32_t w = be32(b, 16), h = be32(b, 20);
  const std::uint32_t side = protocol::kMaxInfoImageSide;
  if (w == 0 || h == 0 || w > side || h > side) {
    differ("image_size", "1x1 to " + std::to_string(side) + "x" + std::to_string(side),
           std::to_string(w) + "x" + std::to_string(h));
  }
}

}  // namespace

std::string Rejection::message() const {
  std::string out = "seq ";
  out.append(std::to_string(seq))
      .append(" ")
      .append(protocol::command_name(command))
      .append(" rejected: ");
  for (std::size_t i = 0; i < differences.size(); ++i) {
    const protocol::Difference& d = differences[i];
    if (i > 0) out.append("; ");
    out.append(d.field).append(" expected ").append(d.expected).append(" found ").append(d.found);
  }
  return out;
}

protocol::DivergenceReport Rejection::to_report() const {
  return protocol::DivergenceReport{seq, command, differences};
}

std::optional<Rejection> validate_command(const Scene& scene, const protocol::Command& command) {
  Rejection r;
  r.command = protocol::command_id(command);
  r.seq = protocol::sequence_number(command);
  auto differ = [&](std::string field, std::string expected, std::string found) {
    r.differences.push_back({std::move(field), std::move(expected), std::move(found)});
  };
  if (!protocol::is_replicated(command)) {
    differ("command", "a replicated command", std::string(protocol::command_name(command)));
    return r;
  }
  if (scene.is_shut_down()) {
    differ("state", "running", "shut down");
    return r;
  }
  const std::uint64_t next = scene.last_seq() + 1;
  if (r.seq != next) differ("seq", std::to_string(next), std::to_string(r.seq));
  const std::uint64_t own = scene.hash();
  const std::uint64_t theirs = protocol::pre_state_hash(command);
  if (own != theirs) differ("pre_state_hash", protocol::hex64(theirs), protocol::hex64(own));
  // ACTION's and PIPE_EDIT's check data: the master's pre-state vertex, bit-exact.
  auto check_vertex = [&](std::uint32_t id, const protocol::Vec3& position, std::uint32_t degree) {
    if (id == protocol::kNoVertex) return;
    const mesh::Mesh& m = scene.mesh();
    const mesh::VertexId v(id);
    if (!m.is_live(v)) {
      std::string found = "deleted";
      if (id >= m.vertex_slots()) {
        found = "absent (";
        found.append(std::to_string(m.vertex_slots())).append(" slots)");
      }
      differ("vertex_id", std::to_string(id).append(" live"), found);
      return;
    }
    const glm::vec3 p = m.position(v);
    const protocol::Vec3 found{p.x, p.y, p.z};
    bool same = true;
    for (int i = 0; i < 3; ++i) {
      same = same &&
             std::bit_cast<std::uint32_t>(found[i]) == std::bit_cast<std::uint32_t>(position[i]);
    }
    if (!same) differ("vertex_position", vec_bits(position), vec_bits(found));
    const std::uint32_t own_degree = m.degree(v);
    if (own_degree != degree)
      differ("vertex_degree", std::to_string(degree), std::to_string(own_degree));
  };
  if (const auto* a = std::get_if<protocol::Action>(&command))
    check_vertex(a->vertex_id, a->vertex_position, a->vertex_degree);
  if (const auto* e = std::get_if<protocol::PipeEdit>(&command))
    check_vertex(e->vertex_id, e->vertex_position, e->vertex_degree);
  if (const auto* t = std::get_if<protocol::InfoTexture>(&command))
    check_info_image(t->image_bytes, differ);
  if (const auto* o = std::get_if<protocol::ObjectCommand>(&command)) {
    for (protocol::Difference& d : SceneObjects::check(scene, *o))
      r.differences.push_back(std::move(d));
  }
  if (r.differences.empty()) return std::nullopt;
  return r;
}

}  // namespace imc::replica
