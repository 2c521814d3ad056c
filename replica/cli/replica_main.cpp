// imc-replica: one screen and eye of the DAVE (DESIGN.md §8): connects to the master,
// validates and applies every command, reports STATUS, resyncs through snapshots, and on
// exit prints `final seq=<N> hash=<hex>` exactly as the master does (plus a JSON object
// of counters under --json). Built with GL (IMC_WITH_GL) and without --headless it shows
// its screen and eye in a window (replica_window.h); --headless renders nothing.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <memory>
#include <string>

#include "app/program.h"
#include "imc/version.h"
#include "protocol/net/session_key.h"
#include "replica/cli/follow.h"
#include "replica/corruption.h"
#include "replica/net/replica_link.h"
#if IMC_WITH_GL
#include "replica/gui/replica_window.h"
#endif

namespace {

using namespace imc;

std::string build_id() {
  return std::string("imc-") + IMC_VERSION_STRING + " " + __VERSION__;
}
constexpr int kExitRefused = 3;

struct Flags {
  app::CommonOptions common;
  bool headless = false;
  bool json = false;
  std::string master, corrupt_at, sync, screenshot, key_file;
  double window_scale = 0.0;
  bool eight_views = false;
  int protocol_version = protocol::kProtocolVersion;
  replica::net::ReplicaLinkOptions link;
  replica::cli::FollowFlags follow;
};

void add_flags(CLI::App& cli, Flags& f) {
  app::add_common_options(cli, f.common);
  cli.add_flag("--headless", f.headless, "no window: apply and report only");
  cli.add_option("--master", f.master, "the master's HOST:PORT (default: [network] master_listen)");
  cli.add_option(
      "--screen", f.link.screen,
      "which screen of the configuration this replica shows (required without --follow)");
  cli.add_option("--eye", f.link.eye, "left or right (required without --follow)")
      ->check(CLI::IsMember({"left", "right"}));
  cli.add_option("--exit-after", f.link.exit_after_s,
                 "stop after this many seconds (0: at SERVER_SHUTDOWN or a signal)")
      ->check(CLI::Range(0.0, 1e7));
  cli.add_option("--sync", f.sync,
                 "receive the UDP sync buffer on HOST:PORT, a multicast group is joined "
                 "(default: none)");
  cli.add_option("--key-file", f.key_file,
                 "the session key to prove to the master (default: [network] key_file)");
  cli.add_option("--sync-interface", f.link.sync_interface,
                 "with a multicast --sync: the IPv4 address of the interface to join on");
  cli.add_option("--screenshot", f.screenshot,
                 "write the window's last frame to this PNG at exit (not --headless)");
  cli.add_option("--window-scale", f.window_scale,
                 "window size as a share of the screen's pixels (default: [render] window_scale)")
      ->check(CLI::Range(0.01, 1.0));
  cli.add_flag("--eight-views", f.eight_views,
               "place the window as in the eight-window layout (right eyes beside the left)");
  cli.add_flag("--json", f.json, "print a JSON object with counters after the final line");
  cli.add_option("--follow", f.follow.url,
                 "follow the session log on NATS JetStream instead of a master: "
                 "nats://HOST:PORT[,...]/SESSION (headless; docs/nats.md)");
  auto* test = cli.add_option_group("test-only", "deliberate faults for the end-to-end tests");
  test->add_option(
      "--corrupt-at", f.corrupt_at,
      "SEQ:WHAT - corrupt the own state right after applying SEQ "
      "(vertex, colour, freelist, radius, far-vertex, edit-mode, drag, info, gallery)");
  test->add_flag("--corrupt-keyframe", f.follow.corrupt_keyframe,
                 "with --follow: flip a byte of the first keyframe read");
  test->add_option("--stall-at", f.link.stall_at_s,
                   "stop reading the master's socket at this many seconds ...");
  test->add_option("--stall-for", f.link.stall_for_s, "... for this many seconds")
      ->check(CLI::Range(0.0, 600.0));
  test->add_flag("--send-server-only", f.link.send_server_only,
                 "send a server-only command after WELCOME (once)");
  test->add_option("--protocol-version", f.protocol_version, "speak this protocol version in HELLO")
      ->check(CLI::Range(0, 65535));
  test->add_option("--receive-buffer", f.link.receive_buffer_bytes,
                   "SO_RCVBUF in bytes (0: the OS default)")
      ->check(CLI::Range(0, 1 << 26));
}

base::Error flag_error(std::string flag, std::string what) {
  return base::Error{base::ErrorKind::invalid_argument, std::move(flag), {}, std::move(what)};
}

// The flags that need the configuration or each other, onto the link's options.
base::Status finish_flags(Flags& f, const config::Config& config) {
#if !IMC_WITH_GL
  if (!f.headless) spdlog::info("imc-replica: this build renders nothing; running headless");
  if (!f.screenshot.empty())
    return flag_error("--screenshot", "this build renders nothing (built without GL)");
#else
  if (f.headless && !f.screenshot.empty())
    return flag_error("", "--screenshot needs the window (drop --headless)");
#endif
  if (!config.find_screen(f.link.screen))
    return flag_error("--screen", "no screen '" + f.link.screen + "' in the configuration");
  config::Endpoint master = config.master_listen;
  if (!f.master.empty()) {
    const auto parsed = config::parse_endpoint(f.master);
    if (!parsed) return flag_error("--master", "expected HOST:PORT, got '" + f.master + "'");
    master = *parsed;
  }
  f.link.master_host = master.host;
  f.link.master_port = master.port;
  if (const std::string& path = f.key_file.empty() ? config.key_file : f.key_file; !path.empty()) {
    auto key = protocol::net::load_session_key(path);
    if (!key) return std::move(key).error().within("--key-file");
    f.link.session_key = *key;
  }
  if (!f.sync.empty()) {
    const auto parsed = config::parse_endpoint(f.sync);
    if (!parsed) return flag_error("--sync", "expected HOST:PORT, got '" + f.sync + "'");
    f.link.sync_host = parsed->host;
    f.link.sync_port = parsed->port;
  }
  if (!f.corrupt_at.empty()) {
    auto parsed = replica::parse_corrupt_at(f.corrupt_at);
    if (!parsed) return std::move(parsed).error().set_context("--corrupt-at");
    f.link.corrupt_at = parsed.value();
  }
  f.link.policy.build_id = build_id();
  f.link.policy.protocol_version = static_cast<std::uint16_t>(f.protocol_version);
  return base::Ok{};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"imc-replica: one screen and eye: receive, validate, apply (DESIGN.md §5)"};
  Flags f;
  add_flags(cli, f);
  CLI11_PARSE(cli, argc, argv);
  if (!app::init_logging(f.common)) return 2;
  if (f.follow.url.empty() && (cli.count("--screen") == 0 || cli.count("--eye") == 0)) {
    std::fprintf(stderr, "%s is required\nRun with --help for more information.\n",
                 cli.count("--screen") == 0 ? "--screen" : "--eye");
    return 106;  // CLI11's RequiredError, as before
  }

