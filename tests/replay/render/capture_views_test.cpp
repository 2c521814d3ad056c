// Screenshots of bundled captures' final scenes, replayed through the master as
// imc-replay render does (replay/render/render_command.h): golden images at 400x300 (the
// 1400x1050 frustum scaled down), the eight views joining at the screens' shared edges,
// the tool shelf taken from room::tool_shelf, and --at's scene as of a command.
#include <algorithm>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>

#include <doctest/doctest.h>

#include "mesh/normals.h"
#include "render/mesh_surface.h"
#include "render/screenshots.h"
#include "render/surface_buffers.h"
#include "replay/render/render_command.h"
#include "room/help_images.h"
#include "room/tool_shelf.h"
#include "tests/render/gl_fixture.h"
#include "view/live_view.h"

namespace imc::render {
namespace {

constexpr const char* kGolden = "tests/replay/render/golden";

constexpr int kWidth = 400;
constexpr int kHeight = 300;

std::string capture_path(const std::string& name) {
  return std::string(IMC_SOURCE_DIR) + "/captures/" + name + ".capture";
}

// Replays are the slow part (tens of seconds of 50 Hz input): once per capture and seq.
const replay::render::ReplayedScene& replayed(const std::string& name,
                                              std::optional<std::uint64_t> at = std::nullopt) {
  static std::map<std::pair<std::string, std::uint64_t>,
                  std::unique_ptr<replay::render::ReplayedScene>>
      cache;
  auto& slot = cache[{name, at ? *at + 1 : 0}];
  if (!slot) {
    auto r = replay::render::replay_capture_file(capture_path(name), "", at);
    REQUIRE_MESSAGE(r.ok(), r.error());
    CHECK_FALSE(r.value()->damaged);
    slot = std::move(r.value());
  }
  return *slot;
}

// The views of a replayed scene as imc-replay render draws them.
Screenshots shoot(const replay::render::ReplayedScene& r, const std::vector<std::string>& views) {
  Offscreen& o = test::offscreen();
  o.context().make_current();
  mesh::Mesh mesh = r.scene.mesh();
  mesh::compute_normals(mesh);
  MeshSurface surface;
  SurfaceBuffers buffers;
  surface.sync(mesh, buffers);
  replay::render::SceneFrame sf = replay::render::scene_frame(r);
  sf.frame.mesh = &buffers;
  std::vector<std::unique_ptr<SurfaceBuffers>> object_buffers;  // scene mode's other objects
  replay::render::add_scene_objects(r, sf.frame, object_buffers);
  o.renderer().set_tools(sf.tools);
  o.renderer().set_info_screen(sf.info);
  std::vector<std::string> warnings;
  o.renderer().set_gallery(replay::render::gallery_of(o, r.saves, warnings));
  CHECK(warnings.empty());
  auto s = render_views(o, r.config, views, sf.frame, ShotSize{1.0f, kWidth, kHeight});
  REQUIRE_MESSAGE(s.ok(), s.error());
  return std::move(s.value());
}

double luminance(const Image& im, int x, int y) {
  const std::uint8_t* p = im.at(x, y);
  return 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
}

// Mean over the edge of |a(i) - b(j(i))| in luminance, each sample matched within one
// pixel along the edge (the two screens' pixel centres sit half a pixel either side).
template <class A, class B>
double seam_difference(int n, A a, B b) {
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    double best = 1e9;
    for (int d = -1; d <= 1; ++d) {
      if (i + d < 0 || i + d >= n) continue;
      best = std::min(best, std::abs(a(i) - b(i + d)));
    }
    sum += best;
  }
  return sum / n;
}

const Image& find(const Screenshots& s, const std::string& name) {
  for (const NamedImage& n : s.images) {
    if (n.name == name) return n.image;
  }
  FAIL("no image " << name);
  return s.images.front().image;
}

}  // namespace

TEST_CASE(
    "blob_animal's final scene: front:left, floor:right and left:left match their golden images") {
  const replay::render::ReplayedScene& r = replayed("blob_animal");
  CHECK(r.scene.creation().kind == protocol::ModellerKind::blob);
  CHECK(r.scene.mesh().face_count() > 1000);
  const Screenshots s = shoot(r, {"front:left", "floor:right", "left:left"});
  REQUIRE(s.images.size() == 3);
  CHECK(s.images[0].image.width == kWidth);
  CHECK(s.images[0].image.height == kHeight);
  test::check_golden(s.images[0].image, "capture_blob_animal_front_left", kGolden);
  test::check_golden(s.images[1].image, "capture_blob_animal_floor_right", kGolden);
  // The left wall: the editing tools and the palette, the red the nose was painted
  // with selected (enlarged, on its plate).
  test::check_golden(s.images[2].image, "capture_blob_animal_left_left", kGolden);
}

