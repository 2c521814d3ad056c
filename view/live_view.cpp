#include "view/live_view.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "render/camera.h"
#include "render/framebuffer.h"
#include "render/mesh_thumbnail.h"
#include "render/textures.h"
#include "room/tool_shelf.h"

namespace imc::view {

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

render::ToolModel model_of(room::ToolId id) {
  using M = render::ToolModel;
  switch (id) {
    case room::ToolId::cursor_bigger:
      return M::plus;
    case room::ToolId::sculpt_mode:
      return M::sphere;
    case room::ToolId::paint_mode:
      return M::brush;
    case room::ToolId::save:
      return M::disk;
    case room::ToolId::cursor_smaller:
      return M::minus;
    case room::ToolId::drag_mode:
      return M::drag;
    case room::ToolId::pipes:
      return M::pipe;
    case room::ToolId::landscape:
      return M::landscape;
    case room::ToolId::blob_cube:
      return M::cube;
    case room::ToolId::blob_sphere:
      return M::sphere;
    case room::ToolId::blob_cylinder:
      return M::cylinder;
    case room::ToolId::blob_cone:
      return M::cone;
    case room::ToolId::blob_pyramid:
      return M::pyramid;
    case room::ToolId::reset:
      return M::reset;
    case room::ToolId::undo:
      return M::undo;
    case room::ToolId::redo:
      return M::redo;
    case room::ToolId::colour_previous:  // minus and plus in the colour tools' tint
      return M::minus;
    case room::ToolId::colour_next:
      return M::plus;
    case room::ToolId::grab_object:
      return M::grab;
    case room::ToolId::duplicate_object:
      return M::duplicate;
    case room::ToolId::delete_object:
    case room::ToolId::delete_pipe:
      return M::remove;
    case room::ToolId::cut_pipe:
    case room::ToolId::shorten_pipe:
      return M::pipe;
    case room::ToolId::pipe_radius:
      return M::plus;
    case room::ToolId::segment_radius:
      return M::minus;
    default:
      break;
  }
  const auto n = static_cast<std::uint32_t>(id);
  if (n >= static_cast<std::uint32_t>(room::ToolId::color_0) &&
      n < static_cast<std::uint32_t>(room::ToolId::load_0))
    return M::palette;
  return M::saved_mesh;
}

}  // namespace

