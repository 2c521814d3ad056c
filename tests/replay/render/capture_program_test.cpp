// The program itself: `imc-replay render CAPTURE --view SCREEN:EYE --out FILE.png` and
// `--all --out-dir DIR` write PNGs of the requested size that show a scene (not a blank
// image); bad views, unreadable captures and unwritable outputs fail with a clear
// message and exit status 2 before anything is rendered. Runs the binary the build
// made (IMC_REPLAY_EXE) under the test's display.
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>

#include <doctest/doctest.h>

#include "render/image.h"
#include "tests/render/gl_fixture.h"

namespace imc::render {
namespace {

struct Run {
  int status = -1;
  std::string output;  // stdout and stderr
};

Run run(const std::string& args, const std::string& prefix = "") {
  Run r;
  const std::string cmd = prefix + std::string(IMC_REPLAY_EXE) + " " + args + " 2>&1";
  std::FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), int(buf.size()), p)) r.output += buf.data();
  const int w = pclose(p);
  r.status = WIFEXITED(w) ? WEXITSTATUS(w) : -1;
  return r;
}

std::string capture(const std::string& name) {
  return std::string(IMC_SOURCE_DIR) + "/captures/" + name + ".capture";
}

// A scene, not a blank or single-colour image: many distinct colours, no colour on
// more than half the pixels.
void check_not_blank(const Image& im) {
  std::set<std::uint32_t> colours;
  std::map<std::uint32_t, int> count;
  int most = 0;
  for (int y = 0; y < im.height; ++y) {
    for (int x = 0; x < im.width; ++x) {
      const std::uint8_t* p = im.at(x, y);
      const std::uint32_t c =
          std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16;
      colours.insert(c);
      most = std::max(most, ++count[c]);
    }
  }
  CHECK(colours.size() > 500);
  CHECK(double(most) / double(im.width * im.height) < 0.5);
}

}  // namespace

TEST_CASE("imc-replay render --view --out writes a PNG of the requested size showing the scene") {
  const std::string out = test::output_dir() + "/program_blob_animal_front_left.png";
  std::filesystem::remove(out);
  const Run r =
      run("render " + capture("blob_animal") + " --view front:left --width 320 --out " + out);
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK(r.output.find("wrote " + out + " (320x240)") != std::string::npos);
  const auto loaded = read_png(out);
  REQUIRE_MESSAGE(loaded.ok(), loaded.error());
  const Image& png = loaded.value();
  CHECK(png.width == 320);
  CHECK(png.height == 240);  // the screen's 4:3
  check_not_blank(png);
}

TEST_CASE("imc-replay render --all --out-dir writes the eight views as front_left.png ...") {
  const std::string dir = test::output_dir() + "/program_all";
  std::filesystem::remove_all(dir);
  const Run r = run("render " + capture("landscape_paint") + " --all --scale 0.1 --out-dir " + dir);
  INFO(r.output);
  REQUIRE(r.status == 0);
  for (const char* n : {"front_left", "front_right", "left_left", "left_right", "right_left",
                        "right_right", "floor_left", "floor_right"}) {
    CAPTURE(n);
    const auto loaded = read_png(dir + "/" + n + ".png");
    REQUIRE_MESSAGE(loaded.ok(), loaded.error());
    const Image& png = loaded.value();
    CHECK(png.width == 140);  // 1400x1050 x 0.1
    CHECK(png.height == 105);
  }
}

TEST_CASE(
    "imc-replay render --config: another room, its projector resolution is the default size") {
  std::ifstream in(std::string(IMC_SOURCE_DIR) + "/config/default.toml");
  std::string toml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string from = "width_px = 1400\nheight_px = 1050";
  const std::size_t at = toml.find(from);  // the first screen: front
  REQUIRE(at != std::string::npos);
  toml.replace(at, from.size(), "width_px = 160\nheight_px = 100");
  const std::string cfg = test::output_dir() + "/program_small_front.toml";
  std::ofstream(cfg) << toml;
  const std::string out = test::output_dir() + "/program_small_front.png";
  const Run r = run("render " + capture("pipe_sketch") + " --view front:left --config " + cfg +
                    " --out " + out);
  INFO(r.output);
  REQUIRE(r.status == 0);
  const auto loaded = read_png(out);
  REQUIRE_MESSAGE(loaded.ok(), loaded.error());
  const Image& png = loaded.value();
  CHECK(png.width == 160);
  CHECK(png.height == 100);
  // The global option works too, and a missing file is named.
  const Run missing = run("--config /nonexistent/room.toml render " + capture("pipe_sketch") +
                          " --view front:left --out " + out);
  CHECK(missing.status == 2);
  CHECK(missing.output == "[imc-replay] [error] /nonexistent/room.toml: cannot open file\n");
}

