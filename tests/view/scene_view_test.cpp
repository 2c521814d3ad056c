// What a view reads from the Scene: cursor radius, dragging, debug mesh, landscape
// material blending, tool ids, the info message with its fade and image.
#include "view/scene_view.h"

#include <vector>

#include <doctest/doctest.h>
#include <stb_image_write.h>

namespace imc::view {
namespace {
std::vector<std::uint8_t> tiny_png() {
  std::vector<std::uint8_t> png;
  const std::uint8_t px[4 * 3] = {10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120};
  stbi_write_png_to_func(
      [](void* c, void* d, int n) {
        auto* v = static_cast<std::vector<std::uint8_t>*>(c);
        v->insert(v->end(), static_cast<std::uint8_t*>(d), static_cast<std::uint8_t*>(d) + n);
      },
      &png, 2, 2, 3, px, 6);
  return png;
}
}  // namespace

TEST_CASE("the view takes the cursor, flags and tools from the Scene") {
  replica::Scene scene;
  // Test-only write access; a real Scene changes through apply only.
  replica::ModellerState& s = scene.mutable_state_for_corruption();
  s.cursor_radius_m = 0.3f;
  s.drag.dragging = true;
  s.debug_mesh = true;
  s.tools.selected = 6;
  SceneReader reader;
  const SceneView v = reader.read(scene, 0);
  CHECK(v.cursor_radius_m == 0.3f);
  CHECK(v.dragging);
  CHECK(v.debug_mesh);
  CHECK(v.multi_texture);  // the default modeller is the landscape
  CHECK(v.selected_tool == std::optional<std::uint32_t>(6));
  CHECK_FALSE(v.highlighted_tool.has_value());
  render::FrameInput f;
  SceneReader::apply(v, f);
  CHECK(f.view.cursor.radius_m == 0.3f);
  CHECK(f.view.cursor.dragging);
  CHECK(f.options.debug_mesh);
  CHECK(f.options.multi_texture);
}

TEST_CASE("the info message fades by the program's clock and shows its image") {
  replica::Scene scene;
  replica::ModellerState& s = scene.mutable_state_for_corruption();
  s.info.text = "Saved\nblob 3";
  s.info.color = {0.2f, 1.0f, 0.2f, 1.0f};
  s.info.duration_ms = 2000;
  s.info.message_seq = 41;
  SceneReader reader;
  SceneView v = reader.read(scene, 5000);
  REQUIRE(v.info.lines.size() == 2);
  CHECK(v.info.lines[1].text == "blob 3");
  CHECK(v.info.lines[0].color.g == 1.0f);
  CHECK(v.info.opacity == 1.0f);
  CHECK(v.info.layout == render::InfoLayout::text_only);
  CHECK(reader.read(scene, 7500).info.opacity == doctest::Approx(0.5f));
  s.info.texture_id = 3;
  s.info.texture_bytes = tiny_png();
  v = reader.read(scene, 7500);
  CHECK(v.info.layout == render::InfoLayout::image_left);
  CHECK(v.info.image.width == 2);
  CHECK_FALSE(reader.image_error().has_value());
  s.info.text.clear();
  CHECK(reader.read(scene, 7500).info.layout == render::InfoLayout::image_only);
  s.info.texture_id = 4;
  s.info.texture_bytes = {1, 2, 3};
  v = reader.read(scene, 7500);
  CHECK(reader.image_error().has_value());
  CHECK(v.info.image.width == 0);
}

}  // namespace imc::view
