#include "render/view_layout.h"

#include <algorithm>
#include <cmath>

namespace imc::render {

namespace {
ViewLookup lookup(const config::Config& c, const std::string& screen, config::Eye eye,
                  const std::string& where) {
  ViewLookup out;
  const config::Screen* s = c.find_screen(screen);
  if (s == nullptr) {
    out.error = where + ": no screen named '" + screen + "'";
    return out;
  }
  ScreenResult g = screen_from_config(*s);
  if (!g.value) {
    out.error = where + ": " + g.error;
    return out;
  }
  out.value = ViewSpec{*g.value, eye};
  return out;
}
}  // namespace

std::string view_name(const std::string& screen, config::Eye eye) {
  return screen + (eye == config::Eye::left ? ":left" : ":right");
}

ViewLookup replica_view(const config::Config& c, std::size_t id) {
  const std::string where = "replica " + std::to_string(id);
  if (id >= c.replicas.size()) {
    ViewLookup out;
    out.error = where + ": no such replica (" + std::to_string(c.replicas.size()) + " configured)";
    return out;
  }
  return lookup(c, c.replicas[id].screen, c.replicas[id].eye, where);
}

ViewLookup named_view(const config::Config& c, const std::string& text) {
  const std::string where = "view '" + text + "'";
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos) {
    ViewLookup out;
    out.error = where + ": expected SCREEN:EYE (e.g. front:left)";
    return out;
  }
  const std::string eye = text.substr(colon + 1);
  if (eye != "left" && eye != "right") {
    ViewLookup out;
    out.error = where + ": eye must be 'left' or 'right', got '" + eye + "'";
    return out;
  }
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
