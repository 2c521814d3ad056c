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
#include "protocol/bytes.h"
#include "replica/net/replica_link.h"
#if IMC_WITH_GL
#include "replica/gui/replica_window.h"
#endif

namespace {
std::string build_id() {
  return std::string("imc-") + IMC_VERSION_STRING + " " + __VERSION__;
}
constexpr int kExitRefused = 3;
}  // namespace

int main(int argc, char** argv) {
  using namespace imc;
  CLI::App cli{"imc-replica: one screen and eye: receive, validate, apply (DESIGN.md §5)"};
  app::CommonOptions common;
  bool headless = false;
  bool json = false;
  std::string master, corrupt_at, sync, screenshot;
  double window_scale = 0.0;
  bool eight_views = false;
  int protocol_version = protocol::kProtocolVersion;
  replica::net::ReplicaLinkOptions o;
  app::add_common_options(cli, common);
  cli.add_flag("--headless", headless, "no window: apply and report only");
  cli.add_option("--master", master, "the master's HOST:PORT (default: [network] master_listen)");
  cli.add_option("--screen", o.screen, "which screen of the configuration this replica shows")
      ->required();
  cli.add_option("--eye", o.eye, "left or right")
      ->required()
      ->check(CLI::IsMember({"left", "right"}));
  cli.add_option("--exit-after", o.exit_after_s,
                 "stop after this many seconds (0: at SERVER_SHUTDOWN or a signal)")
      ->check(CLI::Range(0.0, 1e7));
  cli.add_option("--sync", sync, "receive the UDP sync buffer on HOST:PORT (default: none)");
  cli.add_option("--screenshot", screenshot,
                 "write the window's last frame to this PNG at exit (not --headless)");
  cli.add_option("--window-scale", window_scale,
                 "window size as a share of the screen's pixels (default: [render] window_scale)")
      ->check(CLI::Range(0.01, 1.0));
  cli.add_flag("--eight-views", eight_views,
               "place the window as in the eight-window layout (right eyes beside the left)");
  cli.add_flag("--json", json, "print a JSON object with counters after the final line");
  auto* test = cli.add_option_group("test-only", "deliberate faults for the end-to-end tests");
  test->add_option(
      "--corrupt-at", corrupt_at,
      "SEQ:WHAT - corrupt the own state right after applying SEQ "
      "(vertex, colour, freelist, radius, far-vertex, edit-mode, drag, info, gallery)");
  test->add_option("--stall-at", o.stall_at_s,
                   "stop reading the master's socket at this many seconds ...");
  test->add_option("--stall-for", o.stall_for_s, "... for this many seconds")
      ->check(CLI::Range(0.0, 600.0));
  test->add_flag("--send-server-only", o.send_server_only,
                 "send a server-only command after WELCOME (once)");
  test->add_option("--protocol-version", protocol_version, "speak this protocol version in HELLO")
      ->check(CLI::Range(0, 65535));
  test->add_option("--receive-buffer", o.receive_buffer_bytes,
                   "SO_RCVBUF in bytes (0: the OS default)")
      ->check(CLI::Range(0, 1 << 26));
  CLI11_PARSE(cli, argc, argv);
  if (!app::init_logging(common)) return 2;
  const auto config = app::load_config_or_report(common);
  if (!config) return 2;
#if !IMC_WITH_GL
  if (!headless) spdlog::info("imc-replica: this build renders nothing; running headless");
  if (!screenshot.empty()) {
    std::fprintf(stderr,
                 "imc-replica: --screenshot: this build renders nothing (built without GL)\n");
    return 2;
  }
#else
  if (headless && !screenshot.empty()) {
    std::fprintf(stderr, "imc-replica: --screenshot needs the window (drop --headless)\n");
    return 2;
  }
#endif
  if (!config->find_screen(o.screen)) {
    std::fprintf(stderr, "imc-replica: --screen: no screen '%s' in the configuration\n",
                 o.screen.c_str());
    return 2;
  }
  config::Endpoint ep = config->master_listen;
  if (!master.empty()) {
    const auto parsed = config::parse_endpoint(master);
    if (!parsed) {
      std::fprintf(stderr, "imc-replica: --master: expected HOST:PORT, got '%s'\n", master.c_str());
      return 2;
    }
    ep = *parsed;
  }
  o.master_host = ep.host;
  o.master_port = ep.port;
  if (!sync.empty()) {
    const auto parsed = config::parse_endpoint(sync);
    if (!parsed) {
      std::fprintf(stderr, "imc-replica: --sync: expected HOST:PORT, got '%s'\n", sync.c_str());
      return 2;
    }
    o.sync_host = parsed->host;
    o.sync_port = parsed->port;
  }
  if (!corrupt_at.empty()) {
    auto parsed = replica::parse_corrupt_at(corrupt_at);
    if (!parsed) {
      std::fprintf(stderr, "imc-replica: --%s\n", parsed.error().message().c_str());
      return 2;
    }
    o.corrupt_at = parsed.value();
  }
  o.policy.build_id = build_id();
  o.policy.protocol_version = static_cast<std::uint16_t>(protocol_version);

#if IMC_WITH_GL
  std::unique_ptr<replica::gui::ReplicaWindow> window;
  base::Status screenshot_written = base::Ok{};
  if (!headless) {
    replica::gui::ReplicaWindowOptions wo;
    wo.screen = o.screen;
    wo.eye = o.eye == "right" ? config::Eye::right : config::Eye::left;
    wo.scale = static_cast<float>(window_scale > 0.0 ? window_scale : config->window_scale);
    wo.eight_views = eight_views;
    wo.screenshot = screenshot;
    auto created = replica::gui::ReplicaWindow::create(*config, wo);
    if (!created) {
      std::fprintf(stderr, "imc-replica: %s (use --headless to run without a window)\n",
                   created.error().message().c_str());
      return 2;
    }
    window = std::move(created.value());
    o.on_frame = [&](const replica::Scene& scene, const protocol::SyncBuffer* sync, bool last) {
      if (!last) return window->frame(scene, sync);
      screenshot_written = window->finish(scene, sync);
      return false;
    };
    o.on_applied = [&](const replica::Scene& scene) { window->applied(scene); };
  }
#endif
  auto ran = replica::net::run_replica_link(o);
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
    const auto& ws = window->stats();
    spdlog::info(
        "imc-replica {}:{}: {} frames, mean {:.2f} ms, max {:.2f} ms per frame; {} mesh rebuilds, "
        "{} faces changed",
        o.screen, o.eye, ws.frames, ws.frames ? ws.total_frame_ms / double(ws.frames) : 0.0,
        ws.max_frame_ms, ws.mesh_rebuilds, ws.faces_changed);
  }
