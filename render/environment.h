// The virtual surroundings of thesis §2.3.1 as CPU geometry in room coordinates: the
// walkable floor that coincides with the real one, the outdoor ground, the two tool
// shelves with their models (selected: enlarged and highlighted), and the info screen
// on the front wall (§2.3.2: text, text with an image left/right, image only; at most
// three lines). Pure functions of plain values. Not on the replicated path.
#pragma once

#include <cstddef>
#include <string>

#include <glm/glm.hpp>

#include "render/geometry.h"
#include "render/view_state.h"
#include "room/tool_shelf.h"

namespace imc::render {

struct EnvironmentLayout {
  float room_half_m = 1.65f;  // the walkable floor is [-h, h]^2
  // The shelves as the room's table has them (room/tool_shelf.h), where the master picks.
  float shelf_x_m = static_cast<float>(room::kShelfX);                 // shelf centre line, |x|
  float shelf_top_m = static_cast<float>(room::kBoardTopM[0]);         // tier 0 board
  float upper_shelf_top_m = static_cast<float>(room::kBoardTopM[1]);   // tier 1 board
  float bottom_shelf_top_m = static_cast<float>(room::kBoardTopM[2]);  // tier 2 board
  int slots_per_shelf = room::kSlotsPerShelf;
  float shelf_front_z_m = static_cast<float>(room::kSlot0Z);  // slot 0
  float slot_spacing_m = static_cast<float>(room::kSlotSpacingM);
  float tool_size_m = static_cast<float>(room::kToolSizeM);
  float selected_scale = 1.35f;
  float highlighted_scale = 1.15f;  // pointed at, not (yet) selected
  // Info screen rectangle on the front wall (just in front of it).
  float info_z_m = -1.62f;
  float info_left_m = -1.3f, info_right_m = 1.3f;
  float info_bottom_m = 1.55f, info_top_m = 2.35f;
  // Gallery row on the front wall, below the info screen.
  float gallery_bottom_m = 1.12f;
  float gallery_size_m = 0.32f;
  float gallery_gap_m = 0.12f;
};

// The gallery's frames and, per thumbnail, a picture quad (uv 0..1, top row first).
inline constexpr std::size_t kGallerySlots = 5;
struct GalleryGeometry {
  Triangles frames;
  std::vector<Triangles> pictures;
};
GalleryGeometry build_gallery(const EnvironmentLayout& layout, std::size_t thumbnails);

Triangles build_floor(const EnvironmentLayout& layout);   // uv in tiles
Triangles build_ground(const EnvironmentLayout& layout);  // outdoor grass around the room
Triangles build_shelves(const EnvironmentLayout& layout);

// Where a tool model stands (its centre).
glm::vec3 tool_position(const EnvironmentLayout& layout, const ShelfTool& tool);
Triangles build_tools(const EnvironmentLayout& layout, const ToolShelfState& shelf);

struct InfoScreenGeometry {
  Triangles panel;       // the dark board
  Triangles text;        // glyph quads, colour per line, alpha = opacity
  Triangles image_quad;  // uv 0..1 over the image; empty when the layout has none
  int lines_drawn = 0;
  int chars_cut = 0;  // characters dropped because a line was too long
};
InfoScreenGeometry build_info_screen(const EnvironmentLayout& layout, const InfoScreenState& info);

// The info screen's lines word-wrapped to `max_width_m` at `line_height_m` glyph height:
// each message line breaks at its last blank that fits (a word longer than the width
// breaks inside), continuing on the next line in the same colour, at most `max_lines`
// lines in all; the printable characters left over are added to *cut. Linear time.
// The width of `text` (printable ASCII) drawn by add_text at `line_height_m`.
float text_width(const std::string& text, float line_height_m);
std::vector<InfoLine> wrap_info_lines(const std::vector<InfoLine>& lines, float line_height_m,
                                      float max_width_m, std::size_t max_lines, int* cut);

// Text lines in a plane: `origin` is the top-left corner, `right`/`down` unit axes,
// `line_height_m` the advance between lines. Characters past `max_width_m` are dropped
// (counted in *cut when given). Uses stb_easy_font glyphs (printable ASCII).
void add_text(Triangles& out, const std::string& text, glm::vec3 origin, glm::vec3 right,
              glm::vec3 down, float line_height_m, float max_width_m, glm::vec4 color,
              int* cut = nullptr);

}  // namespace imc::render