TEST_CASE(
    "landscape_paint's final scene blends the landscape materials: front:left, floor:left golden "
    "images") {
  const replay::render::ReplayedScene& r = replayed("landscape_paint");
  CHECK(r.scene.creation().kind == protocol::ModellerKind::landscape);
  CHECK(replay::render::scene_frame(r).frame.options.multi_texture);
  const Screenshots s = shoot(r, {"front:left", "floor:left"});
  REQUIRE(s.images.size() == 2);
  test::check_golden(s.images[0].image, "capture_landscape_paint_front_left", kGolden);
  // From above: the raised hills, rock on their tops, grass on the slopes, sand on the
  // low ground, and the cursor disk where the wand points.
  test::check_golden(s.images[1].image, "capture_landscape_paint_floor_left", kGolden);
}

TEST_CASE("scene_session's five objects, each where it was put: front:left, floor:left golden") {
  const replay::render::ReplayedScene& r = replayed("scene_session");
  REQUIRE(r.scene.objects().parked.size() == 4);
  CHECK(r.scene.objects().active_id == 5);
  const Screenshots s = shoot(r, {"front:left", "floor:left"});
  REQUIRE(s.images.size() == 2);
  // From the front: the grass cube in the middle, the red sphere moved left and turned,
  // the loaded copy of the sphere front right, the pipe low in front of the cube.
  test::check_golden(s.images[0].image, "capture_scene_session_front_left", kGolden);
  // From above: the landscape under them and the five objects' places.
  test::check_golden(s.images[1].image, "capture_scene_session_floor_left", kGolden);
}

TEST_CASE("help_images: the info screen shows the cone's help image beside its message") {
  const replay::render::ReplayedScene& r = replayed("help_images");
  const replica::InfoScreenState& info = r.scene.state().info;
  const auto cone = room::help_image(room::ToolId::blob_cone);
  REQUIRE(cone.has_value());
  CHECK(info.texture_id == cone->image_id);
  CHECK(info.texture_bytes == protocol::Bytes(cone->png.begin(), cone->png.end()));
  const replay::render::SceneFrame sf = replay::render::scene_frame(r);
  CHECK(sf.info.layout == InfoLayout::image_left);
  CHECK(sf.info.image.width == 128);
  CHECK(sf.info.opacity == 1.0f);
  const Screenshots s = shoot(r, {"front:left"});
  REQUIRE(s.images.size() == 1);
  // The info screen above the front wall: the cone, "CONE" and its gesture on the left,
  // "Blob modeller" beside it.
  test::check_golden(s.images[0].image, "capture_help_images_front_left", kGolden);
}

TEST_CASE(
    "mixed_session's save is in the gallery: its thumbnail, and the front:left golden image") {
  const replay::render::ReplayedScene& r = replayed("mixed_session");
  REQUIRE(r.saves.size() == 1);
  CHECK(r.saves[0].name == "imc-20260101-000007-landscape.ply");
  // The replicated gallery (MESH_SAVED) lists the same save, by the name every replica shows.
  REQUIRE(r.scene.state().gallery.size() == 1);
  CHECK(r.scene.state().gallery[0].name == "landscape 1");
  std::vector<std::string> warnings;
  const GalleryState g = replay::render::gallery_of(test::offscreen(), r.saves, warnings);
  CHECK(warnings.empty());
  REQUIRE(g.thumbnails.size() == 1);
  CHECK(g.thumbnails[0].width == 128);
  CHECK(is_drawable(g.thumbnails[0]));
  Image thumb(128, g.thumbnails[0].height);
  thumb.rgba = g.thumbnails[0].rgba;
  CHECK(write_png(thumb, test::output_dir() + "/capture_mixed_session_thumbnail.png").ok());
  // The thumbnail shows the mesh: its centre differs from its corner (the background).
  const auto px = [&](int x, int y) {
    return &g.thumbnails[0].rgba[(std::size_t(y) * 128 + x) * 4];
  };
  CHECK(std::abs(int(px(64, 64)[0]) - int(px(2, 2)[0])) > 40);
  // A save that is not a PLY mesh is left out, named.
  master::SavedMesh bad;
  bad.name = "broken.ply";
  bad.bytes = {'p', 'l', 'y', '\n', 'x'};
  warnings.clear();
  CHECK(replay::render::gallery_of(test::offscreen(), {bad}, warnings).thumbnails.empty());
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0].find("broken.ply") != std::string::npos);
  // The last modeller of the session is the cone; the gallery frame on the front wall.
  CHECK(r.scene.creation().shape == protocol::BlobShape::cone);
  const Screenshots s = shoot(r, {"front:left"});
  test::check_golden(s.images[0].image, "capture_mixed_session_front_left", kGolden);
}

