// The master GUI's Objects page content (issue 14 item 1): one row per object of the
// master's Scene, by id, with its kind, faces, transform and whether it is the active
// one. A pure function of the Scene, so tests check it without a window; the page's
// Select button becomes the OBJECT select the grab tool sends (gui_commands.h).
// Not on the replicated path.
#pragma once

#include <string>
#include <vector>

#include "render/master_gui.h"
#include "replica/scene.h"

namespace imc::master::gui {

// "blob sphere", "blob imported", "landscape", "pipes".
std::string object_kind_text(const replica::CreationRecord& creation);

// The rows, by increasing id: "3  blob cube  1620 faces  at (0.45, 1.10, -0.30)
// rotation (0.97, 0.00, 0.26, 0.00)  scale 1.00" (metres; rotation w x y z).
std::vector<render::MasterGuiState::ObjectRow> object_rows(const replica::Scene& scene);

}  // namespace imc::master::gui
