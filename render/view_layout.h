// Which screen and eye a replica draws, the SCREEN:EYE names of imc-replay render
// --view, and the window layout of `scripts/launch full` (thesis Figure 3.2: left,
// front and right walls side by side with the floor under the front wall, so the
// undecorated windows join into one image; with eight views, the right eye's set to
// the right of the left eye's). Pure functions of the config. Not replicated.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "base/error.h"
#include "config/config.h"
#include "render/off_axis.h"

namespace imc::render {

struct ViewSpec {
  ScreenGeometry screen;
  config::Eye eye = config::Eye::left;
};

// The view of replica `replica_id` (config.replicas[replica_id]); errors name the
// replica: "replica 9: no such replica (8 configured)", "replica 0: no screen named 'x'".
base::Result<ViewSpec> replica_view(const config::Config& config, std::size_t replica_id);
// "front:left" -> that screen and eye; errors name the view ("view 'floor': expected
// SCREEN:EYE (e.g. front:left)").
base::Result<ViewSpec> named_view(const config::Config& config,
                                  const std::string& screen_colon_eye);
// "front:left" for a view.
std::string view_name(const std::string& screen, config::Eye eye);

struct WindowPlacement {
  std::string screen;
  config::Eye eye = config::Eye::left;
  int x = 0, y = 0, width = 0, height = 0;
};

// Windows of `scale` times each screen's pixels, starting at (origin_x, origin_y).
// Screens other than front/left/right/floor go in a row below.
std::vector<WindowPlacement> full_layout(const config::Config& config, float scale,
                                         bool eight_views, int origin_x = 0, int origin_y = 0);

}  // namespace imc::render
