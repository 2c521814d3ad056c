// imc-viewer: one desktop window following a session on NATS JetStream (docs/nats.md):
// the follower of imc-replica --follow (every command checked, divergences resolved
// from the stream) drawn from a free camera (viewer/viewer_window.h for the keys).
// Prints the same `final seq=N hash=0x...` line at SERVER_SHUTDOWN or --exit-after.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <string>

#include "app/program.h"
#include "publish/follower.h"
#include "viewer/viewer_window.h"

namespace {

using namespace imc;

struct Flags {
  app::CommonOptions common;
  std::string follow, screenshot;
  double exit_after_s = 0.0;
  int width = 1280, height = 800;
  bool json = false;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"imc-viewer: follow a session on NATS JetStream in a window with a free camera"};
  Flags f;
  app::add_common_options(cli, f.common);
  cli.add_option("--follow", f.follow, "the session: nats://HOST:PORT[,...]/SESSION")->required();
  cli.add_option("--exit-after", f.exit_after_s, "stop after this many seconds (0: at shutdown)");
  cli.add_option("--width", f.width, "window width in pixels")->check(CLI::Range(64, 8192));
  cli.add_option("--height", f.height, "window height in pixels")->check(CLI::Range(64, 8192));
  cli.add_option("--screenshot", f.screenshot, "write the last frame to this PNG");
  cli.add_flag("--json", f.json, "print a JSON object with counters after the final line");
  CLI11_PARSE(cli, argc, argv);
  if (!app::init_logging(f.common)) return 2;
  const auto config = app::load_config_or_report(f.common);
  if (!config) return 2;
  auto target = publish::parse_nats_url(f.follow);
  if (!target || target->session.empty()) {
    std::fprintf(
        stderr, "imc-viewer: --follow: %s\n",
        target ? "name the session: nats://HOST:PORT/SESSION" : target.error().message().c_str());
    return 2;
  }
  viewer::ViewerOptions vo;
  vo.width = f.width;
  vo.height = f.height;
  vo.screenshot = f.screenshot;
  auto window = viewer::ViewerWindow::create(*config, vo);
  if (!window) {
    std::fprintf(stderr, "imc-viewer: %s\n", window.error().message().c_str());
    return 2;
  }
  viewer::ViewerWindow* w = window.value().get();
  publish::FollowOptions o;
  o.servers = target->servers;
  o.names = publish::stream_names(target->session).value();
  o.exit_after_s = f.exit_after_s;
  o.on_frame = [w](const replica::Scene& scene, bool last) { return w->show(scene, last); };
  o.on_applied = [w](const replica::Scene& scene) { w->applied(scene); };
  const auto ran = publish::run_follow(o);
  if (!ran) {
    std::fprintf(stderr, "imc-viewer: %s\n", ran.error().message().c_str());
    return 1;
  }
  std::printf("%s\n", publish::final_line(ran.value()).c_str());
  if (f.json) std::printf("%s\n", publish::json_report(ran.value()).c_str());
  std::fflush(stdout);
  if (!w->final_status()) {
    std::fprintf(stderr, "imc-viewer: --screenshot: %s\n",
                 w->final_status().error().message().c_str());
    return 1;
  }
  return 0;
}