render::ToolShelfState shelf_tools(std::optional<std::uint32_t> selected,
                                   std::optional<std::uint32_t> highlighted) {
  render::ToolShelfState s;
  for (const room::ShelfTool& t : room::tool_shelf()) {
    render::ShelfTool st;
    st.name = std::string(t.name);
    st.model = model_of(t.id);
    st.side = t.side;
    st.slot = t.slot;
    st.tier = t.tier;
    const auto id = static_cast<std::uint32_t>(t.id);
    st.selected = selected && *selected == id;
    st.highlighted = highlighted && *highlighted == id;
    // The palette tools in the colour they paint (real RGB since issue 14; a landscape
    // paints the material nearest to it), the colour steps in their tint.
    if (t.color[3] > 0.0f) st.color = {t.color[0], t.color[1], t.color[2], 1.0f};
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

base::Result<std::unique_ptr<SceneDrawer>> SceneDrawer::create(const config::Config& config) {
  auto r = render::ViewRenderer::create();
  if (!r) return std::move(r).error();
  std::unique_ptr<SceneDrawer> d(new SceneDrawer());
  d->renderer_ = std::move(r.value());
  d->buffers_ = std::make_unique<render::SurfaceBuffers>();
  d->options_ = render_options(config);
  return d;
}

namespace {
// A cheap fingerprint of what the info board shows, to rebuild its text only on change.
std::string info_key(const render::InfoScreenState& info) {
  std::string k = std::to_string(static_cast<int>(info.layout)) + "|" +
                  std::to_string(info.opacity) + "|" + std::to_string(info.image.width) + "x" +
                  std::to_string(info.image.height) + "|" + std::to_string(info.image.rgba.size());
  for (const auto& l : info.lines)
    k += "|" + l.text + "@" + std::to_string(l.color.r) + "," + std::to_string(l.color.g) + "," +
         std::to_string(l.color.b);
  return k;
}
}  // namespace

namespace {
constexpr int kThumbnailPixels = 128;

// A picture for a save whose mesh this program never had: the dark board colour.
render::InfoImage blank_picture() {
  render::InfoImage img;
  img.width = img.height = 4;
  img.rgba.assign(4 * 4 * 4, 0);
  for (std::size_t i = 0; i < img.rgba.size(); i += 4) {
    img.rgba[i] = img.rgba[i + 1] = img.rgba[i + 2] = 40;
    img.rgba[i + 3] = 255;
  }
  return img;
}
}  // namespace

void SceneDrawer::on_applied(const replica::Scene& scene) {
  const auto& g = scene.state().gallery;
  if (g.empty() || g.front().seq != scene.last_seq()) return;  // not a MESH_SAVED
  thumbnail_newest_save(scene);
}

void SceneDrawer::thumbnail_newest_save(const replica::Scene& scene) {
  const auto& g = scene.state().gallery;
  if (g.empty() || thumbnails_.count(g.front().seq) != 0) return;
  const render::Bounds b = render::mesh_bounds(scene.mesh());
  render::InfoImage picture = blank_picture();
  if (!b.empty) {
    render::MeshSurface surface;
    render::SurfaceBuffers buffers;
    surface.sync(scene.mesh(), buffers);
    auto fb = render::Framebuffer::create(kThumbnailPixels, kThumbnailPixels);
    if (fb) {
      // As render_thumbnail (render/thumbnail.h): the mesh alone, framed by its box.
      const render::Framing framing = render::frame_box(b.lo, b.hi, 35.0f, 1.0f);
      render::FrameInput f;
      f.view_projection = framing.view_projection;
      f.eye = framing.eye;
      f.options.draw_environment = false;
      f.options.draw_shadows = false;
      // A landscape's vertex colours are material weights: blend them as the views do.
      f.options.multi_texture =
          options_.multi_texture && scene.creation().kind == protocol::ModellerKind::landscape;
      f.mesh = &buffers;
      fb.value()->bind();
      renderer_->draw(f);
      render::Image img = fb.value()->read_pixels();
      picture = render::InfoImage{img.width, img.height, std::move(img.rgba)};
    }
  }
  thumbnails_[g.front().seq] = std::move(picture);
  // Keep only what the Scene's gallery still lists.
  for (auto it = thumbnails_.begin(); it != thumbnails_.end();) {
    const bool listed =
        std::any_of(g.begin(), g.end(), [&](const auto& e) { return e.seq == it->first; });
    it = listed ? std::next(it) : thumbnails_.erase(it);
  }
}

render::FrameInput SceneDrawer::prepare(const replica::Scene& scene, const render::ViewState& view,
                                        std::uint64_t now_ms) {
  stats_.mesh = surface_.sync(scene.mesh(), *buffers_);
  const view::SceneView sv = reader_.read(scene, now_ms);
  stats_.info_image_error = reader_.image_error() ? reader_.image_error()->message() : "";
  const auto tools = std::make_pair(sv.selected_tool, sv.highlighted_tool);
  stats_.tools_changed = !shown_tools_ || *shown_tools_ != tools;
  if (stats_.tools_changed) {
    renderer_->set_tools(shelf_tools(tools.first, tools.second));
    shown_tools_ = tools;
  }
  if (const std::string key = info_key(sv.info); key != shown_info_) {
    renderer_->set_info_screen(sv.info);
    shown_info_ = key;
  }
  std::string gallery_key;
  for (const auto& e : scene.state().gallery) {
    gallery_key += std::to_string(e.seq) + (thumbnails_.count(e.seq) != 0 ? "+" : "-") + ",";
  }
  if (gallery_key != shown_gallery_) {
    render::GalleryState gallery;  // most recent first, as the Scene lists them
    for (const auto& e : scene.state().gallery) {
      const auto it = thumbnails_.find(e.seq);
      gallery.thumbnails.push_back(it != thumbnails_.end() ? it->second : blank_picture());
    }
    renderer_->set_gallery(gallery);
    shown_gallery_ = gallery_key;
  }
  render::FrameInput f;
  f.view = view;
  f.options = options_;
  view::SceneReader::apply(sv, f);
  // The Scene says whether this is a landscape; the config may switch blending off.
  f.options.multi_texture = f.options.multi_texture && options_.multi_texture;
  f.mesh = buffers_.get();
  f.mesh_model = object_model(scene.objects().active_transform);
  prepare_objects(scene, f);
  return f;
}

glm::mat4 object_model(const protocol::Transform& t) {
  const glm::quat q(t.rotation[0], t.rotation[1], t.rotation[2], t.rotation[3]);
  return glm::translate(glm::mat4(1.0f), glm::vec3(t.position[0], t.position[1], t.position[2])) *
         glm::mat4_cast(q) * glm::scale(glm::mat4(1.0f), glm::vec3(t.scale));
}

void SceneDrawer::prepare_objects(const replica::Scene& scene, render::FrameInput& f) {
  const replica::ObjectTable& table = scene.objects();
  for (auto it = objects_.begin(); it != objects_.end();) {
    it = table.find(it->first) != nullptr ? std::next(it) : objects_.erase(it);
  }
  for (const replica::SceneObject& o : table.parked) {
    ObjectSurface& s = objects_[o.id];
    if (!s.buffers) s.buffers = std::make_unique<render::SurfaceBuffers>();
    if (s.revision != o.mesh.revision()) {
      s.surface.reset();
      (void)s.surface.sync(o.mesh, *s.buffers);
      s.revision = o.mesh.revision();
    }
    f.objects.push_back(render::ObjectDraw{
        s.buffers.get(), object_model(o.transform),
        o.creation.kind == protocol::ModellerKind::landscape && options_.multi_texture});
  }
}

}  // namespace imc::view
