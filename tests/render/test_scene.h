// Test scenes for the render tests: procedural surfaces written straight into
// SurfaceArrays (corner layout, 3 per face), the default room, and the view state the
// golden images are rendered with. Test-only helpers; deterministic.
#pragma once

#include <cmath>
#include <iterator>
#include <string>
#include <vector>

#include "config/config.h"
#include "render/off_axis.h"
#include "render/surface_buffers.h"
#include "render/textures.h"
#include "render/view_state.h"
#include "room/tool_shelf.h"

namespace imc::render::test {

inline std::vector<config::Screen> default_screens(int width_px, int height_px) {
  return {
      {"front",
       {-1.65, 0.0, -1.65},
       {1.65, 0.0, -1.65},
       {-1.65, 2.475, -1.65},
       width_px,
       height_px},
      {"left", {-1.65, 0.0, 1.65}, {-1.65, 0.0, -1.65}, {-1.65, 2.475, 1.65}, width_px, height_px},
      {"right", {1.65, 0.0, -1.65}, {1.65, 0.0, 1.65}, {1.65, 2.475, -1.65}, width_px, height_px},
      {"floor", {-1.65, 0.0, 0.825}, {1.65, 0.0, 0.825}, {-1.65, 0.0, -1.65}, width_px, height_px}};
}

inline ScreenGeometry screen(const config::Screen& s) {
  return screen_from_config(s).value();
}

// A height field z -> y over [x0,x1] x [z0,z1] with n x n quads, smooth normals,
// colours from `color(x, z)`.
template <class Height, class Color>
SurfaceArrays grid(float x0, float x1, float z0, float z1, int n, Height height, Color color) {
  SurfaceArrays a;
  auto pos = [&](int i, int j) {
    const float x = x0 + (x1 - x0) * float(i) / float(n), z = z0 + (z1 - z0) * float(j) / float(n);
    return glm::vec3(x, height(x, z), z);
  };
  auto normal = [&](int i, int j) {
    const glm::vec3 dx = pos(i + 1, j) - pos(i - 1, j), dz = pos(i, j + 1) - pos(i, j - 1);
    return glm::normalize(glm::cross(dz, dx));
  };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int corners[6][2] = {{i, j}, {i, j + 1},     {i + 1, j + 1},
                                 {i, j}, {i + 1, j + 1}, {i + 1, j}};
      for (const auto& c : corners) {
        const glm::vec3 p = pos(c[0], c[1]);
        a.positions.push_back(p);
        a.normals.push_back(normal(c[0], c[1]));
        a.colors.push_back(color(p.x, p.z));
        a.uvs.push_back(glm::vec2(p.x, p.z) * 2.0f);
      }
    }
  }
  return a;
}

// A bumpy hill in the middle of the room, coloured from green to sand.
inline float hill_height(float x, float z) {
  const float r2 = x * x + z * z;
  return 0.55f + 0.45f * std::exp(-r2 * 3.0f) + 0.04f * std::sin(x * 9.0f) * std::cos(z * 7.0f);
}
inline glm::vec4 hill_color(float x, float z) {
  const float t = 0.5f + 0.5f * std::sin(x * 2.0f + z);
  return glm::vec4(0.35f + 0.5f * t, 0.6f, 0.3f + 0.2f * (1.0f - t), 1.0f);
}
inline SurfaceArrays hill(int n = 48) {
  return grid(-0.9f, 0.9f, -0.9f, 0.9f, n, hill_height, hill_color);
}

inline ViewState golden_view() {
  ViewState v;
  v.head.position = {0.25f, 1.65f, 0.6f};
  v.cursor.visible = true;
  v.cursor.position = {0.0f, 1.0f, 0.0f};
  v.cursor.radius_m = 0.25f;
  return v;
}

inline ToolShelfState golden_tools() {
  // The first 21 tools of the room's one shelf table (room/tool_shelf.h: editing tools
  // left, modellers right; palette, reset, pyramid and two saved meshes on the upper
  // tier) where the table puts them, drawn as these models; the landscape palette in
  // its materials' colours as view/ shows them, the red one in the table's colour.
  struct Look {
    const char* name;
    ToolModel model;
    bool selected;
    glm::vec4 color;
  };
  const Look looks[] = {
      {"bigger", ToolModel::plus, false, {}},
      {"sculpt", ToolModel::sphere, true, {}},
      {"paint", ToolModel::brush, false, {}},
      {"save", ToolModel::disk, false, {}},
      {"smaller", ToolModel::minus, false, {}},
      {"drag", ToolModel::drag, false, {}},
      {"pipes", ToolModel::pipe, false, {}},
      {"landscape", ToolModel::landscape, false, {}},
      {"cube", ToolModel::cube, false, {}},
      {"sphere", ToolModel::sphere, false, {}},
      {"cylinder", ToolModel::cylinder, false, {}},
      {"cone", ToolModel::cone, false, {}},
      {"pyramid", ToolModel::pyramid, false, {}},
      {"reset", ToolModel::reset, false, {}},
      {"sand", ToolModel::palette, false, glm::vec4(material_colour(Material::sand), 1.0f)},
      {"grass", ToolModel::palette, false, glm::vec4(material_colour(Material::grass), 1.0f)},
      {"rock", ToolModel::palette, false, glm::vec4(material_colour(Material::rock), 1.0f)},
      {"snow", ToolModel::palette, false, glm::vec4(material_colour(Material::snow), 1.0f)},
      {"red", ToolModel::palette, false, {}},  // the table's own colour
      {"load 1", ToolModel::saved_mesh, false, {}},
      {"load 2", ToolModel::saved_mesh, false, {}}};
  const auto table = room::tool_shelf();
  ToolShelfState s;
  for (std::size_t i = 0; i < std::size(looks); ++i) {
    const room::ShelfTool& t = table[i];
    glm::vec4 color = looks[i].color;
    if (looks[i].model == ToolModel::palette && color.a == 0.0f)
      color = {t.color[0], t.color[1], t.color[2], 1.0f};
    s.tools.push_back(
        {looks[i].name, looks[i].model, t.side, t.slot, t.tier, looks[i].selected, color});
  }
  return s;
}

// Three "saved mesh" thumbnails: the procedural sand, grass and rock textures.
inline GalleryState golden_gallery() {
  GalleryState g;
  for (Material m : {Material::sand, Material::grass, Material::rock}) {
    const Image img = make_texture(m, 64);
    g.thumbnails.push_back({img.width, img.height, img.rgba});
  }
  return g;
}

inline InfoScreenState golden_info() {
  InfoScreenState s;
  s.layout = InfoLayout::text_only;
  s.lines = {{"Sculpt mode", {1.0f, 0.9f, 0.3f}},
             {"Pull the trigger to drag", {1, 1, 1}},
             {"Radius 25 cm", {0.6f, 0.9f, 1.0f}}};
  return s;
}

}  // namespace imc::render::test
