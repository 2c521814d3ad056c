#include "render/view_layout.h"

#include <algorithm>
#include <cmath>

namespace imc::render {

namespace {
base::Error bad_view(const std::string& where, std::string what) {
  return base::Error{base::ErrorKind::bad_value, where, {}, std::move(what)};
}

base::Result<ViewSpec> lookup(const config::Config& c, const std::string& screen, config::Eye eye,
                              const std::string& where) {
  const config::Screen* s = c.find_screen(screen);
  if (s == nullptr) return bad_view(where, "no screen named '" + screen + "'");
  auto g = screen_from_config(*s);
  if (!g) return std::move(g).error().within(where);
  return ViewSpec{std::move(g.value()), eye};
}
}  // namespace

std::string view_name(const std::string& screen, config::Eye eye) {
  return screen + (eye == config::Eye::left ? ":left" : ":right");
}

base::Result<ViewSpec> replica_view(const config::Config& c, std::size_t id) {
  const std::string where = "replica " + std::to_string(id);
  if (id >= c.replicas.size()) {
    return bad_view(where,
                    "no such replica (" + std::to_string(c.replicas.size()) + " configured)");
  }
  return lookup(c, c.replicas[id].screen, c.replicas[id].eye, where);
}

base::Result<ViewSpec> named_view(const config::Config& c, const std::string& text) {
  const std::string where = "view '" + text + "'";
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos) return bad_view(where, "expected SCREEN:EYE (e.g. front:left)");
  const std::string eye = text.substr(colon + 1);
  if (eye != "left" && eye != "right")
    return bad_view(where, "eye must be 'left' or 'right', got '" + eye + "'");
  return lookup(c, text.substr(0, colon), eye == "left" ? config::Eye::left : config::Eye::right,
                where);
}

std::vector<WindowPlacement> full_layout(const config::Config& c, float scale, bool eight_views,
                                         int ox, int oy) {
  std::vector<WindowPlacement> out;
  auto size = [&](const config::Screen& s) {
    return std::pair<int, int>(std::max(1, int(std::lround(float(s.width_px) * scale))),
                               std::max(1, int(std::lround(float(s.height_px) * scale))));
  };
  // Cell sizes from the front wall (the others are placed around it).
  const config::Screen* front = c.find_screen("front");
  const auto [fw, fh] =
      front != nullptr ? size(*front) : std::pair<int, int>(int(1400 * scale), int(1050 * scale));
  int extra_x = 0;
  const int set_width = 3 * fw;
  for (config::Eye eye : {config::Eye::left, config::Eye::right}) {
    if (eye == config::Eye::right && !eight_views) break;
    const int base_x = ox + (eye == config::Eye::right ? set_width : 0);
    for (const config::Screen& s : c.screens) {
      const auto [w, h] = size(s);
      WindowPlacement p{s.name, eye, 0, 0, w, h};
      if (s.name == "left")
        p.x = base_x, p.y = oy;
      else if (s.name == "front")
        p.x = base_x + fw, p.y = oy;
      else if (s.name == "right")
        p.x = base_x + 2 * fw, p.y = oy;
      else if (s.name == "floor")
        p.x = base_x + fw, p.y = oy + fh;
      else {
        p.x = ox + extra_x;
        p.y = oy + 2 * fh + (eye == config::Eye::right ? h : 0);
        if (eye == config::Eye::left || !eight_views) extra_x += w;
      }
      out.push_back(p);
    }
  }
  return out;
}

}  // namespace imc::render
