// Headless screenshots of DAVE views (imc-replay render CAPTURE --view SCREEN:EYE |
// --all): each configured view of one frame rendered offscreen from the head pose in
// frame.view, optionally scaled down, named "front_left" etc. Needs an Offscreen (its
// context, one thread). Not on the replicated path.
#pragma once

#include <string>
#include <vector>

#include "base/error.h"
#include "config/config.h"
#include "render/image.h"
#include "render/offscreen.h"
#include "render/view_renderer.h"

namespace imc::render {

struct NamedImage {
  std::string name;  // "front_left": also the PNG's file stem
  Image image;
};

struct Screenshots {
  std::vector<NamedImage> images;  // in the order of the views asked for
};

inline constexpr int kMaxShotPixels = 8192;  // each way; framebuffers beyond are refused

// The pixel size of each shot: `scale` (0, 1] times the screen's configured pixels,
// or an explicit width and/or height (> 0; one alone keeps the screen's aspect ratio).
struct ShotSize {
  float scale = 1.0f;
  int width_px = 0;
  int height_px = 0;
};
struct PixelSize {
  int width_px = 0;
  int height_px = 0;
};
// The size of one screen's shot, or an error ("scale must be in (0, 1], got 2", ...).
base::Result<PixelSize> shot_size(const ScreenGeometry& screen, const ShotSize& size);

// `views`: "SCREEN:EYE" names; empty means every replica's view in config order. The
// first failure is the error (unknown view, "view 'front:left': screen 'front': the eye
// is not in front of it", a size refused).
base::Result<Screenshots> render_views(Offscreen& offscreen, const config::Config& config,
                                       const std::vector<std::string>& views,
                                       const FrameInput& frame, const ShotSize& size);
inline base::Result<Screenshots> render_views(Offscreen& offscreen, const config::Config& config,
                                              const std::vector<std::string>& views,
                                              const FrameInput& frame, float scale = 1.0f) {
  return render_views(offscreen, config, views, frame, ShotSize{scale, 0, 0});
}

// Writes each image as DIR/NAME.png; the first error stops it.
base::Status write_screenshots(const Screenshots& shots, const std::string& dir);

}  // namespace imc::render