#endif
  std::printf("final seq=%llu hash=%s\n", static_cast<unsigned long long>(r.seq),
              protocol::hex64(r.hash).c_str());
  if (json) {
    const auto& c = r.counters;
    std::printf(
        "{\"seq\":%llu,\"hash\":\"%s\",\"screen\":\"%s\",\"eye\":\"%s\",\"applied\":%llu,"
        "\"rejected\":%llu,"
        "\"resyncs\":%llu,\"snapshot_failures\":%llu,\"discarded\":%llu,\"stream_errors\":%llu,"
        "\"connections\":%llu,\"corrupted\":%s,\"sync_accepted\":%llu,\"sync_rejected\":%llu,"
        "\"stop_reason\":\"%s\"}\n",
        static_cast<unsigned long long>(r.seq), protocol::hex64(r.hash).c_str(), o.screen.c_str(),
        o.eye.c_str(), static_cast<unsigned long long>(c.applied),
        static_cast<unsigned long long>(c.rejected), static_cast<unsigned long long>(c.resyncs),
        static_cast<unsigned long long>(c.snapshot_failures),
        static_cast<unsigned long long>(c.discarded),
        static_cast<unsigned long long>(c.stream_errors),
        static_cast<unsigned long long>(r.connections), r.corrupted ? "true" : "false",
        static_cast<unsigned long long>(r.sync_accepted),
        static_cast<unsigned long long>(r.sync_rejected), r.stop_reason.c_str());
  }
  std::fflush(stdout);
#if IMC_WITH_GL
  if (!screenshot_written) {
    std::fprintf(stderr, "imc-replica: --screenshot: %s\n",
                 screenshot_written.error().message().c_str());
    return 1;
  }
#endif
  return 0;
}