TEST_CASE("the eight views of a capture's scene join at the screens' shared edges") {
  const replay::render::ReplayedScene& r = replayed("blob_animal");
  const Screenshots s = shoot(r, {});
  REQUIRE(s.images.size() == 8);
  for (const NamedImage& n : s.images)
    CHECK(write_png(n.image, test::output_dir() + "/capture_seam_" + n.name + ".png").ok());
  const int W = kWidth, H = kHeight;
  for (const char* eye : {"left", "right"}) {
    CAPTURE(eye);
    const std::string e = eye;
    const Image& front = find(s, "front_" + e);
    const Image& left = find(s, "left_" + e);
    const Image& right = find(s, "right_" + e);
    const Image& floor = find(s, "floor_" + e);
    // Same scale on every edge: 3.3 m / 400 px = 2.475 m / 300 px.
    const double front_left = seam_difference(
        H, [&](int y) { return luminance(front, 0, y); },
        [&](int y) { return luminance(left, W - 1, y); });
    const double front_right = seam_difference(
        H, [&](int y) { return luminance(front, W - 1, y); },
        [&](int y) { return luminance(right, 0, y); });
    // (Not the front wall's bottom edge: the walkable floor ends exactly there, so its
    // bottom row sees the outdoor ground behind the wall and the floor's top row the
    // floor's border: a real edge of the scene at the seam, not a projection error.)
    // The left wall's bottom row runs z = +1.65 -> -1.65, the floor's left column z =
    // -1.65 -> +0.825 (top row first): wall pixel 399 - j meets floor row j.
    const double left_floor = seam_difference(
        H, [&](int j) { return luminance(left, W - 1 - j, H - 1); },
        [&](int j) { return luminance(floor, 0, j); });
    const double right_floor = seam_difference(
        H, [&](int j) { return luminance(right, j, H - 1); },
        [&](int j) { return luminance(floor, W - 1, j); });
    // A wrong pairing (the front wall's left edge against the left wall's far edge)
    // shows what unrelated content differs by.
    const double unrelated = seam_difference(
        H, [&](int y) { return luminance(front, 0, y); },
        [&](int y) { return luminance(left, 0, y); });
    CAPTURE(front_left);
    CAPTURE(front_right);
    CAPTURE(left_floor);
    CAPTURE(right_floor);
    CAPTURE(unrelated);
    CHECK(front_left < 3.0);
    CHECK(front_right < 3.0);
    CHECK(left_floor < 3.0);
    CHECK(right_floor < 3.0);
    CHECK(unrelated > 4.0 * std::max({front_left, front_right, left_floor, right_floor}));
  }
}

TEST_CASE("the tool shelf comes from room::tool_shelf, the Scene's tool selected") {
  const ToolShelfState all = view::shelf_tools(std::nullopt, std::nullopt);
  REQUIRE(all.tools.size() == room::tool_shelf().size());
  const EnvironmentLayout layout;
  for (std::size_t i = 0; i < all.tools.size(); ++i) {
    const room::ShelfTool& t = room::tool_shelf()[i];
    CAPTURE(t.name);
    const glm::vec3 p = tool_position(layout, all.tools[i]);
    CHECK(p.x == doctest::Approx(t.position[0]).epsilon(1e-4));
    CHECK(p.y == doctest::Approx(t.position[1]).epsilon(1e-3));
    CHECK(p.z == doctest::Approx(t.position[2]).epsilon(1e-4));
    CHECK_FALSE(all.tools[i].selected);
  }
  const auto sphere = static_cast<std::uint32_t>(room::ToolId::blob_sphere);
  const ToolShelfState one = view::shelf_tools(sphere, std::nullopt);
  CHECK(one.tools[sphere].selected);
  CHECK(one.tools[sphere].model == ToolModel::sphere);
  CHECK(std::count_if(one.tools.begin(), one.tools.end(),
                      [](const ShelfTool& t) { return t.selected; }) == 1);
  // The palette tools show the colour they paint (grass: the grass material's colour).
  const ShelfTool& grass = all.tools[static_cast<std::size_t>(room::ToolId::color_0) + 1];
  CHECK(grass.model == ToolModel::palette);
  CHECK(grass.color.g > grass.color.r);
  CHECK(grass.color.a == 1.0f);
}

TEST_CASE("--at renders the scene as of a command: the rebuilt Scene is the master's at that seq") {
  const replay::render::ReplayedScene& end = replayed("blob_animal");
  const std::uint64_t mid = end.scene.last_seq() / 4;
  const replay::render::ReplayedScene& at = replayed("blob_animal", mid);
  CHECK(at.scene.last_seq() == mid);  // replay_capture checks its hash against the master's log
  CHECK(at.time_ms < end.time_ms);
  CHECK(at.scene.hash() != end.scene.hash());
  const Screenshots a = shoot(at, {"front:left"});
  const Screenshots b = shoot(end, {"front:left"});
  CHECK(write_png(a.images[0].image, test::output_dir() + "/capture_blob_animal_at_front_left.png")
            .ok());
  const ImageDiff d = compare(a.images[0].image, b.images[0].image);
  CHECK(d.fraction_over > 0.01);  // a different figure, another head pose
  // Past the end: a clear error.
  auto past = replay::render::replay_capture_file(capture_path("blob_animal"), "",
                                                  end.scene.last_seq() + 5);
  REQUIRE_FALSE(past.ok());
  CHECK(past.error().message() ==
        capture_path("blob_animal") + ": --at " + std::to_string(end.scene.last_seq() + 5) +
            ": the capture's last command is seq " + std::to_string(end.scene.last_seq()));
}

}  // namespace imc::render
