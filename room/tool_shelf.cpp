// The one shelf table (see tool_shelf.h).
#include "room/tool_shelf.h"

#include "room/palette.h"

namespace imc::room {
namespace {

constexpr ShelfTool at(ToolId id, std::string_view name, ShelfSide side, int slot, int tier,
                       Rgba color = {}) {
  return {id, name, side, slot, tier, tool_centre(side, slot, tier), color};
}

constexpr ShelfSide L = ShelfSide::left;
constexpr ShelfSide R = ShelfSide::right;

// The palette tools carry real RGB (palette entries 0..4); the master turns them into a
// landscape's material weights (room/palette.h landscape_weights). The colour step tools
// carry a tint for their models only.
constexpr Rgba rgb(std::size_t i) {
  return kPalette[i].rgb;
}
constexpr Rgba kStepTint{0.95f, 0.55f, 0.75f, 1.0f};
constexpr std::array<ShelfTool, static_cast<std::size_t>(ToolId::count)> kTools = {{
    at(ToolId::cursor_bigger, "increase cursor size", L, 0, 0),
    at(ToolId::sculpt_mode, "sculpt mode", L, 1, 0),
    at(ToolId::paint_mode, "paint mode", L, 2, 0),
    at(ToolId::save, "save mesh", L, 3, 0),
    at(ToolId::cursor_smaller, "decrease cursor size", L, 4, 0),
    at(ToolId::drag_mode, "drag mode", L, 5, 0),
    at(ToolId::pipes, "snake modeller", R, 0, 0),
    at(ToolId::landscape, "landscape modeller", R, 1, 0),
    at(ToolId::blob_cube, "blob modeller cube", R, 2, 0),
    at(ToolId::blob_sphere, "blob modeller sphere", R, 3, 0),
    at(ToolId::blob_cylinder, "blob modeller cylinder", R, 4, 0),
    at(ToolId::blob_cone, "blob modeller cone", R, 5, 0),
    at(ToolId::blob_pyramid, "blob modeller pyramid", R, 5, 1),
    at(ToolId::reset, "reset", L, 5, 1),
    at(static_cast<ToolId>(14), "colour sand", L, 0, 1, rgb(0)),
    at(static_cast<ToolId>(15), "colour grass", L, 1, 1, rgb(1)),
    at(static_cast<ToolId>(16), "colour rock", L, 2, 1, rgb(2)),
    at(static_cast<ToolId>(17), "colour snow", L, 3, 1, rgb(3)),
    at(static_cast<ToolId>(18), "colour red", L, 4, 1, rgb(4)),
    at(static_cast<ToolId>(19), "load saved mesh 1", R, 0, 1),
    at(static_cast<ToolId>(20), "load saved mesh 2", R, 1, 1),
    at(static_cast<ToolId>(21), "load saved mesh 3", R, 2, 1),
    at(static_cast<ToolId>(22), "load saved mesh 4", R, 3, 1),
    at(static_cast<ToolId>(23), "load saved mesh 5", R, 4, 1),
    at(ToolId::undo, "undo", L, 1, 2),
    at(ToolId::redo, "redo", L, 2, 2),
    at(ToolId::colour_previous, "previous colour", L, 3, 2, kStepTint),
    at(ToolId::colour_next, "next colour", L, 4, 2, kStepTint),
    at(ToolId::grab_object, "grab object", R, 0, 2),
    at(ToolId::duplicate_object, "duplicate object", R, 1, 2),
    at(ToolId::delete_object, "delete object", R, 2, 2),
    at(ToolId::delete_pipe, "delete pipe", R, 3, 2),
    at(ToolId::cut_pipe, "cut pipe", R, 4, 2),
    at(ToolId::shorten_pipe, "shorten pipe", R, 5, 2),
    at(ToolId::pipe_radius, "pipe radius", L, 0, 2),
    at(ToolId::segment_radius, "segment radius", L, 5, 2),
}};

}  // namespace

std::span<const ShelfTool> tool_shelf() {
  return kTools;
}

const ShelfTool& tool(ToolId id) {
  return kTools[static_cast<std::size_t>(id)];
}

}  // namespace imc::room
