// Headless screenshots of DAVE views (imc-replay render CAPTURE --view SCREEN:EYE |
// --all): each configured view of one frame rendered offscreen from the head pose in
// frame.view, optionally scaled down, named "front_left" etc. Needs an Offscreen (its
// context, one thread). Not on the replicated path.
#pragma once

#include <string>
#include <vector>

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
  std::vector<NamedImage> images;
  std::string error;  // the first failure (unknown view, eye behind a screen, ...); images so far kept
};

// `views`: "SCREEN:EYE" names; empty means every replica's view in config order.
// `scale` (0, 1] multiplies each screen's pixels.
Screenshots render_views(Offscreen& offscreen, const config::Config& config, const std::vector<std::string>& views,
                         const FrameInput& frame, float scale = 1.0f);

// Writes each image as DIR/NAME.png; "" or the first error.
std::string write_screenshots(const Screenshots& shots, const std::string& dir);

}  // namespace imc::render
