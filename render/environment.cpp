#include "render/environment.h"

#include <algorithm>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#include <stb_easy_font.h>
#pragma GCC diagnostic pop

namespace imc::render {

namespace {
constexpr float kFontCell = 12.0f;  // stb_easy_font line advance in font units

glm::mat4 at(glm::vec3 p, glm::vec3 size) {
  return glm::scale(glm::translate(glm::mat4(1.0f), p), size);
}

// Scene mode's object tools: grab (an open hand: a palm and three fingers), duplicate
// (two cubes, one behind the other), remove (a cross).
void add_object_tool_model(Triangles& out, ToolModel model, glm::vec3 c, float s, glm::vec4 color,
                           glm::vec4 metal) {
  if (model == ToolModel::grab) {
    add_box(out, at(c - glm::vec3(0, s * 0.2f, 0), glm::vec3(s * 0.7f, s * 0.35f, s * 0.25f)),
            color);
    for (int i = -1; i <= 1; ++i) {
      add_box(out,
              at(c + glm::vec3(s * 0.24f * float(i), s * 0.22f, 0),
                 glm::vec3(s * 0.14f, s * 0.5f, s * 0.14f)),
              color);
    }
  } else if (model == ToolModel::duplicate) {
    add_box(out, at(c + glm::vec3(-s * 0.18f, -s * 0.15f, 0), glm::vec3(s * 0.55f)), color);
    add_box(out, at(c + glm::vec3(s * 0.22f, s * 0.22f, -s * 0.1f), glm::vec3(s * 0.45f)), metal);
  } else {  // remove
    for (float a : {45.0f, -45.0f}) {
      add_box(out,
              glm::scale(glm::rotate(glm::translate(glm::mat4(1.0f), c), glm::radians(a),
                                     glm::vec3(1, 0, 0)),
                         glm::vec3(s * 0.2f, s, s * 0.2f)),
              color);
    }
  }
}

void add_tool_model(Triangles& out, ToolModel model, glm::vec3 c, float s, glm::vec4 color) {
  const glm::vec4 metal(0.75f, 0.75f, 0.78f, 1.0f);
  switch (model) {
    case ToolModel::sphere:
      add_sphere(out, at(c, glm::vec3(s)), color);
      break;
    case ToolModel::cube:
      add_box(out, at(c, glm::vec3(s * 0.85f)), color);
      break;
    case ToolModel::cylinder:
      add_cylinder(out, at(c, glm::vec3(s * 0.8f, s, s * 0.8f)), color);
      break;
    case ToolModel::brush:
      add_cylinder(out,
                   at(c - glm::vec3(0, s * 0.15f, 0), glm::vec3(s * 0.18f, s * 0.8f, s * 0.18f)),
                   metal);
      add_box(out, at(c + glm::vec3(0, s * 0.38f, 0), glm::vec3(s * 0.35f, s * 0.3f, s * 0.12f)),
              color);
      break;
    case ToolModel::pipe:
      add_cylinder(out, at(c - glm::vec3(s * 0.25f, 0, 0), glm::vec3(s * 0.25f, s, s * 0.25f)),
                   color);
      add_cylinder(out,
                   glm::scale(glm::rotate(glm::translate(glm::mat4(1.0f),
                                                         c + glm::vec3(0.05f * s, s * 0.38f, 0)),
                                          glm::radians(90.0f), glm::vec3(0, 0, 1)),
                              glm::vec3(s * 0.25f, s * 0.6f, s * 0.25f)),
                   color);
      break;
    case ToolModel::landscape:
      add_box(out, at(c - glm::vec3(0, s * 0.35f, 0), glm::vec3(s, s * 0.3f, s)),
              glm::vec4(0.45f, 0.33f, 0.2f, 1));
      add_sphere(
          out, at(c + glm::vec3(-s * 0.2f, -s * 0.15f, 0), glm::vec3(s * 0.6f, s * 0.5f, s * 0.6f)),
          color);
      add_sphere(out,
                 at(c + glm::vec3(s * 0.25f, -s * 0.2f, s * 0.1f),
                    glm::vec3(s * 0.4f, s * 0.3f, s * 0.4f)),
                 color);
      break;
    case ToolModel::plus:
      add_box(out, at(c, glm::vec3(s, s * 0.25f, s * 0.25f)), color);
      add_box(out, at(c, glm::vec3(s * 0.25f, s, s * 0.25f)), color);
      break;
    case ToolModel::minus:
      add_box(out, at(c, glm::vec3(s, s * 0.25f, s * 0.25f)), color);
      break;
    case ToolModel::cone:
      for (int i = 0; i < 4; ++i) {  // a stepped cone
        const float f = 1.0f - 0.22f * float(i);
        add_cylinder(out,
                     at(c + glm::vec3(0, s * (-0.4f + 0.25f * float(i)), 0),
                        glm::vec3(s * 0.9f * f, s * 0.25f, s * 0.9f * f)),
                     color);
      }
      break;
    case ToolModel::pyramid:
      for (int i = 0; i < 4; ++i) {  // a stepped pyramid
        const float f = 1.0f - 0.22f * float(i);
        add_box(out,
                at(c + glm::vec3(0, s * (-0.4f + 0.25f * float(i)), 0),
                   glm::vec3(s * 0.9f * f, s * 0.25f, s * 0.9f * f)),
                color);
      }
      break;
    case ToolModel::palette:
      add_sphere(out, at(c, glm::vec3(s * 0.7f)), color);
      break;
    case ToolModel::saved_mesh:
      add_box(out, at(c - glm::vec3(0, s * 0.3f, 0), glm::vec3(s, s * 0.2f, s * 0.6f)), metal);
      add_sphere(out, at(c + glm::vec3(0, s * 0.05f, 0), glm::vec3(s * 0.55f)), color);
      break;
    case ToolModel::reset:
      add_cylinder(out,
                   glm::scale(glm::rotate(glm::translate(glm::mat4(1.0f), c), glm::radians(90.0f),
                                          glm::vec3(1, 0, 0)),
                              glm::vec3(s * 0.9f, s * 0.2f, s * 0.9f)),
                   color);
      break;
    case ToolModel::undo:
    case ToolModel::redo: {
      // An arrow along the shelf (z) with a hook up at its tail: seen from the room's
      // centre on the left shelf, undo points left (+z), redo right (-z).
      const float dir = model == ToolModel::undo ? 1.0f : -1.0f;
      add_box(out, at(c + glm::vec3(0, -s * 0.2f, 0), glm::vec3(s * 0.18f, s * 0.18f, s * 0.8f)),
              color);
      add_box(out,
              at(c + glm::vec3(0, s * 0.05f, -dir * s * 0.31f),
                 glm::vec3(s * 0.18f, s * 0.5f, s * 0.18f)),
              color);
      add_box(
          out,
          at(c + glm::vec3(0, -s * 0.2f, dir * s * 0.42f), glm::vec3(s * 0.3f, s * 0.5f, s * 0.2f)),
          color);
      break;
    }
    case ToolModel::drag:
      add_box(out, at(c, glm::vec3(s * 0.2f, s, s * 0.2f)), color);
      add_box(out, at(c + glm::vec3(0, s * 0.4f, 0), glm::vec3(s * 0.6f, s * 0.2f, s * 0.2f)),
              color);
      break;
    case ToolModel::grab:
    case ToolModel::duplicate:
    case ToolModel::remove:
      add_object_tool_model(out, model, c, s, color, metal);
      break;
    case ToolModel::disk:
      add_box(out, at(c, glm::vec3(s, s, s * 0.15f)), color);
      add_box(out,
              at(c + glm::vec3(0, s * 0.25f, s * 0.06f), glm::vec3(s * 0.6f, s * 0.35f, s * 0.06f)),
              metal);
      break;
  }
}

glm::vec4 tool_color(ToolModel model) {
  switch (model) {
    case ToolModel::sphere:
      return {0.85f, 0.25f, 0.2f, 1};
    case ToolModel::cube:
      return {0.25f, 0.45f, 0.85f, 1};
    case ToolModel::cylinder:
      return {0.9f, 0.6f, 0.15f, 1};
    case ToolModel::brush:
      return {0.8f, 0.2f, 0.7f, 1};
    case ToolModel::pipe:
      return {0.55f, 0.55f, 0.6f, 1};
    case ToolModel::landscape:
      return {0.3f, 0.65f, 0.25f, 1};
    case ToolModel::plus:
      return {0.2f, 0.75f, 0.3f, 1};
    case ToolModel::minus:
      return {0.8f, 0.3f, 0.25f, 1};
    case ToolModel::disk:
      return {0.2f, 0.25f, 0.35f, 1};
    case ToolModel::cone:
      return {0.85f, 0.75f, 0.2f, 1};
    case ToolModel::pyramid:
      return {0.75f, 0.55f, 0.3f, 1};
    case ToolModel::palette:
      return {0.9f, 0.9f, 0.9f, 1};
    case ToolModel::saved_mesh:
      return {0.6f, 0.7f, 0.85f, 1};
    case ToolModel::reset:
      return {0.9f, 0.35f, 0.2f, 1};
    case ToolModel::drag:
      return {0.3f, 0.7f, 0.8f, 1};
    case ToolModel::undo:
      return {0.95f, 0.8f, 0.25f, 1};
    case ToolModel::redo:
      return {0.35f, 0.8f, 0.95f, 1};
    case ToolModel::grab:
      return {0.95f, 0.75f, 0.55f, 1};
    case ToolModel::duplicate:
      return {0.4f, 0.6f, 0.95f, 1};
    case ToolModel::remove:
      return {0.9f, 0.2f, 0.2f, 1};
  }
  return glm::vec4(1.0f);
}
}  // namespace

Triangles build_floor(const EnvironmentLayout& l) {
  Triangles out;
  const float h = l.room_half_m;
  // Counter-clockwise seen from above: +z then +x edges.
  add_quad(out, {-h, 0.0f, h}, {2 * h, 0, 0}, {0, 0, -2 * h}, glm::vec4(1.0f),
           glm::vec2(2 * h / 1.1f));
  return out;
}

Triangles build_ground(const EnvironmentLayout& l) {
  Triangles out;
  const float far = 80.0f, h = l.room_half_m;
  const glm::vec4 grass(0.36f, 0.52f, 0.27f, 1.0f);
  const float y = -0.004f;  // below the walkable floor
  // Four strips around the room so the two never overlap.
  add_quad(out, {-far, y, far}, {2 * far, 0, 0}, {0, 0, -(far - h)}, grass, glm::vec2(40.0f));
  add_quad(out, {-far, y, -h}, {2 * far, 0, 0}, {0, 0, -(far - h)}, grass, glm::vec2(40.0f));
  add_quad(out, {-far, y, h}, {far - h, 0, 0}, {0, 0, -2 * h}, grass, glm::vec2(20.0f, 2.0f));
  add_quad(out, {h, y, h}, {far - h, 0, 0}, {0, 0, -2 * h}, grass, glm::vec2(20.0f, 2.0f));
  return out;
}

Triangles build_shelves(const EnvironmentLayout& l) {
  Triangles out;
  const glm::vec4 wood(0.55f, 0.38f, 0.22f, 1.0f);
  const float z0 = l.shelf_front_z_m - 0.25f;
  const float z1 = l.shelf_front_z_m + float(l.slots_per_shelf - 1) * l.slot_spacing_m + 0.25f;
  for (float side : {-1.0f, 1.0f}) {
    const float x = side * l.shelf_x_m;
    const float depth = 0.34f, board = 0.04f;
    for (float top : {l.bottom_shelf_top_m, l.shelf_top_m, l.upper_shelf_top_m}) {
      add_box(out, at({x, top - board * 0.5f, 0.5f * (z0 + z1)}, {depth, board, z1 - z0}), wood);
    }
    for (float z : {z0 + 0.03f, z1 - 0.03f}) {
      add_box(out, at({x, 0.5f * l.upper_shelf_top_m, z}, {depth, l.upper_shelf_top_m, 0.05f}),
              wood * 0.8f);
    }
  }
  return out;
}

// The board a tier's tools stand on (0 main, 1 upper, 2 bottom).
static float board_top(const EnvironmentLayout& l, int tier) {
  return tier == 1 ? l.upper_shelf_top_m : tier == 2 ? l.bottom_shelf_top_m : l.shelf_top_m;
}

glm::vec3 tool_position(const EnvironmentLayout& l, const ShelfTool& t) {
  const float side = t.side == ShelfSide::left ? -1.0f : 1.0f;
  const float top = board_top(l, t.tier);
  return {side * l.shelf_x_m, top + l.tool_size_m * 0.75f,
          l.shelf_front_z_m + static_cast<float>(t.slot) * l.slot_spacing_m};
}

Triangles build_tools(const EnvironmentLayout& l, const ToolShelfState& shelf) {
  Triangles out;
  for (const ShelfTool& t : shelf.tools) {
    const glm::vec3 c = tool_position(l, t);
    float s = l.tool_size_m;
    glm::vec4 color = t.color.a > 0.0f ? glm::vec4(glm::vec3(t.color), 1.0f) : tool_color(t.model);
    if (t.selected) {
      s *= l.selected_scale;
      color = glm::vec4(glm::mix(glm::vec3(color), glm::vec3(1.0f, 0.95f, 0.6f), 0.45f), 1.0f);
      // A glowing plate under the selected tool.
      const float top = board_top(l, t.tier);
      add_cylinder(out, at({c.x, top + 0.004f, c.z}, {0.3f, 0.008f, 0.3f}),
                   {1.0f, 0.9f, 0.3f, 1.0f});
    } else if (t.highlighted) {
      s *= l.highlighted_scale;
      color = glm::vec4(glm::mix(glm::vec3(color), glm::vec3(1.0f), 0.35f), 1.0f);
    }
    add_tool_model(out, t.model, c, s, color);
  }
  return out;
}

void add_text(Triangles& out, const std::string& text, glm::vec3 origin, glm::vec3 right,
              glm::vec3 down, float line_height_m, float max_width_m, glm::vec4 color, int* cut) {
  const float scale = line_height_m / kFontCell;
  // Widths only grow as characters are added, so the first one that does not fit ends
  // the line; the rest are counted, not measured (a long text costs linear time).
  std::string shown;
  std::size_t i = 0;
  for (; i < text.size(); ++i) {
    const char ch = text[i];
    if (ch < 32 || ch > 126) continue;
    shown.push_back(ch);
    if (static_cast<float>(stb_easy_font_width(shown.data())) * scale > max_width_m) {
      shown.pop_back();
      break;
    }
  }
  for (; i < text.size(); ++i) {
    if (cut != nullptr && text[i] >= 32 && text[i] <= 126) *cut += 1;
  }
  if (shown.empty()) return;
  // 4 vertices of 16 bytes per quad; about 30 quads per glyph at most.
  std::vector<char> buffer(shown.size() * 30 * 64 + 64);
  const int quads = stb_easy_font_print(0.0f, 0.0f, shown.data(), nullptr, buffer.data(),
                                        static_cast<int>(buffer.size()));
  const glm::vec3 normal = glm::normalize(glm::cross(right, -down));
  for (int q = 0; q < quads; ++q) {
    Vertex v[4];
    for (int k = 0; k < 4; ++k) {
      const float* f = reinterpret_cast<const float*>(buffer.data() + (q * 4 + k) * 16);
      v[k] = {origin + right * (f[0] * scale) + down * (f[1] * scale), normal, color, {0, 0}};
    }
    out.insert(out.end(), {v[0], v[1], v[2], v[0], v[2], v[3]});
  }
}

GalleryGeometry build_gallery(const EnvironmentLayout& l, std::size_t thumbnails) {
  GalleryGeometry g;
  const std::size_t n = std::min(thumbnails, kGallerySlots);
  const float step = l.gallery_size_m + l.gallery_gap_m;
  const float x0 = -0.5f * (float(kGallerySlots) * step - l.gallery_gap_m);
  const float z = l.info_z_m;
  const float border = 0.025f;
  for (std::size_t i = 0; i < n; ++i) {
    const float x = x0 + float(i) * step;
    add_box(g.frames,
            glm::scale(glm::translate(glm::mat4(1.0f),
                                      {x + 0.5f * l.gallery_size_m,
                                       l.gallery_bottom_m + 0.5f * l.gallery_size_m, z - 0.01f}),
                       {l.gallery_size_m + 2 * border, l.gallery_size_m + 2 * border, 0.02f}),
            {0.35f, 0.25f, 0.15f, 1.0f});
    Triangles pic;
    add_quad(pic, {x, l.gallery_bottom_m, z + 0.002f}, {l.gallery_size_m, 0, 0},
             {0, l.gallery_size_m, 0}, glm::vec4(1.0f));
    for (Vertex& v : pic) v.uv.y = 1.0f - v.uv.y;
    g.pictures.push_back(std::move(pic));
  }
  return g;
}

float text_width(const std::string& text, float line_height_m) {
  std::string printable;
  for (char ch : text)
    if (ch >= 32 && ch <= 126) printable.push_back(ch);
  return static_cast<float>(stb_easy_font_width(printable.data())) * line_height_m / kFontCell;
}

std::vector<InfoLine> wrap_info_lines(const std::vector<InfoLine>& lines, float line_height_m,
                                      float max_width_m, std::size_t max_lines, int* cut) {
  // stb_easy_font's width is the sum of its glyphs' advances (no spacing set), so one
  // measure per printable character gives every width in linear time.
  float advance[95];
  for (int c = 32; c <= 126; ++c) {
    char one[2] = {static_cast<char>(c), 0};
    advance[c - 32] = static_cast<float>(stb_easy_font_width(one)) * line_height_m / kFontCell;
  }
  std::vector<InfoLine> out;
  auto count_cut = [&](const std::string& text, std::size_t from) {
    if (cut == nullptr) return;
    for (std::size_t i = from; i < text.size(); ++i) *cut += text[i] >= 32 && text[i] <= 126;
  };
  for (const InfoLine& line : lines) {
    std::string printable;
    for (char ch : line.text)
      if (ch >= 32 && ch <= 126) printable.push_back(ch);
    std::size_t i = 0;
    while (i < printable.size()) {
      while (i < printable.size() && printable[i] == ' ') ++i;  // no leading blanks
      if (i >= printable.size()) break;
      if (out.size() == max_lines) {
        count_cut(printable, i);
        break;
      }
      // Greedy: the longest run that fits; break after the last blank in it, or inside a
      // word longer than the whole width.
      float w = 0.0f;
      std::size_t end = i, last_blank = std::string::npos;
      while (end < printable.size() && w + advance[printable[end] - 32] <= max_width_m) {
        if (printable[end] == ' ') last_blank = end;
        w += advance[printable[end] - 32];
        ++end;
      }
      if (end == i && end < printable.size()) ++end;  // not even one glyph fits: cut it
      if (end < printable.size() && last_blank != std::string::npos && last_blank > i)
        end = last_blank;
      std::string piece = printable.substr(i, end - i);
      while (!piece.empty() && piece.back() == ' ') piece.pop_back();
      if (!piece.empty()) out.push_back({std::move(piece), line.color});
      i = end;
    }
  }
  if (out.size() > max_lines) out.resize(max_lines);
  return out;
}

InfoScreenGeometry build_info_screen(const EnvironmentLayout& l, const InfoScreenState& info) {
  InfoScreenGeometry g;
  const float opacity = std::clamp(info.opacity, 0.0f, 1.0f);
  const glm::vec3 right(1, 0, 0), down(0, -1, 0);
  const float w = l.info_right_m - l.info_left_m, h = l.info_top_m - l.info_bottom_m;
  add_quad(g.panel, {l.info_left_m, l.info_bottom_m, l.info_z_m}, {w, 0, 0}, {0, h, 0},
           {0.06f, 0.07f, 0.1f, 0.85f});
  const float margin = 0.06f;
  const float image_side = h - 2 * margin;
  float text_left = l.info_left_m + margin, text_right = l.info_right_m - margin;
  const bool has_image = info.layout != InfoLayout::text_only && is_drawable(info.image);
  if (has_image) {
    float x0 = info.layout == InfoLayout::image_left ? l.info_left_m + margin
               : info.layout == InfoLayout::image_right
                   ? l.info_right_m - margin - image_side
                   : 0.5f * (l.info_left_m + l.info_right_m) - 0.5f * image_side;
    // Flip v: the image's top row is first, uv (0,0) is the quad's lower left.
    Triangles quad;
    add_quad(quad, {x0, l.info_bottom_m + margin, l.info_z_m + 0.002f}, {image_side, 0, 0},
             {0, image_side, 0}, {1, 1, 1, opacity});
    for (Vertex& v : quad) v.uv.y = 1.0f - v.uv.y;
    g.image_quad = std::move(quad);
    if (info.layout == InfoLayout::image_left) text_left = x0 + image_side + margin;
    if (info.layout == InfoLayout::image_right) text_right = x0 - margin;
  }
  if (info.layout == InfoLayout::image_only) return g;
  const float line_h = (h - 2 * margin) / 3.0f;
  // Long messages wrap at blanks within the three lines; only what does not fit in
  // three is cut (and counted).
  const std::vector<InfoLine> wrapped =
      wrap_info_lines(info.lines, line_h * 0.8f, text_right - text_left, 3, &g.chars_cut);
  const int lines = static_cast<int>(wrapped.size());
  // Centre the block of lines vertically.
  const float block = line_h * static_cast<float>(lines);
  const float top = l.info_bottom_m + 0.5f * h + 0.5f * block;
  for (int i = 0; i < lines; ++i) {
    const InfoLine& line = wrapped[static_cast<std::size_t>(i)];
    const glm::vec3 origin(text_left, top - line_h * static_cast<float>(i) - line_h * 0.2f,
                           l.info_z_m + 0.002f);
    add_text(g.text, line.text, origin, right, down, line_h * 0.8f, text_right - text_left,
             glm::vec4(line.color, opacity), &g.chars_cut);
    ++g.lines_drawn;
  }
  return g;
}

}  // namespace imc::render
