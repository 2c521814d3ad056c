// imc-replay render's checks before anything is read or drawn (check_render_options,
// check_views): each bad command line with its exact message.
#include <doctest/doctest.h>

#include <filesystem>
#include <string>

#include "config/config.h"
#include "replay/render/render_command.h"

namespace imc::replay::render {
namespace {

std::string refused(const RenderCommandOptions& o) {
  const base::Status s = check_render_options(o);
  return s ? "" : s.error().message();
}

RenderCommandOptions one_view(const std::string& out) {
  RenderCommandOptions o;
  o.views = {"front:left"};
  o.out_path = out;
  return o;
}

}  // namespace

TEST_CASE("render options: one of --view and --all, with the output each needs") {
  RenderCommandOptions none;
  CHECK(refused(none) == "render: give either --view SCREEN:EYE (repeatable) or --all");
  RenderCommandOptions both = one_view("a.png");
  both.all = true;
  CHECK(refused(both) == "render: give either --view SCREEN:EYE (repeatable) or --all");
  CHECK(refused(one_view("")) == "render: --view needs --out FILE.png");
  RenderCommandOptions all;
  all.all = true;
  CHECK(refused(all) == "render: --all and several --view need --out-dir DIR");
  all.out_path = std::string("a.png");
  all.out_dir = std::string("x");
  CHECK(refused(all) == "render: --out takes one view; use --out-dir DIR for several");
}

TEST_CASE("render options: the output place must be writable before the replay") {
  CHECK(refused(one_view("/nonexistent/dir/a.png")) ==
        "/nonexistent/dir/a.png: cannot write: no directory '/nonexistent/dir'");
  const std::string dir = (std::filesystem::path(IMC_BINARY_DIR) / "tests").string();
  CHECK(refused(one_view(dir)) == dir + ": cannot write: it is a directory");
  CHECK(refused(one_view(dir + "/a.png")).empty());
  RenderCommandOptions all;
  all.all = true;
  all.out_dir = dir + "/render_options_out";
  std::filesystem::remove_all(all.out_dir);
  CHECK(refused(all).empty());
  CHECK(std::filesystem::is_directory(all.out_dir));  // created
}

TEST_CASE("render options: views and sizes are checked against the room") {
  auto room = config::load_file(std::string(IMC_SOURCE_DIR) + "/config/default.toml");
  REQUIRE(room.ok());
  RenderCommandOptions o = one_view("a.png");
  CHECK(check_views(room.value(), o).ok());
  o.views = {"front:left", "front:up"};
  CHECK(check_views(room.value(), o).error().message() ==
        "render: view 'front:up': eye must be 'left' or 'right', got 'up'");
  o.views = {"ceiling:left"};
  CHECK(check_views(room.value(), o).error().message() ==
        "render: view 'ceiling:left': no screen named 'ceiling'");
}

}  // namespace imc::replay::render
