#include "master/gui/object_list.h"

#include <algorithm>
#include <cstdio>

#include "replica/scene_objects.h"

namespace imc::master::gui {
namespace {

const char* shape_word(protocol::BlobShape s) {
  switch (s) {
    case protocol::BlobShape::none:
      return "";
    case protocol::BlobShape::sphere:
      return "sphere";
    case protocol::BlobShape::cube:
      return "cube";
    case protocol::BlobShape::cylinder:
      return "cylinder";
    case protocol::BlobShape::cone:
      return "cone";
    case protocol::BlobShape::pyramid:
      return "pyramid";
    case protocol::BlobShape::imported:
      return "imported";
  }
  return "";
}

render::MasterGuiState::ObjectRow row(std::uint32_t id, bool active,
                                      const replica::CreationRecord& creation,
                                      const protocol::Transform& t, const mesh::Mesh& m) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "%u  %s  %zu faces  at (%.2f, %.2f, %.2f)  rotation (%.2f, %.2f, %.2f, %.2f)  "
                "scale %.2f",
                id, object_kind_text(creation).c_str(), static_cast<std::size_t>(m.face_count()),
                double(t.position[0]), double(t.position[1]), double(t.position[2]),
                double(t.rotation[0]), double(t.rotation[1]), double(t.rotation[2]),
                double(t.rotation[3]), double(t.scale));
  return {id, active, buf};
}

}  // namespace

std::string object_kind_text(const replica::CreationRecord& creation) {
  switch (creation.kind) {
    case protocol::ModellerKind::pipes:
      return "pipes";
    case protocol::ModellerKind::landscape:
      return "landscape";
    case protocol::ModellerKind::blob:
      break;
  }
  const std::string shape = shape_word(creation.shape);
  return shape.empty() ? "blob" : "blob " + shape;
}

std::vector<render::MasterGuiState::ObjectRow> object_rows(const replica::Scene& scene) {
  const replica::ObjectTable& t = scene.objects();
  std::vector<render::MasterGuiState::ObjectRow> rows;
  rows.reserve(t.parked.size() + 1);
  rows.push_back(row(t.active_id, true, scene.creation(), t.active_transform, scene.mesh()));
  for (const replica::SceneObject& o : t.parked)
    rows.push_back(row(o.id, false, o.creation, o.transform, o.mesh));
  std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  return rows;
}

}  // namespace imc::master::gui
