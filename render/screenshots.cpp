#include "render/screenshots.h"

#include <algorithm>
#include <cmath>

#include "render/view_layout.h"

namespace imc::render {

namespace {
base::Error bad_size(std::string what) {
  return base::Error{base::ErrorKind::invalid_argument, "", {}, std::move(what)};
}
}  // namespace

base::Result<PixelSize> shot_size(const ScreenGeometry& screen, const ShotSize& size) {
  if (!(size.scale > 0.0f && size.scale <= 1.0f))
    return bad_size("scale must be in (0, 1], got " + std::to_string(size.scale));
  if (size.width_px < 0 || size.height_px < 0 || size.width_px > kMaxShotPixels ||
      size.height_px > kMaxShotPixels) {
    return bad_size("width and height must be 0.." + std::to_string(kMaxShotPixels) +
                    " pixels (0: from the screen), got " + std::to_string(size.width_px) + "x" +
                    std::to_string(size.height_px));
  }
  PixelSize out;
  const double aspect = double(screen.width_px) / double(screen.height_px);
  if (size.width_px > 0 && size.height_px > 0) {
    out.width_px = size.width_px;
    out.height_px = size.height_px;
  } else if (size.width_px > 0) {
    out.width_px = size.width_px;
    out.height_px = std::max(1, int(std::lround(double(size.width_px) / aspect)));
  } else if (size.height_px > 0) {
    out.height_px = size.height_px;
    out.width_px = std::max(1, int(std::lround(double(size.height_px) * aspect)));
  } else {
    out.width_px = std::max(1, int(std::lround(float(screen.width_px) * size.scale)));
    out.height_px = std::max(1, int(std::lround(float(screen.height_px) * size.scale)));
  }
  if (out.width_px > kMaxShotPixels || out.height_px > kMaxShotPixels) {
    return bad_size("shot of " + std::to_string(out.width_px) + "x" +
                    std::to_string(out.height_px) + " pixels is larger than " +
                    std::to_string(kMaxShotPixels) + " each way");
  }
  return out;
}

base::Result<Screenshots> render_views(Offscreen& offscreen, const config::Config& config,
                                       const std::vector<std::string>& views,
                                       const FrameInput& frame, const ShotSize& size) {
  Screenshots out;
  std::vector<std::string> names = views;
  if (names.empty()) {
    for (const config::ReplicaView& r : config.replicas)
      names.push_back(view_name(r.screen, r.eye));
  }
  for (const std::string& name : names) {
    auto v = named_view(config, name);
    if (!v) return v.error();
    ScreenGeometry s = v->screen;
    const auto px = shot_size(s, size);
    if (!px) return px.error();
    s.width_px = px->width_px;
    s.height_px = px->height_px;
    const glm::vec3 eye = eye_position(frame.view.head, v->eye, float(config.eye_separation_m));
    auto image = offscreen.render(s, eye, frame);
    if (!image) return std::move(image).error().within("view '" + name + "'");
    std::string stem = name;
    std::replace(stem.begin(), stem.end(), ':', '_');
    out.images.push_back({stem, std::move(image.value())});
  }
  return out;
}

base::Status write_screenshots(const Screenshots& shots, const std::string& dir) {
  for (const NamedImage& n : shots.images) {
    if (auto written = write_png(n.image, dir + "/" + n.name + ".png"); !written) return written;
  }
  return base::Ok{};
}

}  // namespace imc::render
