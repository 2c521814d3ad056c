// Thumbnails next to saved meshes: named after the file, the mesh framed in the middle.
#include "render/mesh_thumbnail.h"

#include <doctest/doctest.h>

#include "gl_fixture.h"
#include "mesh_test_mesh.h"
#include "render/thumbnail.h"

namespace imc::render {

TEST_CASE("the thumbnail lies next to the saved file") {
  CHECK(thumbnail_path("out/blob.ply") == "out/blob.png");
  CHECK(thumbnail_path("blob") == "blob.png");
  CHECK(thumbnail_path(".ply") == ".ply.png");
}

TEST_CASE("a thumbnail shows the whole mesh centred on the background") {
  Offscreen& o = test::offscreen();
  const mesh::Mesh m = test::grid_mesh(8, 0.5f, [](float x, float) { return 2.0f + 0.3f * x; });
  const Bounds b = mesh_bounds(m);
  CHECK(b.lo.x == doctest::Approx(-0.5f));
  CHECK(b.hi.y == doctest::Approx(2.15f));
  const std::string path = test::output_dir() + "/thumb.ply";
  const auto written = write_mesh_thumbnail(o, m, path, 128);
  REQUIRE_MESSAGE(written.ok(), written.error());
  const auto loaded = read_png(test::output_dir() + "/thumb.png");
  REQUIRE_MESSAGE(loaded.ok(), loaded.error());
  const Image& png = loaded.value();
  CHECK(png.width == 128);
  CHECK(png.height == 128);
  auto background = [&](int x, int y) {
    const std::uint8_t* p = png.at(x, y);
    return p[0] == 20 && p[1] == 20 && p[2] == 26;
  };
  CHECK_FALSE(background(64, 64));
  CHECK(background(1, 1));
  CHECK(background(126, 126));
  // No part of the mesh touches the border: the whole mesh is inside.
  int border_mesh = 0;
  for (int i = 0; i < 128; ++i) {
    border_mesh += background(i, 0) ? 0 : 1;
    border_mesh += background(i, 127) ? 0 : 1;
    border_mesh += background(0, i) ? 0 : 1;
    border_mesh += background(127, i) ? 0 : 1;
  }
  CHECK(border_mesh == 0);
}

TEST_CASE("an empty mesh gets no thumbnail and a reason") {
  mesh::Mesh empty;
  CHECK(write_mesh_thumbnail(test::offscreen(), empty, "x.ply").error().message() ==
        "x.ply: the mesh has no vertices, no thumbnail");
}

}  // namespace imc::render
