#include "render/screenshots.h"

#include <algorithm>
#include <cmath>

#include "render/view_layout.h"

namespace imc::render {

Screenshots render_views(Offscreen& offscreen, const config::Config& config, const std::vector<std::string>& views,
                         const FrameInput& frame, float scale) {
  Screenshots out;
  if (!(scale > 0.0f && scale <= 1.0f)) {
    out.error = "scale must be in (0, 1], got " + std::to_string(scale);
    return out;
  }
  std::vector<std::string> names = views;
  if (names.empty()) {
    for (const config::ReplicaView& r : config.replicas) names.push_back(view_name(r.screen, r.eye));
  }
  for (const std::string& name : names) {
    ViewLookup v = named_view(config, name);
    if (!v.value) {
      out.error = v.error;
      return out;
    }
    ScreenGeometry s = v.value->screen;
    s.width_px = std::max(1, int(std::lround(float(s.width_px) * scale)));
    s.height_px = std::max(1, int(std::lround(float(s.height_px) * scale)));
    const glm::vec3 eye = eye_position(frame.view.head, v.value->eye, float(config.eye_separation_m));
    Offscreen::Rendered r = offscreen.render(s, eye, frame);
    if (!r.error.empty()) {
      out.error = "view '" + name + "': " + r.error;
      return out;
    }
    std::string stem = name;
    std::replace(stem.begin(), stem.end(), ':', '_');
    out.images.push_back({stem, std::move(r.image)});
  }
  return out;
}

std::string write_screenshots(const Screenshots& shots, const std::string& dir) {
  for (const NamedImage& n : shots.images) {
    const std::string err = write_png(n.image, dir + "/" + n.name + ".png");
    if (!err.empty()) return err;
  }
  return {};
}

}  // namespace imc::render