  const auto config = app::load_config_or_report(f.common);
  if (!config) return 2;
  if (auto finished = finish_flags(f, *config); !finished) {
    std::fprintf(stderr, "imc-replica: %s\n", finished.error().message().c_str());
    return 2;
  }
#if IMC_WITH_GL
  std::unique_ptr<replica::gui::ReplicaWindow> window;
  if (!f.headless) {
    replica::gui::ReplicaWindowOptions wo;
    wo.screen = f.link.screen;
    wo.eye = f.link.eye == "right" ? config::Eye::right : config::Eye::left;
    wo.scale = static_cast<float>(f.window_scale > 0.0 ? f.window_scale : config->window_scale);
    wo.eight_views = f.eight_views;
    wo.screenshot = f.screenshot;
    auto created = replica::gui::ReplicaWindow::create(*config, wo);
    if (!created) {
      std::fprintf(stderr, "imc-replica: %s (use --headless to run without a window)\n",
                   created.error().message().c_str());
      return 2;
    }
    window = std::move(created.value());
    replica::gui::ReplicaWindow* w = window.get();
    f.link.on_frame = [w](const replica::Scene& scene, const protocol::SyncBuffer* sync,
                          bool last) { return w->show(scene, sync, last); };
    f.link.on_applied = [w](const replica::Scene& scene) { w->applied(scene); };
  }
#endif
  if (!f.follow.url.empty()) {
    f.follow.exit_after_s = f.link.exit_after_s;
    f.follow.json = f.json;
#if IMC_WITH_GL
    if (window) {
      replica::gui::ReplicaWindow* w = window.get();
      f.follow.on_frame = [w](const replica::Scene& scene, bool last) {
        return w->show(scene, nullptr, last);
      };
      f.follow.on_applied = [w](const replica::Scene& scene) { w->applied(scene); };
    }
#endif
    const int followed = replica::cli::follow_main(f.follow);
#if IMC_WITH_GL
    if (followed == 0 && window && !window->final_status()) {
      std::fprintf(stderr, "imc-replica: --screenshot: %s\n",
                   window->final_status().error().message().c_str());
      return 1;
    }
#endif
    return followed;
  }
  const auto ran = replica::net::run_replica_link(f.link);
  if (!ran) {
    std::fprintf(stderr, "imc-replica: %s\n", ran.error().message().c_str());
    return 1;
  }
  const replica::net::ReplicaLinkResult& r = ran.value();
  if (r.refused) {
    std::fprintf(stderr, "imc-replica: %s\n", r.refusal.c_str());
    return kExitRefused;
  }
#if IMC_WITH_GL
  if (window) {
    spdlog::info("imc-replica {}:{}: {}", f.link.screen, f.link.eye,
                 replica::gui::describe(window->stats()));
  }
#endif
  std::printf("%s\n", replica::net::final_line(r).c_str());
  if (f.json) std::printf("%s\n", replica::net::json_report(r, f.link.screen, f.link.eye).c_str());
  std::fflush(stdout);
#if IMC_WITH_GL
  if (window && !window->final_status()) {
    std::fprintf(stderr, "imc-replica: --screenshot: %s\n",
                 window->final_status().error().message().c_str());
    return 1;
  }
#endif
  return 0;
}
