// IMC objects in standard PLY files (issue 14 item 3, docs/mesh_files.md "IMC objects"):
// the mesh as every PLY reader knows it (binary little-endian, float x y z, uchar red
// green blue alpha) plus what only IMC needs, where other readers do not look: the exact
// vertex colour as float imc_c0..imc_c3 (RGBA, or a landscape's four material weights)
// and `comment IMC ...` header lines with the modeller kind, the object transform and a
// pipe set's skeleton. One header for the writer and the reader; pure functions on
// memory buffers; not on the replicated path (the master writes, a load parses).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "base/error.h"
#include "mesh/import.h"
#include "mesh/mesh.h"
#include "mesh/pipes.h"

namespace imc::mesh {

inline constexpr std::uint32_t kImcObjectVersion = 1;  // "comment IMC object 1"

enum class ObjectKind : std::uint8_t { blob, landscape, pipes, imported };

// Where an object stands in the room: p_room = position + rotation * (scale * p_object).
struct ObjectTransform {
  glm::vec3 position_m{0.0f};
  glm::vec4 rotation_wxyz{1.0f, 0.0f, 0.0f, 0.0f};  // unit quaternion, w first
  float scale = 1.0f;                               // uniform, > 0
  bool operator==(const ObjectTransform&) const = default;
};

struct ImcObjectMeta {
  ObjectKind kind = ObjectKind::imported;
  ObjectTransform transform;
  // kind pipes: the skeleton (mesh/pipes.h). In a file and in what read_imc_ply returns,
  // ring vertex ids are indices into the file's vertices (MeshData::positions), which
  // the writer numbers as mesh_to_data does (live vertices in id order).
  PipeSet pipes;
  bool operator==(const ImcObjectMeta&) const = default;
};

struct ImcPlyWriteOptions {
  // The colours red green blue alpha show for a landscape, whose vertex colours are
  // weights of these four materials (sand, grass, rock, snow; room/palette.h).
  std::array<glm::vec3, 4> material_rgb{glm::vec3(0.9f, 0.8f, 0.55f), glm::vec3(0.3f, 0.6f, 0.2f),
                                        glm::vec3(0.5f, 0.48f, 0.45f),
                                        glm::vec3(0.95f, 0.97f, 1.0f)};
};

// The live part of `mesh` (mesh_to_data) with `meta`. Colours are always written (the
// display colour as uchar, the exact one as float imc_c0..3); uvs when not all zero.
// Comment floats use %.9g, which reads back to the same float.
std::string write_imc_ply(const Mesh& mesh, const ImcObjectMeta& meta,
                          const ImcPlyWriteOptions& options = {});

struct ImcPly {
  MeshData data;                      // as parse_ply reads it (colours: imc_c0..3 when present)
  std::optional<ImcObjectMeta> meta;  // none: a plain PLY without IMC comments
};

// parse_ply plus the IMC comments. A file without "comment IMC" lines reads as plain
// (meta none). A malformed IMC comment refuses the whole load, naming the header line:
// "<name>:<line>: IMC comment: <reason>".
base::Result<ImcPly> read_imc_ply(std::string_view bytes, std::string_view name);

// The colours a file shows (its uchar red green blue alpha, unrounded): a landscape's
// weights as the mean of the material colours, every other kind's colours as they are.
[[nodiscard]] std::vector<glm::vec4> shown_colours(const ImcPly& file,
                                                   const ImcPlyWriteOptions& options = {});

[[nodiscard]] std::string_view object_kind_word(ObjectKind kind);  // "blob", "landscape", ...

}  // namespace imc::mesh
