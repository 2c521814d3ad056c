// The replica window's frame statistics as imc-replica logs them at exit.
#include <doctest/doctest.h>

#include "replica/gui/replica_window.h"

using namespace imc::replica::gui;

TEST_CASE("replica window: the statistics line") {
  ReplicaWindowStats s;
  CHECK(describe(s) ==
        "0 frames, mean 0.00 ms, max 0.00 ms per frame; 0 mesh rebuilds, 0 faces changed");
  s.frames = 120;
  s.total_frame_ms = 510.0;
  s.max_frame_ms = 31.0;
  s.mesh_rebuilds = 3;
  s.faces_changed = 96;
  CHECK(describe(s) ==
        "120 frames, mean 4.25 ms, max 31.00 ms per frame; 3 mesh rebuilds, 96 faces changed");
}
