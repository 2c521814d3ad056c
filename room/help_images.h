// The info screen's help images (thesis §2.3.2, Figure 2.10): one small PNG per
// selectable tool, showing its model and its gesture, which the master sends as INFO
// TEXTURE when the tool is selected (master/master_core.h MasterOptions::help_images).
// The PNGs are the checked-in assets/help/*.png (drawn by scripts/help_images.py),
// compiled in byte for byte, so every build sends the same bytes into the replicated
// state and the Scene hash. Constant data and pure functions.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "room/tool_shelf.h"

namespace imc::room {

struct HelpImage {
  std::uint32_t image_id = 0;  // INFO TEXTURE's image_id: kHelpImageIdBase + index
  std::string_view name;       // the asset's name: assets/help/<name>.png
  std::span<const std::uint8_t> png;
};

// Help image ids start here (image ids below are free for other uses).
inline constexpr std::uint32_t kHelpImageIdBase = 0x100;

// All help images, in image id order.
[[nodiscard]] std::span<const HelpImage> help_images();
// The help image of a tool that can be selected (the modellers, modes, blob shapes,
// undo/redo, object tools, load slots, palette and colour steps); none for the cursor
// size, save and reset tools, which select nothing.
[[nodiscard]] std::optional<HelpImage> help_image(ToolId id);

}  // namespace imc::room
