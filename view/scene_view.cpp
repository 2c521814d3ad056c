#include "view/scene_view.h"

namespace imc::view {

SceneView SceneReader::read(const replica::Scene& scene, std::uint64_t now_ms) {
  const replica::ModellerState& s = scene.state();
  SceneView v;
  v.cursor_radius_m = s.cursor_radius_m;
  v.dragging = s.drag.dragging;
  v.debug_mesh = s.debug_mesh;
  v.multi_texture = scene.creation().kind == protocol::ModellerKind::landscape;
  if (s.tools.selected != replica::kNoTool) v.selected_tool = s.tools.selected;
  if (s.tools.highlighted != replica::kNoTool) v.highlighted_tool = s.tools.highlighted;
  const replica::InfoScreenState& info = s.info;
  const float opacity = fade_.opacity(info.message_seq, info.duration_ms, info.fixed, now_ms);
  v.info =
      render::info_from_text(info.text, {info.color[0], info.color[1], info.color[2]}, opacity);
  if (info.texture_bytes.empty()) {
    image_ = {};
    image_error_.reset();
    image_id_ = 0;
    image_bytes_ = 0;
  } else if (info.texture_id != image_id_ || info.texture_bytes.size() != image_bytes_) {
    auto decoded = render::decode_image(info.texture_bytes.data(), info.texture_bytes.size());
    image_ = decoded ? std::move(decoded.value()) : render::InfoImage{};
    image_error_.reset();
    if (!decoded) image_error_ = std::move(decoded).error();
    image_id_ = info.texture_id;
    image_bytes_ = info.texture_bytes.size();
  }
  if (render::is_drawable(image_)) {
    v.info.image = image_;
    v.info.layout =
        v.info.lines.empty() ? render::InfoLayout::image_only : render::InfoLayout::image_left;
  }
  return v;
}

void SceneReader::apply(const SceneView& v, render::FrameInput& f) {
  f.view.cursor.radius_m = v.cursor_radius_m;
  f.view.cursor.dragging = v.dragging;
  f.options.debug_mesh = v.debug_mesh;
  f.options.multi_texture = v.multi_texture;
}

}  // namespace imc::view
