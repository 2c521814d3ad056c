// The environment geometry (pure CPU): info screen layouts, line limit, fade-out and
// cut-off text; tool shelves with the selected tool enlarged; floor and ground.
#include "render/environment.h"

#include <algorithm>
#include <limits>

#include <doctest/doctest.h>

namespace imc::render {
namespace {

struct Box {
  glm::vec3 lo{std::numeric_limits<float>::max()};
  glm::vec3 hi{-std::numeric_limits<float>::max()};
};

Box bounds(const Triangles& t) {
  Box b;
  for (const Vertex& v : t) {
    b.lo = glm::min(b.lo, v.position);
    b.hi = glm::max(b.hi, v.position);
  }
  return b;
}

InfoScreenState with_image(InfoLayout layout) {
  InfoScreenState s;
  s.layout = layout;
  s.lines = {{"Saved", glm::vec3(1.0f)}};
  s.image.width = 2;
  s.image.height = 2;
  s.image.rgba.assign(16, 255);
  return s;
}

}  // namespace

TEST_CASE("the info screen draws at most three lines") {
  const EnvironmentLayout l;
  InfoScreenState s;
  for (int i = 0; i < 5; ++i) s.lines.push_back({"line " + std::to_string(i), glm::vec3(1.0f)});
  const InfoScreenGeometry g = build_info_screen(l, s);
  CHECK(g.lines_drawn == 3);
  CHECK(g.image_quad.empty());
  const Box text = bounds(g.text);
  CHECK(text.lo.x >= l.info_left_m);
  CHECK(text.hi.x <= l.info_right_m);
  CHECK(text.lo.y >= l.info_bottom_m);
  CHECK(text.hi.y <= l.info_top_m);
}

TEST_CASE("text too long for the board is cut and counted, never drawn outside") {
  const EnvironmentLayout l;
  InfoScreenState s;
  s.lines = {{std::string(200, 'W'), glm::vec3(1.0f)},
             {std::string(1000000, 'x'), glm::vec3(1.0f)}};
  const InfoScreenGeometry g = build_info_screen(l, s);  // a million characters: linear time
  CHECK(g.chars_cut > 100 + 999000);
  CHECK(bounds(g.text).hi.x <= l.info_right_m);
}

TEST_CASE("the image sits left, right or alone, and the text makes room for it") {
  const EnvironmentLayout l;
  const float mid = 0.5f * (l.info_left_m + l.info_right_m);
  const InfoScreenGeometry left = build_info_screen(l, with_image(InfoLayout::image_left));
  const InfoScreenGeometry right = build_info_screen(l, with_image(InfoLayout::image_right));
  const InfoScreenGeometry only = build_info_screen(l, with_image(InfoLayout::image_only));
  REQUIRE_FALSE(left.image_quad.empty());
  CHECK(bounds(left.image_quad).hi.x < mid);
  CHECK(bounds(left.text).lo.x > bounds(left.image_quad).hi.x);
  CHECK(bounds(right.image_quad).lo.x > mid);
  CHECK(bounds(right.text).hi.x < bounds(right.image_quad).lo.x);
  CHECK(only.text.empty());
  CHECK(bounds(only.image_quad).lo.x < mid);
  CHECK(bounds(only.image_quad).hi.x > mid);
  // An image layout without (consistent) image data falls back to text only.
  InfoScreenState broken = with_image(InfoLayout::image_left);
  broken.image = {};
  CHECK(build_info_screen(l, broken).image_quad.empty());
  broken.image.width = 100000;  // claims 40 GB, holds nothing: ignored, not allocated
  broken.image.height = 100000;
  CHECK(build_info_screen(l, broken).image_quad.empty());
  broken.image = with_image(InfoLayout::image_left).image;
  broken.image.rgba.pop_back();
  CHECK(build_info_screen(l, broken).image_quad.empty());
}

TEST_CASE("the fade-out lowers the alpha of text and image") {
  InfoScreenState s = with_image(InfoLayout::image_left);
  s.opacity = 0.25f;
  const InfoScreenGeometry g = build_info_screen({}, s);
  REQUIRE_FALSE(g.text.empty());
  CHECK(g.text.front().color.a == doctest::Approx(0.25f));
  CHECK(g.image_quad.front().color.a == doctest::Approx(0.25f));
}

TEST_CASE("tools stand on their shelf slot, and the selected one is enlarged") {
  const EnvironmentLayout l;
  ShelfTool t{"sculpt", ToolModel::cube, ShelfSide::right, 2, 0, false, {}};
  const glm::vec3 p = tool_position(l, t);
  CHECK(p.x == doctest::Approx(l.shelf_x_m));
  CHECK(p.z == doctest::Approx(l.shelf_front_z_m + 2 * l.slot_spacing_m));
  CHECK(p.y > l.shelf_top_m);
  const Box plain = bounds(build_tools(l, ToolShelfState{{t}}));
  t.selected = true;
  const Triangles selected_tris = build_tools(l, ToolShelfState{{t}});
  // The model without the glow plate (which lies on the shelf): its top is higher.
  const Box selected = bounds(selected_tris);
  CHECK(selected.hi.y - p.y ==
        doctest::Approx((plain.hi.y - p.y) * l.selected_scale).epsilon(0.01));
  // Highlighted (pointed at, not selected): a little larger and brighter, no plate.
  t.selected = false;
  t.highlighted = true;
  const Triangles highlighted_tris = build_tools(l, ToolShelfState{{t}});
  const Box highlighted = bounds(highlighted_tris);
  CHECK(highlighted.hi.y - p.y ==
        doctest::Approx((plain.hi.y - p.y) * l.highlighted_scale).epsilon(0.01));
  CHECK(highlighted.lo.y > selected.lo.y);  // no glow plate on the shelf board
  const Triangles plain_tris = build_tools(
      l, ToolShelfState{{ShelfTool{"sculpt", ToolModel::cube, ShelfSide::right, 2, 0, false, {}}}});
  REQUIRE(plain_tris.size() == highlighted_tris.size());
  CHECK(highlighted_tris.front().color.r > plain_tris.front().color.r);
  t.highlighted = false;
  t.side = ShelfSide::left;
  CHECK(tool_position(l, t).x == doctest::Approx(-l.shelf_x_m));
  // The same heights as the master picks at (room/tool_shelf.h): 1.07 m and 1.45 m.
  t.tier = 0;
  CHECK(tool_position(l, t).y == doctest::Approx(1.07f));
  t.tier = 1;
  CHECK(tool_position(l, t).y == doctest::Approx(1.45f));
  t.slot = 5;
  CHECK(tool_position(l, t).z == doctest::Approx(-1.05f + 5 * 0.45f));
  // A palette tool shows its colour.
  ShelfTool palette{"red", ToolModel::palette,      ShelfSide::left, 4, 1,
                    false, {0.9f, 0.1f, 0.1f, 1.0f}};
  const Triangles red = build_tools(l, ToolShelfState{{palette}});
  REQUIRE_FALSE(red.empty());
  CHECK(red.front().color.r == doctest::Approx(0.9f));
  CHECK(red.front().color.g == doctest::Approx(0.1f));
}

TEST_CASE("the gallery shows at most the last five thumbnails, in a row on the front wall") {
  const EnvironmentLayout l;
  const GalleryGeometry seven = build_gallery(l, 7);
  CHECK(seven.pictures.size() == 5);
  CHECK(build_gallery(l, 2).pictures.size() == 2);
  CHECK(build_gallery(l, 0).frames.empty());
  float last_x = -10.0f;
  for (const Triangles& p : seven.pictures) {
    const Box b = bounds(p);
    CHECK(b.lo.x > last_x);  // left to right, most recent first
    last_x = b.hi.x;
    CHECK(b.hi.y < l.info_bottom_m);
    CHECK(b.lo.z == doctest::Approx(l.info_z_m + 0.002f));
  }
}

TEST_CASE("the walkable floor covers exactly the room and faces up") {
  const EnvironmentLayout l;
  const Triangles floor = build_floor(l);
  const Box b = bounds(floor);
  CHECK(b.lo.x == doctest::Approx(-l.room_half_m));
  CHECK(b.hi.z == doctest::Approx(l.room_half_m));
  CHECK(b.hi.y == 0.0f);
  for (const Vertex& v : floor) CHECK(v.normal.y == doctest::Approx(1.0f));
  // The outdoor ground stays below the floor and outside the room.
  for (const Vertex& v : build_ground(l)) CHECK(v.position.y < 0.0f);
}

}  // namespace imc::render

