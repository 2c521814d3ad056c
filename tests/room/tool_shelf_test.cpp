// The one shelf table: every tool once, in id order, on a slot of its shelf, at the
// centre its side, slot and tier give, the palette with its colours.
#include <doctest/doctest.h>

#include <set>
#include <utility>

#include "room/palette.h"
#include "room/tool_shelf.h"

namespace imc::room {
namespace {

TEST_CASE("tool shelf: every tool once, in id order, each on its own slot") {
  const auto tools = tool_shelf();
  REQUIRE(tools.size() == static_cast<std::size_t>(ToolId::count));
  std::set<std::pair<int, int>> left, right;
  for (std::size_t i = 0; i < tools.size(); ++i) {
    const ShelfTool& t = tools[i];
    CAPTURE(t.name);
    CHECK(static_cast<std::size_t>(t.id) == i);
    CHECK(&tool(t.id) == &t);
    CHECK(t.slot >= 0);
    CHECK(t.slot < kSlotsPerShelf);
    CHECK((t.tier >= 0 && t.tier < kTiers));
    CHECK((t.side == ShelfSide::left ? left : right).insert({t.slot, t.tier}).second);
  }
}

TEST_CASE("tool shelf: a model's centre stands on its board at its slot") {
  for (const ShelfTool& t : tool_shelf()) {
    CAPTURE(t.name);
    const Vec3d c = tool_centre(t.side, t.slot, t.tier);
    CHECK(t.position == c);
    CHECK(c[0] == (t.side == ShelfSide::left ? -kShelfX : kShelfX));
    CHECK(c[1] == doctest::Approx(kBoardTopM[t.tier] + 0.75 * kToolSizeM));
    CHECK(c[2] == doctest::Approx(kSlot0Z + t.slot * kSlotSpacingM));
  }
  // The heights the master has always picked at (captures depend on them bit for bit).
  CHECK(tool(ToolId::sculpt_mode).position[0] == -1.35);
  CHECK(tool(ToolId::sculpt_mode).position[1] == 1.07);
  CHECK(tool(ToolId::blob_pyramid).position[1] == 1.45);
}

TEST_CASE("tool shelf: the palette holds its colours, the colour steps a tint, the rest none") {
  const auto first = static_cast<std::uint32_t>(ToolId::color_0);
  for (const ShelfTool& t : tool_shelf()) {
    CAPTURE(t.name);
    const auto n = static_cast<std::uint32_t>(t.id);
    const bool palette = n >= first && n < first + kPaletteSize;
    const bool step = t.id == ToolId::colour_previous || t.id == ToolId::colour_next;
    CHECK((t.color != Rgba{}) == (palette || step));
    if (palette) CHECK(t.color == kPalette[n - first].rgb);  // real RGB: sand .. red
  }
  CHECK(tool(static_cast<ToolId>(first + 1)).color == Rgba{0.3f, 0.6f, 0.2f, 1.0f});  // grass
  CHECK(static_cast<std::uint32_t>(ToolId::load_0) + kLoadSlots ==
        static_cast<std::uint32_t>(ToolId::undo));
  CHECK(static_cast<std::uint32_t>(ToolId::colour_next) + 1 ==
        static_cast<std::uint32_t>(ToolId::grab_object));
  CHECK(static_cast<std::uint32_t>(ToolId::delete_object) + 1 ==
        static_cast<std::uint32_t>(ToolId::delete_pipe));
  CHECK(static_cast<std::uint32_t>(ToolId::segment_radius) + 1 ==
        static_cast<std::uint32_t>(ToolId::count));
  // Pipe editing: the right shelf's bottom board after the object tools, and the left
  // one's free ends.
  CHECK(tool(ToolId::delete_pipe).position == tool_centre(ShelfSide::right, 3, 2));
  CHECK(tool(ToolId::cut_pipe).position == tool_centre(ShelfSide::right, 4, 2));
  CHECK(tool(ToolId::shorten_pipe).position == tool_centre(ShelfSide::right, 5, 2));
  CHECK(tool(ToolId::pipe_radius).position == tool_centre(ShelfSide::left, 0, 2));
  CHECK(tool(ToolId::segment_radius).position == tool_centre(ShelfSide::left, 5, 2));
  // Scene mode's object tools on the right shelf's bottom board.
  CHECK(tool(ToolId::grab_object).position == tool_centre(ShelfSide::right, 0, 2));
  CHECK(tool(ToolId::duplicate_object).position == tool_centre(ShelfSide::right, 1, 2));
  CHECK(tool(ToolId::delete_object).position == tool_centre(ShelfSide::right, 2, 2));
  // Undo and redo on the bottom board, below sculpt and paint mode.
  CHECK(tool(ToolId::undo).position == tool_centre(ShelfSide::left, 1, 2));
  CHECK(tool(ToolId::redo).position[1] == 0.47);
  // The colour steps on the free slots of the same board (issue 14: slots 3 and 4).
  CHECK(tool(ToolId::colour_previous).position == tool_centre(ShelfSide::left, 3, 2));
  CHECK(tool(ToolId::colour_next).position == tool_centre(ShelfSide::left, 4, 2));
}

}  // namespace
}  // namespace imc::room
