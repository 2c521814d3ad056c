// Replica views from the config, SCREEN:EYE names with their errors, and the window
// layout of `scripts/launch full` whose windows join at the shared screen edges.
#include "render/view_layout.h"

#include <doctest/doctest.h>

#include "test_scene.h"

namespace imc::render {
namespace {
config::Config room() {
  config::Config c;
  c.screens = test::default_screens(1400, 1050);
  const char* names[] = {"front", "left", "right", "floor"};
  for (const char* n : names)
    for (config::Eye e : {config::Eye::left, config::Eye::right}) c.replicas.push_back({n, e});
  return c;
}

const WindowPlacement& find(const std::vector<WindowPlacement>& v, const std::string& s,
                            config::Eye e) {
  for (const WindowPlacement& p : v)
    if (p.screen == s && p.eye == e) return p;
  FAIL("no window " << s);
  return v.front();
}
}  // namespace

TEST_CASE("replica ids map to their screen and eye, bad ids are named") {
  const config::Config c = room();
  const auto v = replica_view(c, 3);
  REQUIRE_MESSAGE(v.ok(), v.error());
  CHECK(v->screen.name == "left");
  CHECK(v->eye == config::Eye::right);
  CHECK(replica_view(c, 8).error().message() == "replica 8: no such replica (8 configured)");
  config::Config broken = c;
  broken.replicas[0].screen = "ceiling";
  CHECK(replica_view(broken, 0).error().message() == "replica 0: no screen named 'ceiling'");
}

TEST_CASE("SCREEN:EYE names for headless screenshots") {
  const config::Config c = room();
  const auto v = named_view(c, "floor:right");
  REQUIRE_MESSAGE(v.ok(), v.error());
  CHECK(v->screen.name == "floor");
  CHECK(v->eye == config::Eye::right);
  CHECK(named_view(c, "floor").error().message() ==
        "view 'floor': expected SCREEN:EYE (e.g. front:left)");
  CHECK(named_view(c, "floor:middle").error().message() ==
        "view 'floor:middle': eye must be 'left' or 'right', got 'middle'");
  CHECK(named_view(c, "roof:left").error().message() == "view 'roof:left': no screen named 'roof'");
  CHECK(view_name("front", config::Eye::left) == "front:left");
}

TEST_CASE("the full layout joins the walls at their shared edges, the floor under the front") {
  const config::Config c = room();
  const auto four = full_layout(c, 0.25f, false, 10, 20);
  REQUIRE(four.size() == 4);
  const WindowPlacement& l = find(four, "left", config::Eye::left);
  const WindowPlacement& f = find(four, "front", config::Eye::left);
  const WindowPlacement& r = find(four, "right", config::Eye::left);
  const WindowPlacement& fl = find(four, "floor", config::Eye::left);
  CHECK(f.width == 350);
  CHECK(f.height == 263);
  CHECK(l.x == 10);
  CHECK(l.y == 20);
  CHECK(l.x + l.width == f.x);
  CHECK(f.x + f.width == r.x);
  CHECK(fl.x == f.x);
  CHECK(fl.y == f.y + f.height);
  const auto eight = full_layout(c, 0.25f, true);
  REQUIRE(eight.size() == 8);
  CHECK(find(eight, "left", config::Eye::right).x ==
        find(eight, "right", config::Eye::left).x + 350);
}

}  // namespace imc::render