namespace imc::render {

TEST_CASE("a long message wraps at blanks within the three lines; the rest is cut") {
  const EnvironmentLayout l;
  InfoScreenState s;
  std::string words;
  for (int i = 0; i < 12; ++i) words += "word" + std::to_string(i) + " ";
  s.lines = {{words, glm::vec3(1.0f, 0.0f, 0.0f)}};
  const InfoScreenGeometry g = build_info_screen(l, s);
  CHECK(g.lines_drawn >= 2);
  CHECK(g.chars_cut == 0);  // everything fits in three lines
  CHECK(bounds(g.text).hi.x <= l.info_right_m);
  // The wrapped lines: whole words, in order, the message's colour on each.
  const auto wrapped = wrap_info_lines(s.lines, 0.1f, text_width(words, 0.1f) * 0.5f, 3, nullptr);
  CHECK(wrapped.size() >= 2);
  std::string joined;
  for (const InfoLine& w : wrapped) {
    CHECK(w.color == glm::vec3(1.0f, 0.0f, 0.0f));
    CHECK(w.text.front() != ' ');
    CHECK(w.text.back() != ' ');
    joined += w.text + " ";
  }
  CHECK(joined == words);
  // A narrow board: more than three lines' worth is cut and counted, exactly.
  int cut = 0;
  float word = 0.0f;  // the widest word fits, a word and a blank and more does not
  for (const char* w : {"aaaa", "bbbb", "cccc", "dddd", "eeee"})
    word = std::max(word, text_width(w, 0.1f) * 1.01f);
  const auto three =
      wrap_info_lines({{"aaaa bbbb cccc dddd eeee", glm::vec3(1.0f)}}, 0.1f, word, 3, &cut);
  REQUIRE(three.size() == 3);
  CHECK(three[0].text == "aaaa");
  CHECK(three[1].text == "bbbb");
  CHECK(three[2].text == "cccc");
  CHECK(cut == 9);  // "dddd eeee"
  // A word longer than the width breaks inside it; two messages continue in order.
  const auto two = wrap_info_lines({{"abcdefghij", glm::vec3(1.0f)}, {"x", glm::vec3(0.5f)}}, 0.1f,
                                   text_width("abcde", 0.1f) * 1.001f, 3, nullptr);
  REQUIRE(two.size() == 3);
  CHECK(two[0].text == "abcde");
  CHECK(two[1].text == "fghij");
  CHECK(two[2].text == "x");
  CHECK(two[2].color == glm::vec3(0.5f));
}

}  // namespace imc::render
