// Look-and-point tool selection (master/tool_selection.h tool_pointed_at, MasterCore
// with ToolSelection::point): every model is met by a ray at it, the nearest of several
// on one ray wins, misses (between models, behind, beyond range, no direction) give
// nothing, the mesh in front hides a tool, and the trigger selects the lit model.
#include <doctest/doctest.h>

#include <cmath>

#include "master/master_core.h"
#include "master/tool_selection.h"

namespace imc::master {
namespace {

DVec3 sub(const DVec3& a, const DVec3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}

TEST_CASE("point: a ray from the room centre at each model meets that model") {
  const DVec3 eye{0.0, 1.6, 0.0};
  for (const room::ShelfTool& t : room::tool_shelf()) {
    const auto hit = tool_pointed_at(eye, sub(t.position, eye));
    REQUIRE(hit.has_value());
    CHECK(hit->id == t.id);
    const DVec3 d = sub(t.position, eye);
    const double centre = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    CHECK(hit->distance_m == doctest::Approx(centre - kToolPointRadiusM));
  }
  // Neighbours' spheres do not touch: no point of the room is in two of them.
  const auto tools = room::tool_shelf();
  for (std::size_t i = 0; i < tools.size(); ++i)
    for (std::size_t j = i + 1; j < tools.size(); ++j) {
      const DVec3 d = sub(tools[i].position, tools[j].position);
      CHECK(d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > 4 * kToolPointRadiusM * kToolPointRadiusM);
    }
}

TEST_CASE("point: along a shelf the nearest model wins; misses are nothing") {
  // Along the left main board from in front of slot 0: every slot is on the ray.
  const DVec3 front = room::tool_centre(room::ShelfSide::left, 0, 0);
  const DVec3 origin{front[0], front[1], front[2] - 0.5};
  const auto first = tool_pointed_at(origin, {0.0, 0.0, 1.0});
  REQUIRE(first.has_value());
  CHECK(first->id == room::ToolId::cursor_bigger);
  CHECK(first->distance_m == doctest::Approx(0.5 - kToolPointRadiusM));
  // Backwards from there: nothing behind the origin counts.
  CHECK_FALSE(tool_pointed_at(origin, {0.0, 0.0, -1.0}).has_value());
  // Between slots 0 and 1 (0.225 m from each centre, more than the radius).
  const DVec3 eye{0.0, 1.07, front[2] + 0.225};
  CHECK_FALSE(tool_pointed_at(eye, {-1.0, 0.0, 0.0}).has_value());
  // At the floor, at the ceiling, no direction.
  CHECK_FALSE(tool_pointed_at({0.0, 1.6, 0.0}, {0.0, -1.0, 0.0}).has_value());
  CHECK_FALSE(tool_pointed_at({0.0, 1.6, 0.0}, {0.0, 1.0, 0.0}).has_value());
  CHECK_FALSE(tool_pointed_at({0.0, 1.6, 0.0}, {0.0, 0.0, 0.0}).has_value());
  // Beyond the range: the shelf's first model 4.5 m away along the ray.
  const DVec3 far{front[0], front[1], front[2] - 4.5};
  CHECK_FALSE(tool_pointed_at(far, {0.0, 0.0, 1.0}).has_value());
  // Inside a model's sphere: that model at distance 0, whatever the direction.
  const auto inside = tool_pointed_at(front, {1.0, 0.0, 0.0});
  REQUIRE(inside.has_value());
  CHECK(inside->id == room::ToolId::cursor_bigger);
  CHECK(inside->distance_m == 0.0);
}

struct Frames {
  std::uint64_t t = 0;
  InputFrame at(DVec3 eyes, DVec3 hand, double trigger) {
    InputFrame f;
    f.timestamp_us = (t += 20000);
    f.glasses.position = eyes;
    f.joystick.position = hand;
    f.glasses_tracked = f.joystick_tracked = true;
    f.buttons.trigger = trigger;
    return f;
  }
};

template <class T>
int count(const std::vector<protocol::Command>& cs) {
  int n = 0;
  for (const auto& c : cs) n += std::holds_alternative<T>(c) ? 1 : 0;
  return n;
}

TEST_CASE("point: the model the eye line meets lights up and the trigger selects it") {
  MasterOptions o;
  o.tool_selection = ToolSelection::point;
  MasterCore m(o);
  m.start();
  Frames f;
  // Stand at the room centre, hand 40 cm towards the sphere tool on the right shelf.
  const DVec3 eyes{0.0, 1.6, 0.0};
  const DVec3 tool = room::tool(room::ToolId::blob_sphere).position;
  const DVec3 d = sub(tool, eyes);
  const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  const DVec3 hand{eyes[0] + 0.4 * d[0] / len, eyes[1] + 0.4 * d[1] / len,
                   eyes[2] + 0.4 * d[2] / len};
  auto lit = m.on_input(f.at(eyes, hand, 0.0));
  REQUIRE(count<protocol::ToolHighlight>(lit) == 1);
  CHECK(m.highlighted_tool() == room::ToolId::blob_sphere);
  auto chosen = m.on_input(f.at(eyes, hand, 1.0));
  CHECK(count<protocol::ToolSelect>(chosen) == 1);
  CHECK(m.scene().creation().kind == protocol::ModellerKind::blob);
  // Now the sphere stands between the user and the cone's shelf? Point at the left
  // wall's paint tool instead, through nothing: lit; then straight at the new sphere
  // (centre (0, 1.1, -0.3)) from behind it towards the front wall: the mesh hides
  // nothing there, no tool is met (the front wall has none).
  (void)m.on_input(f.at(eyes, hand, 0.0));
  const DVec3 paint = room::tool(room::ToolId::paint_mode).position;
  const DVec3 p = sub(paint, eyes);
  const double pl = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
  (void)m.on_input(
      f.at(eyes, {eyes[0] + 0.4 * p[0] / pl, eyes[1] + 0.4 * p[1] / pl, eyes[2] + 0.4 * p[2] / pl},
           0.0));
  CHECK(m.highlighted_tool() == room::ToolId::paint_mode);
  (void)m.on_input(f.at({0.0, 1.1, 1.0}, {0.0, 1.1, 0.6}, 0.0));
  CHECK_FALSE(m.highlighted_tool().has_value());
}

TEST_CASE("point: the mesh in front of a model hides it; touch mode ignores pointing") {
  // A sphere between the eyes and the grass colour on the left shelf's upper board
  // (above the default landscape, which would hide a lower tool).
  const DVec3 undo = room::tool(static_cast<room::ToolId>(15)).position;
  const DVec3 eyes{0.0, 1.1, undo[2]};
  const DVec3 hand{-0.2, 1.1 + (undo[1] - 1.1) * 0.2 / 1.35, undo[2]};
  auto run = [&](ToolSelection sel, bool sphere_in_way) {
    MasterOptions o;
    o.tool_selection = sel;
    MasterCore m(o);
    m.start();
    if (sphere_in_way) {
      protocol::Create c;
      c.kind = protocol::ModellerKind::blob;
      c.shape = protocol::BlobShape::sphere;
      c.centre = {-0.7f, static_cast<float>(1.1 + (undo[1] - 1.1) * 0.7 / 1.35),
                  static_cast<float>(undo[2])};
      c.size_m = 0.3f;
      REQUIRE(m.submit(c).ok());
    }
    Frames f;
    (void)m.on_input(f.at(eyes, hand, 0.0));
    return m.highlighted_tool();
  };
  CHECK(run(ToolSelection::point, false) == static_cast<room::ToolId>(15));
  CHECK_FALSE(run(ToolSelection::point, true).has_value());
  CHECK_FALSE(run(ToolSelection::touch, false).has_value());
}

TEST_CASE("point: the same pointing gives the same tool on every call") {
  const DVec3 eye{0.3, 1.5, 0.2};
  for (int i = 0; i < 200; ++i) {
    const double a = -1.0 + 0.01 * i;
    const DVec3 dir{a, -0.05, 0.3 * a};
    const auto x = tool_pointed_at(eye, dir);
    const auto y = tool_pointed_at(eye, dir);
    CHECK(x.has_value() == y.has_value());
    if (x && y) CHECK((x->id == y->id && x->distance_m == y->distance_m));
  }
}

}  // namespace
}  // namespace imc::master
