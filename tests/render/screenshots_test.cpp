// Headless screenshots for imc-replay render: every configured view or the named ones,
// scaled, named after the view; bad names and scales are reported.
#include "render/screenshots.h"

#include <doctest/doctest.h>

#include "gl_fixture.h"
#include "test_scene.h"

namespace imc::render {
namespace {
config::Config room() {
  config::Config c;
  c.screens = test::default_screens(1400, 1050);
  for (const char* n : {"front", "left", "right", "floor"})
    for (config::Eye e : {config::Eye::left, config::Eye::right}) c.replicas.push_back({n, e});
  return c;
}
}  // namespace

TEST_CASE("--all renders the eight configured views, named and scaled") {
  FrameInput f;
  f.view = test::golden_view();
  f.options.draw_environment = false;
  const auto shot = render_views(test::offscreen(), room(), {}, f, 0.1f);
  REQUIRE_MESSAGE(shot.ok(), shot.error());
  const Screenshots& s = shot.value();
  REQUIRE(s.images.size() == 8);
  CHECK(s.images[0].name == "front_left");
  CHECK(s.images[7].name == "floor_right");
  CHECK(s.images[3].image.width == 140);
  CHECK(s.images[3].image.height == 105);
  CHECK(write_screenshots(s, test::output_dir()).ok());
  CHECK(read_png(test::output_dir() + "/left_right.png").value().width == 140);
}

TEST_CASE("--view renders one view; bad views and scales are named") {
  FrameInput f;
  f.view = test::golden_view();
  const auto one = render_views(test::offscreen(), room(), {"right:left"}, f, 0.05f);
  REQUIRE_MESSAGE(one.ok(), one.error());
  REQUIRE(one->images.size() == 1);
  CHECK(one->images[0].name == "right_left");
  CHECK(render_views(test::offscreen(), room(), {"front:up"}, f, 0.05f).error().message() ==
        "view 'front:up': eye must be 'left' or 'right', got 'up'");
  CHECK(render_views(test::offscreen(), room(), {}, f, 2.0f)
            .error()
            .message()
            .rfind("scale must be in (0, 1]", 0) == 0);
  // A head outside the room, behind the front wall: the floor still renders, the front
  // view fails and names itself, and the call with both fails with it.
  f.view.head.position = {0.0f, 1.7f, -2.5f};
  CHECK(render_views(test::offscreen(), room(), {"floor:left"}, f, 0.05f).ok());
  const auto behind =
      render_views(test::offscreen(), room(), {"floor:left", "front:left"}, f, 0.05f);
  REQUIRE_FALSE(behind.ok());
  CHECK(behind.error().message() ==
        "view 'front:left': screen 'front': the eye is not in front of it");
}

}  // namespace imc::render
