#include "render/view_renderer.h"

#include <cmath>

#include <epoxy/gl.h>
#include <glm/gtc/matrix_transform.hpp>

#include "render/gl_program.h"
#include "render/shaders.h"
#include "render/shadow_map.h"
#include "render/textures.h"

namespace imc::render {

namespace {
glm::mat3 normal_matrix(const glm::mat4& m) {
  return glm::transpose(glm::inverse(glm::mat3(m)));
}

void set_common(GlProgram& p, const FrameInput& f, const glm::mat4& model) {
  p.use();
  p.set("u_view_proj", f.view_projection.view_projection());
  p.set("u_model", model);
}
}  // namespace

glm::mat4 shadow_matrix(glm::vec3 l, float height) {
  const float a = l.x / l.y, c = l.z / l.y;
  glm::mat4 m(1.0f);
  m[1] = glm::vec4(-a, 0.0f, -c, 0.0f);
  m[3] = glm::vec4(a * height, height, c * height, 1.0f);
  return m;
}

ViewRenderer::ViewRenderer() : light_dir_(glm::normalize(glm::vec3(0.35f, 1.0f, 0.45f))) {}
ViewRenderer::~ViewRenderer() = default;

base::Result<std::unique_ptr<ViewRenderer>> ViewRenderer::create(const EnvironmentLayout& layout) {
  std::unique_ptr<ViewRenderer> r(new ViewRenderer());
  r->layout_ = layout;
  struct Spec {
    std::unique_ptr<GlProgram>* slot;
    const char* name;
    const char* vs;
    const char* fs;
  };
  const Spec specs[] = {{&r->lit_, "lit", shaders::kLitVertex, shaders::kLitFragment},
                        {&r->simple_, "simple", shaders::kSimpleVertex, shaders::kSimpleFragment},
                        {&r->unlit_, "unlit", shaders::kUnlitVertex, shaders::kUnlitFragment},
                        {&r->sky_, "sky", shaders::kSkyVertex, shaders::kSkyFragment}};
  for (const Spec& s : specs) {
    auto built = GlProgram::build(s.name, s.vs, s.fs);
    if (!built) return std::move(built).error();
    *s.slot = std::move(built.value());
  }
  r->detail_ = std::make_unique<GlTexture>(make_texture(Material::detail));
  r->sand_ = std::make_unique<GlTexture>(make_texture(Material::sand));
  r->grass_ = std::make_unique<GlTexture>(make_texture(Material::grass));
  r->rock_ = std::make_unique<GlTexture>(make_texture(Material::rock));
  r->snow_ = std::make_unique<GlTexture>(make_texture(Material::snow));
  r->floor_tex_ = std::make_unique<GlTexture>(make_texture(Material::floor_tiles));
  r->info_image_ = std::make_unique<GlTexture>(Image());
  r->shadow_map_ = std::make_unique<ShadowMap>();
  // The shadow sampler lives on unit 5 for good: a sampler2DShadow sharing a unit with
  // a sampler2D (both default to 0) would make every lit draw fail.
  r->lit_->use();
  r->lit_->set("u_shadow_map", 5);
  r->lit_->set("u_shadow_on", 0);
  for (auto* b : {&r->sky_box_, &r->ground_, &r->floor_, &r->shelves_, &r->tools_, &r->info_panel_,
                  &r->info_text_, &r->info_quad_, &r->ring_, &r->gallery_frames_}) {
    *b = std::make_unique<GpuBatch>();
  }
  Triangles box;
  add_box(box, glm::scale(glm::mat4(1.0f), glm::vec3(100.0f)), glm::vec4(1.0f));
  r->sky_box_->upload(box, Primitive::triangles);
  r->ground_->upload(build_ground(layout), Primitive::triangles);
  r->floor_->upload(build_floor(layout), Primitive::triangles);
  r->shelves_->upload(build_shelves(layout), Primitive::triangles);
  Lines ring;  // unit circle in the xy plane, oriented per frame
  constexpr int kSegments = 64;
  for (int i = 0; i < kSegments; ++i) {
    const float a0 = 6.2831853f * float(i) / kSegments, a1 = 6.2831853f * float(i + 1) / kSegments;
    ring.push_back({{std::cos(a0), std::sin(a0), 0.0f}, {0, 0, 1}, glm::vec4(1.0f), {}});
    ring.push_back({{std::cos(a1), std::sin(a1), 0.0f}, {0, 0, 1}, glm::vec4(1.0f), {}});
  }
  r->ring_->upload(ring, Primitive::lines);
  r->set_info_screen({});
  return r;
}

void ViewRenderer::set_tools(const ToolShelfState& shelf) {
  tools_->upload(build_tools(layout_, shelf), Primitive::triangles);
}

void ViewRenderer::set_info_screen(const InfoScreenState& info) {
  const InfoScreenGeometry g = build_info_screen(layout_, info);
  info_panel_->upload(g.panel, Primitive::triangles);
  info_text_->upload(g.text, Primitive::triangles);
  info_quad_->upload(g.image_quad, Primitive::triangles);
  if (!g.image_quad.empty()) {  // only for a drawable image (environment.cpp)
    Image img;
    img.width = info.image.width;
    img.height = info.image.height;
    img.rgba = info.image.rgba;
    info_image_->replace(img);
  }
}

void ViewRenderer::set_gallery(const GalleryState& gallery) {
  const GalleryGeometry g = build_gallery(layout_, gallery.thumbnails.size());
  gallery_frames_->upload(g.frames, Primitive::triangles);
  gallery_pictures_.clear();
  gallery_textures_.clear();
  for (std::size_t i = 0; i < g.pictures.size(); ++i) {
    const InfoImage& t = gallery.thumbnails[i];
    Image img;  // an undrawable thumbnail shows as a white picture
    if (is_drawable(t)) {
      img.width = t.width;
      img.height = t.height;
      img.rgba = t.rgba;
    }
    gallery_textures_.push_back(std::make_unique<GlTexture>(img));
    gallery_pictures_.push_back(std::make_unique<GpuBatch>());
    gallery_pictures_.back()->upload(g.pictures[i], Primitive::triangles);
  }
}

void ViewRenderer::set_lighting(GlProgram& p) {
  if (&p != lit_.get()) return;
  p.set("u_shadow_on", shadow_on_ ? 1 : 0);
  if (shadow_on_) p.set("u_light_view_proj", ShadowMap::light_view_projection(light_dir_));
}

void ViewRenderer::draw_shadow_map(const FrameInput& f) {
  shadow_map_->begin();
  auto one = [&](const SurfaceBuffers& mesh, const glm::mat4& model) {
    set_common(*unlit_, f, model);
    unlit_->set("u_view_proj", ShadowMap::light_view_projection(light_dir_));
    unlit_->set("u_use_attribute_color", 0);
    unlit_->set("u_use_texture", 0);
    unlit_->set("u_color", glm::vec4(1.0f));
    mesh.draw();
  };
  if (f.mesh != nullptr && f.mesh->corners() > 0) one(*f.mesh, f.mesh_model);
  for (const ObjectDraw& o : f.objects) {
    if (o.mesh != nullptr && o.mesh->corners() > 0) one(*o.mesh, o.model);
  }
  shadow_map_->end();
}

void ViewRenderer::draw_lit(const GpuBatch& batch, const FrameInput& f, const GlTexture* detail,
                            float uv_scale) {
  GlProgram& p = f.options.use_shaders ? *lit_ : *simple_;
  set_common(p, f, glm::mat4(1.0f));
  set_lighting(p);
  p.set("u_normal_matrix", glm::mat3(1.0f));
  p.set("u_light_dir", light_dir_);
  p.set("u_eye", f.eye);
  p.set("u_emissive", glm::vec3(0.0f));
  p.set("u_alpha", 1.0f);
  p.set("u_tint", glm::vec3(1.0f));
  p.set("u_cursor_on", 0);
  p.set("u_texture_mode", detail != nullptr ? 1 : 0);
  p.set("u_uv_scale", uv_scale);
  p.set("u_detail", 0);
  if (detail != nullptr) detail->bind(0);
  batch.draw();
}

void ViewRenderer::draw_environment(const FrameInput& f) {
  // Backdrop at infinity: no depth writes, everything else draws over it.
  glDepthMask(GL_FALSE);
  sky_->use();
  sky_->set("u_view_proj", f.view_projection.view_projection());
  sky_->set("u_eye", f.eye);
  sky_box_->draw();
  glDepthMask(GL_TRUE);
  draw_lit(*ground_, f, detail_.get(), 1.0f);
  draw_lit(*floor_, f, floor_tex_.get(), 1.0f);
  draw_lit(*shelves_, f, detail_.get(), 1.0f);
  draw_lit(*tools_, f, nullptr, 1.0f);
  draw_lit(*gallery_frames_, f, detail_.get(), 1.0f);
  // Info screen: translucent board, image and text.
  set_common(*unlit_, f, glm::mat4(1.0f));
  unlit_->set("u_use_attribute_color", 1);
  unlit_->set("u_color", glm::vec4(1.0f));
  unlit_->set("u_use_texture", 0);
  unlit_->set("u_point_size", 1.0f);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  info_panel_->draw();
  unlit_->set("u_use_texture", 1);
  unlit_->set("u_image", 0);
  info_image_->bind(0);
  info_quad_->draw();
  for (std::size_t i = 0; i < gallery_pictures_.size(); ++i) {
    gallery_textures_[i]->bind(0);
    gallery_pictures_[i]->draw();
  }
  unlit_->set("u_use_texture", 0);
  info_text_->draw();
  glDisable(GL_BLEND);
}

void ViewRenderer::draw_shadow(const FrameInput& f) {
  // Each floor pixel darkens once however many mesh layers project onto it.
  glEnable(GL_STENCIL_TEST);
  glStencilFunc(GL_EQUAL, 0, 0xFF);
  glStencilOp(GL_KEEP, GL_KEEP, GL_INCR);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
  set_common(*unlit_, f, shadow_matrix(light_dir_, 0.002f) * f.mesh_model);
  unlit_->set("u_use_attribute_color", 0);
  unlit_->set("u_use_texture", 0);
  unlit_->set("u_color", glm::vec4(0.0f, 0.0f, 0.0f, 0.4f));
  f.mesh->draw();
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glDisable(GL_STENCIL_TEST);
}

void ViewRenderer::draw_mesh(const FrameInput& f) {
  const CursorState& cursor = f.view.cursor;
  GlProgram& p = f.options.use_shaders ? *lit_ : *simple_;
  set_common(p, f, f.mesh_model);
  set_lighting(p);
  p.set("u_normal_matrix", normal_matrix(f.mesh_model));
  p.set("u_light_dir", light_dir_);
  p.set("u_eye", f.eye);
  p.set("u_emissive", glm::vec3(0.0f));
  p.set("u_alpha", 1.0f);
  p.set("u_tint", glm::vec3(1.0f));
  p.set("u_texture_mode", f.options.multi_texture ? 2 : 1);
  p.set("u_uv_scale", 1.0f);
  p.set("u_cursor_on", cursor.visible ? 1 : 0);
  p.set("u_cursor_pos", cursor.position);
  p.set("u_cursor_radius", cursor.radius_m);
  p.set("u_cursor_alpha", cursor.dragging ? 0.25f : 0.6f);
  p.set("u_detail", 0);
  p.set("u_material0", 1);
  p.set("u_material1", 2);
  p.set("u_material2", 3);
  p.set("u_material3", 4);
  detail_->bind(0);
  sand_->bind(1);
  grass_->bind(2);
  rock_->bind(3);
  snow_->bind(4);
  f.mesh->draw();
  if (f.options.debug_mesh) {
    set_common(*unlit_, f, f.mesh_model);
    unlit_->set("u_use_attribute_color", 0);
    unlit_->set("u_use_texture", 0);
    unlit_->set("u_point_size", 4.0f);
    glEnable(GL_POLYGON_OFFSET_LINE);
    glEnable(GL_POLYGON_OFFSET_POINT);
    glEnable(GL_PROGRAM_POINT_SIZE);
    glPolygonOffset(-1.0f, -1.0f);
    glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    unlit_->set("u_color", glm::vec4(0.05f, 0.05f, 0.05f, 1.0f));
    f.mesh->draw();
    glPolygonMode(GL_FRONT_AND_BACK, GL_POINT);
    unlit_->set("u_color", glm::vec4(0.9f, 0.1f, 0.1f, 1.0f));
    f.mesh->draw();
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    glDisable(GL_PROGRAM_POINT_SIZE);
    glDisable(GL_POLYGON_OFFSET_LINE);
    glDisable(GL_POLYGON_OFFSET_POINT);
  }
}

void ViewRenderer::draw_cursor_ring(const FrameInput& f) {
  // Without shaders the disk cannot be painted on the surface: a white circle of the
  // cursor radius facing the eye shows the selection instead.
  const CursorState& c = f.view.cursor;
  glm::vec3 z = f.eye - c.position;
  if (glm::length(z) < 1e-4f) return;
  z = glm::normalize(z);
  const glm::vec3 helper = std::fabs(z.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  const glm::vec3 x = glm::normalize(glm::cross(helper, z));
  const glm::vec3 y = glm::cross(z, x);
  glm::mat4 m(1.0f);
  m[0] = glm::vec4(x * c.radius_m, 0);
  m[1] = glm::vec4(y * c.radius_m, 0);
  m[2] = glm::vec4(z, 0);
  m[3] = glm::vec4(c.position, 1);
  set_common(*unlit_, f, m);
  unlit_->set("u_use_attribute_color", 0);
  unlit_->set("u_use_texture", 0);
  unlit_->set("u_color", glm::vec4(1.0f));
  glDisable(GL_DEPTH_TEST);  // a ring cutting through the surface would be half hidden
  ring_->draw();
  glEnable(GL_DEPTH_TEST);
}

void ViewRenderer::draw(const FrameInput& f) {
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);
  glClearColor(0.08f, 0.08f, 0.1f, 1.0f);
  glClearStencil(0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  const bool has_mesh = f.mesh != nullptr && f.mesh->corners() > 0;
  bool any_mesh = has_mesh;
  for (const ObjectDraw& o : f.objects) any_mesh = any_mesh || (o.mesh && o.mesh->corners() > 0);
  shadow_on_ =
      any_mesh && f.options.draw_shadows && f.options.shadow_mapping && f.options.use_shaders;
  if (shadow_on_) draw_shadow_map(f);
  shadow_map_->bind_texture(5);
  if (f.options.draw_environment) draw_environment(f);
  if (has_mesh) {
    if (f.options.draw_shadows && !shadow_on_) draw_shadow(f);
    draw_mesh(f);
  }
  for (const ObjectDraw& o : f.objects) {  // scene mode: the other objects, no cursor
    if (o.mesh == nullptr || o.mesh->corners() == 0) continue;
    FrameInput g;
    g.view_projection = f.view_projection;
    g.eye = f.eye;
    g.view = f.view;
    g.view.cursor.visible = false;
    g.options = f.options;
    g.options.multi_texture = o.multi_texture;
    g.mesh = o.mesh;
    g.mesh_model = o.model;
    if (f.options.draw_shadows && !shadow_on_) draw_shadow(g);
    draw_mesh(g);
  }
  if (f.view.cursor.visible && !f.options.use_shaders) draw_cursor_ring(f);
  for (const Overlay& o : f.overlays) {
    if (o.batch == nullptr) continue;
    if (o.lit) {
      GlProgram& p = f.options.use_shaders ? *lit_ : *simple_;
      set_common(p, f, o.model);
      p.set("u_normal_matrix", normal_matrix(o.model));
      p.set("u_light_dir", light_dir_);
      p.set("u_eye", f.eye);
      p.set("u_emissive", glm::vec3(0.0f));
      p.set("u_alpha", o.color.a);
      p.set("u_tint", glm::vec3(o.color));
      set_lighting(p);
      p.set("u_texture_mode", 0);
      p.set("u_cursor_on", 0);
    } else {
      set_common(*unlit_, f, o.model);
      unlit_->set("u_use_attribute_color", 1);
      unlit_->set("u_use_texture", 0);
      unlit_->set("u_color", o.color);
      unlit_->set("u_point_size", 6.0f);
    }
    o.batch->draw();
  }
}

}  // namespace imc::render
