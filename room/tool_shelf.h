// The room's tool shelves and the one table of the tool models on them (thesis §2.3.3,
// Figure 2.11): editing tools on the left shelf (x = -1.35 m), modelling tools on the
// right (x = +1.35 m), six slots 0.45 m apart from z = -1.05 m on two tiers; palette,
// reset, pyramid and the five saved meshes on the upper tier; undo and redo on the
// bottom board (tier 2), below sculpt and paint mode, and the previous / next colour
// of the 16-colour palette beside them; the object tools of scene mode on the right
// shelf's bottom board. The master picks a tool
// by the distance of the joystick to its position (master/tool_selection.h), render
// draws each model at its slot and tier on the boards (render/environment.h), the live
// views mark the selected one (view/live_view.h). Constant data and pure functions;
// not replicated (tool ids travel in commands).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace imc::room {

using Vec3d = std::array<double, 3>;  // metres, room frame (DESIGN.md §6)
using Rgba = std::array<float, 4>;    // linear colour, each 0..1 (protocol::Rgba's layout)

// The furniture, metres. Each shelf has three boards (tiers 0 main, 1 upper, 2 bottom);
// a tool model's centre stands 0.75 tool sizes above its board: 0.95 + 0.12 = 1.07,
// 1.33 + 0.12 = 1.45, 0.35 + 0.12 = 0.47.
inline constexpr double kShelfX = 1.35;  // shelf centre line, |x|
inline constexpr int kTiers = 3;
inline constexpr double kBoardTopM[kTiers] = {0.95, 1.33, 0.35};
inline constexpr double kToolSizeM = 0.16;
inline constexpr double kToolCentreYM[kTiers] = {1.07, 1.45, 0.47};
inline constexpr double kSlot0Z = -1.05;  // the front-most slot
inline constexpr double kSlotSpacingM = 0.45;
inline constexpr int kSlotsPerShelf = 6;

enum class ShelfSide { left, right };

enum class ToolId : std::uint32_t {
  cursor_bigger = 0,
  sculpt_mode = 1,
  paint_mode = 2,
  save = 3,
  cursor_smaller = 4,
  drag_mode = 5,
  pipes = 6,  // the "snake" modeller
  landscape = 7,
  blob_cube = 8,
  blob_sphere = 9,
  blob_cylinder = 10,
  blob_cone = 11,
  blob_pyramid = 12,
  reset = 13,
  color_0 = 14,  // palette: color_0 .. color_4 (sand, grass, rock, snow, red): real RGB
                 // (room/palette.h entries 0..4); on landscapes the nearest material
  load_0 = 19,   // the five most recent saves: load_0 .. load_4
  undo = 24,     // UNDO / REDO of the Scene's undo history
  redo = 25,
  colour_previous = 26,  // step through the 16-colour palette (room/palette.h)
  colour_next = 27,
  // Scene mode, on the right shelf's bottom board: grab (pick an object by pointing,
  // move / rotate it with the wand, scale it with the cursor buttons), duplicate and
  // delete the active object.
  grab_object = 28,
  duplicate_object = 29,
  delete_object = 30,
  // Pipe editing (pipe modeller, docs/controls.md "Pipe editing"): each arms one edit of
  // the pipe the next trigger press is at; the right shelf's bottom board and the left
  // one's free ends.
  delete_pipe = 31,
  cut_pipe = 32,
  shorten_pipe = 33,
  pipe_radius = 34,     // the whole pipe gets the drawing radius
  segment_radius = 35,  // the rings within the cursor get the drawing radius
  count = 36,
};
inline constexpr std::size_t kPaletteSize = 5;
inline constexpr std::size_t kLoadSlots = 5;

struct ShelfTool {
  ToolId id;
  std::string_view name;
  ShelfSide side;
  int slot;        // 0 = front-most .. kSlotsPerShelf - 1
  int tier;        // 0 = main board, 1 = upper board, 2 = bottom board
  Vec3d position;  // centre of the model (tool_centre of side, slot, tier)
  Rgba color{};    // palette tools: the colour they select
};

// Where a model on (side, slot, tier) stands: its centre.
constexpr Vec3d tool_centre(ShelfSide side, int slot, int tier) {
  return {side == ShelfSide::left ? -kShelfX : kShelfX, kToolCentreYM[tier],
          kSlot0Z + slot * kSlotSpacingM};
}

// All tools, in ToolId order.
[[nodiscard]] std::span<const ShelfTool> tool_shelf();
[[nodiscard]] const ShelfTool& tool(ToolId id);

}  // namespace imc::room
