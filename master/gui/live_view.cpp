#include "master/gui/live_view.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>

#include "master/tool_layout.h"

namespace imc::master::gui {

render::RenderOptions render_options(const config::Config& c) {
  render::RenderOptions o;
  o.draw_environment = c.draw_environment;
  o.draw_shadows = c.draw_shadows;
  o.use_shaders = c.use_shaders;
  o.shadow_mapping = c.shadow_mapping;
  o.multi_texture = c.multi_texture;
  return o;
}

namespace {

render::ToolModel model_of(ToolId id) {
  using M = render::ToolModel;
  switch (id) {
    case ToolId::cursor_bigger: return M::plus;
    case ToolId::sculpt_mode: return M::sphere;
    case ToolId::paint_mode: return M::brush;
    case ToolId::save: return M::disk;
    case ToolId::cursor_smaller: return M::minus;
    case ToolId::drag_mode: return M::drag;
    case ToolId::pipes: return M::pipe;
    case ToolId::landscape: return M::landscape;
    case ToolId::blob_cube: return M::cube;
    case ToolId::blob_sphere: return M::sphere;
    case ToolId::blob_cylinder: return M::cylinder;
    case ToolId::blob_cone: return M::cone;
    case ToolId::blob_pyramid: return M::pyramid;
    case ToolId::reset: return M::reset;
    default: break;
  }
  const auto n = static_cast<std::uint32_t>(id);
  if (n >= static_cast<std::uint32_t>(ToolId::color_0) && n < static_cast<std::uint32_t>(ToolId::load_0))
    return M::palette;
  return M::saved_mesh;
}

}  // namespace

render::ToolShelfState shelf_tools(std::optional<std::uint32_t> selected) {
  render::ToolShelfState s;
  for (const ToolModel& t : tool_layout()) {
    render::ShelfTool st;
    st.name = std::string(t.name);
    st.model = model_of(t.id);
    st.side = t.position[0] < 0.0 ? render::ShelfSide::left : render::ShelfSide::right;
    st.slot = static_cast<int>(std::lround((t.position[2] + 1.05) / 0.45));
    st.tier = t.position[1] > 1.26 ? 1 : 0;
    st.selected = selected && *selected == static_cast<std::uint32_t>(t.id);
    if (st.model == render::ToolModel::palette) st.color = {t.color[0], t.color[1], t.color[2], 1.0f};
    s.tools.push_back(std::move(st));
  }
  return s;
}

render::ViewState view_from_sync(const protocol::SyncBuffer& b) {
  auto v3 = [](const protocol::Vec3& v) { return glm::vec3(v[0], v[1], v[2]); };
  auto q = [](const protocol::Quat& r) { return glm::quat(r[0], r[1], r[2], r[3]); };  // w, x, y, z
  render::ViewState v;
  v.head.position = 0.5f * (v3(b.eye_left) + v3(b.eye_right));
  v.head.orientation = q(b.rotation);
  v.wand.position = v3(b.joystick_position);
  v.wand.orientation = q(b.joystick_rotation);
  v.cursor.visible = true;
  v.cursor.position = v3(b.display_position);
  v.cursor.radius_m = b.cursor_radius;
  return v;
}

render::Image read_window_pixels(int width, int height) {
  render::Image img(width, height);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, img.rgba.data());
  const std::size_t row = static_cast<std::size_t>(width) * 4;
  for (int y = 0; y < height / 2; ++y) {
    std::swap_ranges(img.rgba.begin() + static_cast<std::ptrdiff_t>(y * row),
                     img.rgba.begin() + static_cast<std::ptrdiff_t>((y + 1) * row),
                     img.rgba.begin() + static_cast<std::ptrdiff_t>((height - 1 - y) * row));
  }
  for (std::size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;  // the window is opaque
  return img;
}

SceneDrawer::Created SceneDrawer::create(const config::Config& config) {
  Created out;
  auto r = render::ViewRenderer::create();
  if (!r.renderer) {
    out.error = r.error;
    return out;
  }
  std::unique_ptr<SceneDrawer> d(new SceneDrawer());
  d->renderer_ = std::move(r.renderer);
  d->buffers_ = std::make_unique<render::SurfaceBuffers>();
  d->options_ = render_options(config);
  out.drawer = std::move(d);
  return out;
}

namespace {
// A cheap fingerprint of what the info board shows, to rebuild its text only on change.
std::string info_key(const render::InfoScreenState& info) {
  std::string k = std::to_string(static_cast<int>(info.layout)) + "|" + std::to_string(info.opacity) + "|" +
                  std::to_string(info.image.width) + "x" + std::to_string(info.image.height) + "|" +
                  std::to_string(info.image.rgba.size());
  for (const auto& l : info.lines)
    k += "|" + l.text + "@" + std::to_string(l.color.r) + "," + std::to_string(l.color.g) + "," +
         std::to_string(l.color.b);
  return k;
}
}  // namespace

render::FrameInput SceneDrawer::prepare(const replica::Scene& scene, const render::ViewState& view,
                                        std::uint64_t now_ms) {
  stats_.mesh = surface_.sync(scene.mesh(), *buffers_);
  const render::SceneView sv = reader_.read(scene, now_ms);
  stats_.tools_changed = !shown_tool_ || *shown_tool_ != sv.selected_tool;
  if (stats_.tools_changed) {
    renderer_->set_tools(shelf_tools(sv.selected_tool));
    shown_tool_ = sv.selected_tool;
  }
  if (const std::string key = info_key(sv.info); key != shown_info_) {
    renderer_->set_info_screen(sv.info);
    shown_info_ = key;
  }
  render::FrameInput f;
  f.view = view;
  f.options = options_;
  render::SceneReader::apply(sv, f);
  // The Scene says whether this is a landscape; the config may switch blending off.
  f.options.multi_texture = f.options.multi_texture && options_.multi_texture;
  f.mesh = buffers_.get();
  return f;
}

}  // namespace imc::master::gui
