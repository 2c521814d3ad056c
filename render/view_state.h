// Plain values the renderer draws from: the tracked poses, the cursor, the tool shelf,
// the info screen and the switches of thesis §3.3.2. The programs fill them from the
// Scene and the sync buffer each frame; render reads them and never keeps them.
// No ownership, no threads. Not on the replicated path.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "room/tool_shelf.h"

namespace imc::render {

// A tracked rigid body in room coordinates (metres; origin at the floor centre,
// +y up, +x right, -z towards the front wall). Identity orientation looks along -z.
struct Pose {
  glm::vec3 position{0.0f};
  glm::quat orientation{1.0f, 0.0f, 0.0f, 0.0f};  // w, x, y, z
};

struct CursorState {
  bool visible = false;
  glm::vec3 position{0.0f};
  float radius_m = 0.1f;
  bool dragging = false;  // an action is running: the disk gets more transparent
};

struct ViewState {
  Pose head;  // the shutter glasses
  Pose wand;  // the joystick
  CursorState cursor;
};

using ShelfSide = room::ShelfSide;

// One selectable tool model on a shelf (thesis §2.3.3, Figure 2.11).
enum class ToolModel {
  sphere,
  cube,
  cylinder,
  cone,
  pyramid,
  brush,
  pipe,
  landscape,
  plus,
  minus,
  disk,
  palette,
  saved_mesh,
  reset,
  drag,
  undo,       // an arrow bent back to the left
  redo,       // the same, to the right
  grab,       // scene mode: an open hand (a palm and three fingers)
  duplicate,  // two cubes, one behind the other
  remove,     // a cross
};

// Side, slot and tier as in the shelf table (room/tool_shelf.h), whose tools the
// programs translate into these (view/live_view.h shelf_tools).
struct ShelfTool {
  std::string name;
  ToolModel model = ToolModel::cube;
  ShelfSide side = ShelfSide::left;
  int slot = 0;  // 0 = front-most, up to 5
  int tier = 0;  // 0 = main shelf, 1 = upper shelf, 2 = bottom board
  bool selected = false;
  glm::vec4 color{0.0f};     // alpha > 0: the model's colour (palette), else the model's own
  bool highlighted = false;  // the hand points at it (thesis §2.3.3): brightened, a little larger
};

struct ToolShelfState {
  std::vector<ShelfTool> tools;
};

// The message area on the front wall (thesis §2.3.2): at most three lines, with an
// optional image on the left or the right, or an image only; `opacity` carries the
// fade-out (1 = fully shown, 0 = gone).
enum class InfoLayout { text_only, image_left, image_right, image_only };

struct InfoImage {
  int width = 0;
  int height = 0;
  std::vector<unsigned char> rgba;  // width * height * 4 bytes, top row first
};

// An image is drawn only when it is 1..4096 pixels each way and holds exactly
// width * height * 4 bytes; anything else is ignored (never allocated from).
inline bool is_drawable(const InfoImage& image) {
  if (image.width <= 0 || image.height <= 0 || image.width > 4096 || image.height > 4096)
    return false;
  return image.rgba.size() ==
         static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 4u;
}

struct InfoLine {
  std::string text;
  glm::vec3 color{1.0f};
};

struct InfoScreenState {
  InfoLayout layout = InfoLayout::text_only;
  std::vector<InfoLine> lines;  // only the first three are drawn
  InfoImage image;
  float opacity = 1.0f;
};

// The gallery of the last saved meshes: their thumbnails, most recent first; the
// first five are drawn on the front wall below the info screen.
struct GalleryState {
  std::vector<InfoImage> thumbnails;
};

// Features that slow machines can switch off (thesis §3.3.2), plus the debug view.
struct RenderOptions {
  bool draw_environment = true;
  bool draw_shadows = true;
  bool use_shaders = true;     // off: per-vertex lighting, vertex colours only, no textures
  bool debug_mesh = false;     // edges and vertices drawn over the surface
  bool multi_texture = false;  // vertex RGBA read as sand/grass/rock/snow weights
  bool shadow_mapping =
      false;  // with draw_shadows: a light depth map instead of the floor projection
};

}  // namespace imc::render