TEST_CASE("imc-replay render of a damaged capture draws its intact part and exits 3") {
  const std::string whole = capture("blob_animal");
  const std::string cut = test::output_dir() + "/program_truncated.capture";
  {
    std::ifstream in(whole, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    REQUIRE(bytes.size() > 1000);
    std::ofstream(cut, std::ios::binary)
        .write(bytes.data(), std::streamsize(bytes.size() * 6 / 10));
  }
  const std::string out = test::output_dir() + "/program_truncated.png";
  std::filesystem::remove(out);
  const Run r = run("render " + cut + " --view front:left --width 200 --out " + out);
  INFO(r.output);
  CHECK(r.status == 3);
  CHECK(r.output.find("[imc-replay] [error] " + cut + ": ") != std::string::npos);
  CHECK(r.output.find("(replaying the ") != std::string::npos);
  const auto loaded = read_png(out);
  REQUIRE_MESSAGE(loaded.ok(), loaded.error());
  const Image& png = loaded.value();
  CHECK(png.width == 200);
  check_not_blank(png);
}

TEST_CASE("imc-replay render names bad views, unreadable captures and unwritable outputs") {
  const std::string out = test::output_dir() + "/program_bad.png";
  SUBCASE("an eye that does not exist") {
    const Run r = run("render " + capture("pipe_sketch") + " --view front:up --out " + out);
    CHECK(r.status == 2);
    CHECK(
        r.output ==
        "[imc-replay] [error] render: view 'front:up': eye must be 'left' or 'right', got 'up'\n");
  }
  SUBCASE("a screen that does not exist") {
    const Run r = run("render " + capture("pipe_sketch") + " --view ceiling:left --out " + out);
    CHECK(r.status == 2);
    CHECK(r.output ==
          "[imc-replay] [error] render: view 'ceiling:left': no screen named 'ceiling'\n");
  }
  SUBCASE("a capture that cannot be read") {
    const Run r = run("render /nonexistent/none.capture --view front:left --out " + out);
    CHECK(r.status == 2);
    CHECK(r.output ==
          "[imc-replay] [error] /nonexistent/none.capture: cannot open: No such file or "
          "directory\n");
  }
  SUBCASE("a file that is not a capture") {
    const Run r = run("render " + std::string(IMC_SOURCE_DIR) +
                      "/captures/README.md --view front:left --out " + out);
    CHECK(r.status == 2);
    CHECK(r.output == "[imc-replay] [error] " + std::string(IMC_SOURCE_DIR) +
                          "/captures/README.md: capture at offset 0: magic: expected \"IMC-CAPT\", "
                          "got \"# Bundle\"\n");
  }
  SUBCASE("an output folder that does not exist") {
    const Run r =
        run("render " + capture("pipe_sketch") + " --view front:left --out /nonexistent/x.png");
    CHECK(r.status == 2);
    CHECK(r.output ==
          "[imc-replay] [error] /nonexistent/x.png: cannot write: no directory '/nonexistent'\n");
  }
  SUBCASE("an output that is a folder") {
    const Run r =
        run("render " + capture("pipe_sketch") + " --view front:left --out " + test::output_dir());
    CHECK(r.status == 2);
    CHECK(r.output ==
          "[imc-replay] [error] " + test::output_dir() + ": cannot write: it is a directory\n");
  }
  SUBCASE("--view and --all together, or neither") {
    CHECK(run("render " + capture("pipe_sketch") + " --out " + out).status == 2);
    const Run r =
        run("render " + capture("pipe_sketch") + " --all --view front:left --out-dir /tmp");
    CHECK(r.status == 2);
    CHECK(r.output ==
          "[imc-replay] [error] render: give either --view SCREEN:EYE (repeatable) or --all\n");
  }
  SUBCASE("--at past the end of the capture") {
    const Run r =
        run("render " + capture("pipe_sketch") + " --view front:left --at 999999 --out " + out);
    CHECK(r.status == 2);
    CHECK(r.output == "[imc-replay] [error] " + capture("pipe_sketch") +
                          ": --at 999999: the capture's last command is seq 782\n");
  }
  SUBCASE("a size beyond what a framebuffer takes") {
    const Run r =
        run("render " + capture("pipe_sketch") + " --view front:left --width 9000 --out " + out);
    CHECK(r.status == 2);
    CHECK(r.output ==
          "[imc-replay] [error] render: width and height must be 0..8192 pixels (0: from the "
          "screen), got 9000x0\n");
  }
  SUBCASE("no display for the OpenGL context") {
    const Run r = run("render " + capture("pipe_sketch") + " --view front:left --out " + out,
                      "env -u DISPLAY -u WAYLAND_DISPLAY ");
    CHECK(r.status == 2);
    CHECK(r.output.find("[imc-replay] [error] render: no offscreen OpenGL 3.3 context: GLFW: ") !=
          std::string::npos);
  }
  CHECK_FALSE(std::filesystem::exists(out));
}

}  // namespace imc::render
