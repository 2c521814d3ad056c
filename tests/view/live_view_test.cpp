// What the live programs draw from the Scene (view/live_view.h): the tool shelf
// from room/tool_shelf where render puts the models, the poses of a sync buffer, the
// [render] switches, and SceneDrawer: the mesh on screen, incremental buffer syncs,
// and the Scene untouched by drawing.
#include "view/live_view.h"

#include <doctest/doctest.h>

#include "protocol/command.h"
#include "render/environment.h"
#include "render/framebuffer.h"
#include "render/view_layout.h"
#include "room/help_images.h"
#include "room/tool_shelf.h"
#include "tests/render/gl_fixture.h"

namespace imc::view {
namespace {
const render::ShelfTool& find(const render::ToolShelfState& s, const std::string& name) {
  for (const auto& t : s.tools)
    if (t.name == name) return t;
  FAIL("no tool " << name);
  return s.tools.front();
}
config::Config bundled() {
  auto c = config::load_file(IMC_SOURCE_DIR "/config/default.toml");
  REQUIRE_MESSAGE(c.ok(), c.error());
  return c.value();
}

// A command as the master sends it: check data from `scene`'s pre-state, then applied.
protocol::Command apply(replica::Scene& scene, protocol::Command c) {
  protocol::set_check_data(c, scene.last_seq() + 1, scene.hash());
  REQUIRE(scene.apply(c).ok());
  return c;
}

// What a master's start leaves (master/master_core.cpp start()): the quality, the grass
// colour and the default landscape, 1.8 m across at the floor's centre, in drag mode.
std::vector<protocol::Command> start_landscape(replica::Scene& scene) {
  std::vector<protocol::Command> sent;
  sent.push_back(apply(scene, protocol::SetQuality{.edge_length_m = 0.04f}));
  sent.push_back(apply(scene, protocol::SetColor{.color = room::tool(room::ToolId{15}).color}));
  protocol::Create c;
  c.kind = protocol::ModellerKind::landscape;
  c.shape = protocol::BlobShape::none;
  c.centre = {0.0f, 0.8f, -0.2f};
  c.size_m = 0.9f;
  sent.push_back(apply(scene, c));
  sent.push_back(apply(scene, protocol::SetEditMode{.mode = protocol::EditMode::drag}));
  return sent;
}
}  // namespace

TEST_CASE(
    "live view: the shelf follows room/tool_shelf (side, slot, tier) and marks the selected "
    "tool") {
  const auto shelf = shelf_tools(static_cast<std::uint32_t>(room::ToolId::paint_mode));
  REQUIRE(shelf.tools.size() == room::tool_shelf().size());
  const auto& paint = find(shelf, std::string(room::tool(room::ToolId::paint_mode).name));
  CHECK(paint.side == render::ShelfSide::left);
  CHECK(paint.slot == 2);
  CHECK(paint.tier == 0);
  CHECK(paint.model == render::ToolModel::brush);
  CHECK(paint.selected);
  const auto& cone = find(shelf, std::string(room::tool(room::ToolId::blob_cone).name));
  CHECK(cone.side == render::ShelfSide::right);
  CHECK(cone.slot == 5);
  CHECK(cone.tier == 0);
  CHECK_FALSE(cone.selected);
  const auto& pyramid = find(shelf, std::string(room::tool(room::ToolId::blob_pyramid).name));
  CHECK(pyramid.tier == 1);
  CHECK(pyramid.model == render::ToolModel::pyramid);
  int selected = 0, palette = 0, saved = 0;
  for (const auto& t : shelf.tools) {
    selected += t.selected ? 1 : 0;
    if (t.model == render::ToolModel::palette) {
      ++palette;
      CHECK(t.color.a == 1.0f);
      CHECK(t.tier == 1);
    }
    saved += t.model == render::ToolModel::saved_mesh ? 1 : 0;
  }
  CHECK(selected == 1);
  CHECK(palette == int(room::kPaletteSize));
  CHECK(saved == int(room::kLoadSlots));
  // Every tool is drawn where the room's table has it, where the master picks it.
  const render::EnvironmentLayout layout;
  for (const room::ShelfTool& t : room::tool_shelf()) {
    const glm::vec3 drawn = render::tool_position(layout, find(shelf, std::string(t.name)));
    for (int i = 0; i < 3; ++i) CHECK(drawn[i] == doctest::Approx(t.position[i]).epsilon(1e-6));
  }
  CHECK(find(shelf, "undo").model == render::ToolModel::undo);
  CHECK(find(shelf, "redo").model == render::ToolModel::redo);
  for (const auto& t : shelf_tools(std::nullopt).tools) CHECK_FALSE(t.selected);
  // The tool the hand points at is highlighted, apart from the selected one.
  const auto both = shelf_tools(static_cast<std::uint32_t>(room::ToolId::paint_mode),
                                static_cast<std::uint32_t>(room::ToolId::blob_cone));
  int highlighted = 0;
  for (const auto& t : both.tools) highlighted += t.highlighted ? 1 : 0;
  CHECK(highlighted == 1);
  CHECK(find(both, std::string(room::tool(room::ToolId::blob_cone).name)).highlighted);
  CHECK_FALSE(find(both, std::string(room::tool(room::ToolId::blob_cone).name)).selected);
  CHECK(find(both, std::string(room::tool(room::ToolId::paint_mode).name)).selected);
  CHECK_FALSE(find(both, std::string(room::tool(room::ToolId::paint_mode).name)).highlighted);
}

TEST_CASE("live view: sync buffer poses and the [render] switches") {
  protocol::SyncBuffer b;
  b.eye_left = {-0.0325f, 1.7f, 0.5f};
  b.eye_right = {0.0325f, 1.7f, 0.5f};
  b.rotation = {0.9238795f, 0.0f, 0.3826834f, 0.0f};
  b.joystick_position = {0.2f, 1.3f, 0.1f};
  b.display_position = {0.1f, 0.2f, -0.4f};
  b.cursor_radius = 0.2f;
  const auto v = view_from_sync(b);
  CHECK(v.head.position.x == doctest::Approx(0.0f));
  CHECK(v.head.position.y == doctest::Approx(1.7f));
  CHECK(v.head.orientation.w == doctest::Approx(0.9238795f));
  CHECK(v.head.orientation.y == doctest::Approx(0.3826834f));
  CHECK(v.wand.position.x == doctest::Approx(0.2f));
  CHECK(v.cursor.visible);
  CHECK(v.cursor.position.z == doctest::Approx(-0.4f));
  config::Config c;
  c.draw_environment = false;
  c.use_shaders = false;
  c.shadow_mapping = true;
  c.multi_texture = false;
  const auto o = render_options(c);
  CHECK_FALSE(o.draw_environment);
  CHECK(o.draw_shadows);
  CHECK_FALSE(o.use_shaders);
  CHECK(o.shadow_mapping);
  CHECK_FALSE(o.multi_texture);
  CHECK_FALSE(o.debug_mesh);
}

TEST_CASE(
    "live view: SceneDrawer draws the Scene's mesh, syncs incrementally and leaves the Scene as it "
    "was") {
  auto& off = render::test::offscreen();
  off.context().make_current();
  const config::Config config = bundled();
  auto created = SceneDrawer::create(config);
  REQUIRE_MESSAGE(created.ok(), created.error());
  SceneDrawer& drawer = *created.value();
  auto fb = render::Framebuffer::create(280, 210);
  REQUIRE_MESSAGE(fb.ok(), fb.error());
  const auto floor = render::named_view(config, "floor:left");
  REQUIRE(floor.ok());
  render::ViewState view;
  view.head.position = {0.0f, 1.7f, 0.55f};
  auto draw = [&](const replica::Scene& scene) {
    render::FrameInput f = drawer.prepare(scene, view, 0);
    const glm::vec3 eye = render::eye_position(view.head, config::Eye::left, 0.065f);
    auto vp = render::off_axis(floor->screen, eye);
    REQUIRE(vp);
    f.view_projection = *vp;
    f.eye = eye;
    fb.value()->bind();
    drawer.renderer().draw(f);
    return fb.value()->read_pixels();
  };
  const replica::Scene empty;
  const render::Image room = draw(empty);
  replica::Scene scene;
  (void)start_landscape(scene);
  const std::uint64_t hash = scene.hash();
  const std::uint64_t seq = scene.last_seq();
  const render::Image first = draw(scene);
  CHECK(drawer.stats().mesh.rebuilt);
  const render::Image again = draw(scene);
  CHECK_FALSE(drawer.stats().mesh.rebuilt);
  CHECK(drawer.stats().mesh.faces_changed == 0);
  CHECK(scene.hash() == hash);  // drawing read the Scene only
  CHECK(scene.last_seq() == seq);
  CHECK(render::write_png(first, render::test::output_dir() + "/live_floor_landscape.png").ok());
  CHECK(render::write_png(room, render::test::output_dir() + "/live_floor_empty.png").ok());
  // The landscape covers the floor tiles of the empty room; the same Scene draws the same.
  const render::ImageDiff d = render::compare(first, room);
  CHECK(d.fraction_over > 0.3);
  CHECK(render::compare(first, again).fraction_over == 0.0);
}

TEST_CASE(
    "live view: a save shows in the gallery as the thumbnail each replica renders of its own "
    "mesh") {
  auto& off = render::test::offscreen();
  off.context().make_current();
  const config::Config config = bundled();
  auto with_hook = SceneDrawer::create(config);
  auto without = SceneDrawer::create(config);
  REQUIRE(with_hook.ok());
  REQUIRE(without.ok());
  auto fb = render::Framebuffer::create(280, 210);
  REQUIRE_MESSAGE(fb.ok(), fb.error());
  const auto front = render::named_view(config, "front:left");
  REQUIRE(front.ok());
  render::ViewState view;
  view.head.position = {0.0f, 1.7f, 0.55f};
  auto draw = [&](SceneDrawer& drawer, const replica::Scene& scene) {
    render::FrameInput f = drawer.prepare(scene, view, 0);
    const glm::vec3 eye = render::eye_position(view.head, config::Eye::left, 0.065f);
    auto vp = render::off_axis(front->screen, eye);
    REQUIRE(vp);
    f.view_projection = *vp;
    f.eye = eye;
    fb.value()->bind();
    drawer.renderer().draw(f);
    return fb.value()->read_pixels();
  };
  // The master saves (its save tool sends MESH_SAVED); a replica applies its commands
  // one at a time with the hook, as imc-replica does (ReplicaLinkOptions::on_applied).
  replica::Scene master;
  std::vector<protocol::Command> commands = start_landscape(master);
  commands.push_back(apply(master, protocol::MeshSaved{.name = "landscape 1"}));
  replica::Scene replica;
  std::size_t saved = 0;
  for (const auto& c : commands) {
    REQUIRE(replica.apply(c).ok());
    with_hook.value()->on_applied(replica);
    saved += std::holds_alternative<protocol::MeshSaved>(c) ? 1 : 0;
  }
  CHECK(saved == 1);
  CHECK(replica.hash() == master.hash());
  REQUIRE(replica.state().gallery.size() == 1);
  CHECK(replica.state().gallery[0].name == "landscape 1");
  REQUIRE(with_hook.value()->thumbnails().size() == 1);
  CHECK(with_hook.value()->thumbnails().begin()->first == replica.state().gallery[0].seq);
  const render::Image shown = draw(*with_hook.value(), replica);
  const render::Image blank = draw(*without.value(), replica);  // the frame, no picture
  CHECK(render::write_png(shown, render::test::output_dir() + "/live_front_gallery.png").ok());
  CHECK(
      render::write_png(blank, render::test::output_dir() + "/live_front_gallery_blank.png").ok());
  // The only difference is the picture of gallery slot 0: x -1.04..-0.72 m, y 1.12..1.44 m
  // on the 3.3 x 2.475 m front wall (columns 0.185..0.282, rows 0.418..0.547 of the view;
  // a little slack, the pictures stand 3 cm before the wall).
  int inside = 0, outside = 0;
  for (int y = 0; y < shown.height; ++y) {
    for (int x = 0; x < shown.width; ++x) {
      const std::size_t i = (std::size_t(y) * shown.width + x) * 4;
      int d = 0;
      for (int k = 0; k < 3; ++k)
        d = std::max(d, std::abs(int(shown.rgba[i + k]) - int(blank.rgba[i + k])));
      if (d <= 32) continue;
      const float u = (x + 0.5f) / shown.width, v = (y + 0.5f) / shown.height;
      const bool in_slot = u > 0.17f && u < 0.30f && v > 0.40f && v < 0.57f;
      (in_slot ? inside : outside) += 1;
    }
  }
  const double slot_pixels = (0.097 * shown.width) * (0.129 * shown.height);
  MESSAGE("gallery picture: " << inside << " pixels differ from the blank picture (slot ~"
                              << slot_pixels << "), " << outside << " outside the slot");
  CHECK(outside == 0);
  CHECK(inside > 0.15 * slot_pixels);      // measured: 167 of ~736 (the flat default landscape)
  CHECK(replica.hash() == master.hash());  // drawing read the Scene only
}

TEST_CASE("live view: a help image is drawn; a broken one is not, and the drawer says why") {
  auto& off = render::test::offscreen();
  off.context().make_current();
  auto created = SceneDrawer::create(bundled());
  REQUIRE_MESSAGE(created.ok(), created.error());
  SceneDrawer& drawer = *created.value();
  replica::Scene scene;
  auto show = [&](protocol::Bytes bytes) {
    protocol::Command c = protocol::InfoTexture{.image_id = 7, .image_bytes = std::move(bytes)};
    protocol::set_check_data(c, scene.last_seq() + 1, scene.hash());
    REQUIRE(scene.apply(c).ok());
    (void)drawer.prepare(scene, render::ViewState{}, 0);
  };
  const auto help = room::help_image(room::ToolId::sculpt_mode);
  REQUIRE(help.has_value());
  show(protocol::Bytes(help->png.begin(), help->png.end()));
  CHECK(drawer.stats().info_image_error.empty());
  // A PNG's signature and IHDR (what every instance validates) with broken pixels: the
  // Scene holds it, every drawer draws no image and says why.
  protocol::Bytes broken(help->png.begin(), help->png.begin() + 33);
  broken.insert(broken.end(), 40, 0xab);
  show(broken);
  CHECK(drawer.stats().info_image_error.rfind("image: ", 0) == 0);
  show({});
  CHECK(drawer.stats().info_image_error.empty());
}

}  // namespace imc::view
