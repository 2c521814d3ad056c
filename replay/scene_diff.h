// Names the elements in which two Scenes differ (vertex positions and colours, element
// counts and free lists, the first differing byte of the canonical encoding), for the
// divergence report of imc-replay run. Pure, single-threaded; reads replicated state.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "replica/scene.h"

namespace imc::replay {

// At most `limit` lines, e.g. "vertex 17 position: expected (0.1,1.2,0.3) found (0.1,1.2,0.31)".
[[nodiscard]] std::vector<std::string> scene_differences(const replica::Scene& expected,
                                                         const replica::Scene& found,
                                                         std::size_t limit = 8);

}  // namespace imc::replay
