#include "master/net/live_master.h"

#include <spdlog/spdlog.h>
#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <ctime>
#include <fstream>
#include <optional>
#include <random>

#include "base/json.h"
#include "master/master_replay.h"
#include "master/net/library_import.h"
#include "master/net/library_save.h"
#include "master/net/mesh_library.h"
#include "protocol/bytes.h"
#include "protocol/net/clock.h"
#include "protocol/net/shared_bytes.h"
#include "protocol/sync_buffer.h"

namespace imc::master::net {

namespace asio = boost::asio;

namespace {

protocol::Vec3 to_f(const DVec3& v) {
  return {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
}
// Tracking loss (issue 16): no input frame this long, after frames came, is "lost".
constexpr auto kTrackingLost = std::chrono::milliseconds(1000);
constexpr auto kTrackingWatchPeriod = std::chrono::milliseconds(100);
constexpr const char* kTrackingLostText = "Tracking lost: holding the last pose";
constexpr const char* kTrackingBackText = "Tracking is back";

protocol::Quat to_f(const DQuat& q) {
  return {static_cast<float>(q[0]), static_cast<float>(q[1]), static_cast<float>(q[2]),
          static_cast<float>(q[3])};
}

// The view-only pose datagram (thesis §3.6.2.2): eyes half the separation either side
// of the glasses along the head's +x axis.
protocol::SyncBuffer make_sync(const InputFrame& f, const MasterCore& core, double eye_sep_m,
                               std::uint32_t epoch, std::uint64_t sequence) {
  const auto& q = f.glasses.rotation;  // w, x, y, z
  const double rx = 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]);
  const double ry = 2.0 * (q[1] * q[2] + q[0] * q[3]);
  const double rz = 2.0 * (q[1] * q[3] - q[0] * q[2]);
  const double h = eye_sep_m / 2.0;
  const auto& p = f.glasses.position;
  protocol::SyncBuffer s;
  s.epoch = epoch;
  s.sequence = sequence;
  s.eye_left = to_f(DVec3{p[0] - rx * h, p[1] - ry * h, p[2] - rz * h});
  s.eye_right = to_f(DVec3{p[0] + rx * h, p[1] + ry * h, p[2] + rz * h});
  s.rotation = to_f(f.glasses.rotation);
  s.joystick_position = to_f(f.joystick.position);
  s.joystick_rotation = to_f(f.joystick.rotation);
  s.display_position = core.cursor_position();
  s.display_rotation = to_f(f.joystick.rotation);
  s.cursor_radius = core.scene().state().cursor_radius_m;
  return s;
}

class LiveMaster {
 public:
  LiveMaster(const LiveMasterOptions& o, const LiveMasterHooks& hooks, LiveMasterResult& result)
      : o_(o),
        hooks_(hooks),
        result_(result),
        core_(o.core),
        signals_(io_, SIGINT, SIGTERM),
        exit_timer_(io_),
        sync_timer_(io_),
        stop_timer_(io_),
        frame_timer_(io_),
        tracking_watch_timer_(io_),
        wait_timer_(io_),
        keyframe_timer_(io_),
        sync_(io_),
        broadcaster_(io_, broadcaster_options(o),
                     net::BroadcasterHooks{[this] { return snapshot(); },
                                           [this](std::uint64_t seq) { return hash_at(seq); },
                                           {},
                                           [this] { return core_.last_seq(); }}),
        tracking_(io_, clock_,
                  net::TrackingClientOptions{.rate_hz = o.rate_hz, .lockstep = o.lockstep},
                  net::TrackingClientHandlers{
                      [this](std::uint64_t t, const std::string& line,
                             const protocol::TrackingFrame& f) { on_reply(t, line, f); },
                      [this](std::uint64_t t) {
                        last_event_us_ = std::max(last_event_us_, t);
                        if (hooks_.on_input) hooks_.on_input(t, true, {});
                      },
                      [](const std::string& line) { spdlog::info("{}", line); }}),
        dtrack_(io_, o.dtrack.value_or(DtrackReceiverOptions{}),
                net::DtrackReceiverHandlers{
                    [this](std::uint64_t t, const std::string& line,
                           const protocol::TrackingFrame& f) { on_reply(t, line, f); },
                    [](const std::string& line) { spdlog::info("{}", line); },
                    [this](room::ToolId tool) {
                      operator_input(record::operator_tool_event(last_event_us_,
                                                                 static_cast<std::uint32_t>(tool)));
                    }}) {
    tracking_.set_on_end([this] { stop("tracking ended (lockstep)"); });
  }

  base::Status run() {
    if (auto listening = broadcaster_.listen(o_.listen_host, o_.listen_port); !listening)
      return listening;
    if (hooks_.on_listening) hooks_.on_listening(broadcaster_.port());
    if (!o_.session_key)
      spdlog::warn(
          "imc-master: no session key ([network] key_file): any host that reaches "
          "{}:{} can join the session (docs/network_lab.md)",
          o_.listen_host, broadcaster_.port());
    if (o_.dtrack) {
      if (auto opened = dtrack_.open(); !opened) return opened;
      if (hooks_.on_dtrack_listening) hooks_.on_dtrack_listening(dtrack_.port());
    }
    if (!o_.sync_targets.empty()) {
      if (auto opened = sync_.open(o_.sync_targets); !opened) {
        spdlog::warn("sync buffer: {}; replicas get no view poses", opened.error().message());
      } else {
        sync_open_ = true;
        std::random_device rd;  // the epoch only tells replicas that the master restarted
        epoch_ = rd();
        sync_tick();
      }
    }
    if (o_.resume) {
      const std::uint64_t seq = o_.resume->log.last_seq();
      core_.resume(std::move(o_.resume->scene), std::move(o_.resume->log));
      spdlog::info("imc-master: resumed at seq {} hash {}", seq,
                   protocol::hex64(core_.scene().hash()));
      // The info screen of every replica says so (a replicated, recorded operator input).
      operator_input(record::operator_command_event(
          0, protocol::InfoMessage{
                 .text = "The master is back: session resumed at seq " + std::to_string(seq),
                 .color = {1, 1, 1, 1},
                 .duration_ms = 5000}));
    } else {
      send_all(core_.start());
    }
    offer_library();
    if (o_.operator_events.empty() && !o_.resume) {
      for (const protocol::Command& c : o_.start_commands)
        operator_input(record::operator_command_event(0, c));
    }
    apply_scheduled();
    if (hooks_.on_keyframe) keyframe_tick(true);
    if (o_.wait_replicas == 0) {
      if (auto started = start_tracking(); !started)
        return std::move(started).error().within("tracking");
    } else {
      wait_then_track();
    }
    signals_.async_wait([this](const boost::system::error_code& ec, int sig) {
      if (!ec) stop(sig == SIGINT ? "SIGINT" : "SIGTERM");
    });
    if (o_.exit_after_s > 0.0) {
      exit_timer_.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(o_.exit_after_s)));
      exit_timer_.async_wait([this](const boost::system::error_code& ec) {
        if (!ec) stop("--exit-after");
      });
    }
    if (hooks_.on_frame) frame_tick();
    if (!o_.lockstep) tracking_watch();
    io_.run();
    if (tracking_failed_) return *tracking_failed_;
    if (hooks_.on_frame) {
      LiveRequests ignored;
      (void)hooks_.on_frame(
          LiveFrame{core_, last_frame_, broadcaster_.stats(), broadcaster_.clients(), 0.0, true},
          ignored);
    }
    result_.seq = core_.last_seq();
    result_.hash = core_.scene().content_hash();  // the `final` line (no undo history)
    result_.commands = core_.log().entries.size();
    result_.tracking = tracking_.stats();
    result_.dtrack = dtrack_.stats();
    result_.dtrack_input = o_.dtrack.has_value();
    result_.broadcast = broadcaster_.stats();
    result_.clients = broadcaster_.clients().describe();
    return base::Ok{};
  }

 private:
  static net::BroadcasterOptions broadcaster_options(const LiveMasterOptions& o) {
    net::BroadcasterOptions b;
    b.policy.build_id = o.build_id;
    b.server.write_queue_limit_bytes = o.replica_queue_limit_bytes;
    b.stall_timeout = std::chrono::milliseconds(o.stall_timeout_ms);
    b.server.send_buffer_bytes = o.send_buffer_bytes;
    b.key = o.session_key;
    return b;
  }

  // One encode per state: replicas joining or resyncing at the same seq share it.
  protocol::Bytes snapshot() {
    if (snapshot_seq_ != core_.last_seq() || snapshot_.empty()) {
      snapshot_ = core_.snapshot();
      snapshot_seq_ = core_.last_seq();
    }
    return snapshot_;
  }

  std::optional<std::uint64_t> hash_at(std::uint64_t seq) const {
    const auto& entries = core_.log().entries;
    if (seq == 0 || seq > entries.size()) return std::nullopt;
    const auto& e = entries[seq - 1];
    if (protocol::sequence_number(e.command) != seq) return std::nullopt;
    return e.post_hash;
  }

  // Logged first (the write-ahead log: hooks.before_send), then sent.
  void send_all(const std::vector<protocol::Command>& commands) {
    if (hooks_.on_command) {
      for (const auto& c : commands)
        hooks_.on_command(c, hash_at(protocol::sequence_number(c)).value_or(0));
    }
    if (!commands.empty() && hooks_.before_send) hooks_.before_send();
    for (const auto& c : commands) broadcaster_.send(c);
    if (!commands.empty() && hooks_.after_send) hooks_.after_send(core_);
    for (const auto& line : core_.take_log()) spdlog::warn("master: {}", line);
    for (auto& save : core_.take_save_requests()) write_save(save);
  }

  void on_reply(std::uint64_t tick_us, const std::string& line,
                const protocol::TrackingFrame& frame) {
    if (stopping_) return;
    if (joystick_) {
      // A real joystick: its buttons become this tick's joystick markers, in the frame and
      // in the recorded line, so a replay of the capture makes the same commands.
      protocol::TrackingFrame with = frame;
      with.buttons = *joystick_;
      auto written = protocol::write_reply(with);
      if (written.ok()) {
        input(tick_us, written.value(), with);
        return;
      }
      spdlog::warn("imc-master: joystick: cannot write the tracking line: {}",
                   written.error().message());
    }
    input(tick_us, line, frame);
  }

  void input(std::uint64_t tick_us, const std::string& line, const protocol::TrackingFrame& frame) {
    tracking_back();
    last_input_at_ = std::chrono::steady_clock::now();
    last_event_us_ = std::max(last_event_us_, tick_us);
    if (hooks_.on_input) hooks_.on_input(tick_us, false, line);
    last_frame_ = assembler_.from_tracking(frame, tick_us);
    ++result_.input_frames;
    const auto t0 = std::chrono::steady_clock::now();
    auto commands = core_.on_input(last_frame_);
    calc_ms_ +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    send_all(commands);
    apply_scheduled();
  }

  // An operator input from outside the tracking stream: recorded (its place in the
  // capture is right after the last tracking event), then applied.
  void operator_input(const record::InputEvent& e) {
    if (e.kind == record::EventKind::library_mesh) {  // --operator-events: a load slot
      const auto& load = std::get<protocol::LoadMesh>(e.command);
      offer(SavedMesh{load.name, load.format, load.bytes});  // recorded there
      return;
    }
    if (hooks_.on_operator) {
      record::InputEvent stamped = e;
      stamped.time_us = last_event_us_;
      hooks_.on_operator(stamped);
    }
    if (e.kind == record::EventKind::operator_tool) {
      send_all(core_.use_tool(static_cast<room::ToolId>(e.tool)));
      return;
    }

    auto done = core_.submit(e.command);
    if (done) {
      send_all({done.value()});
    } else {
      spdlog::error("imc-master: operator command refused: {}", done.error().message());
    }
  }

  // Tracking loss: no input frame for kTrackingLost after frames came (the server gone,
  // stalled or unreachable). The master holds the last pose: without frames it makes no
  // edit. Every replica's info screen says so until the next frame, which says it is
  // back. Both messages are operator inputs (recorded), so a replay of the capture makes
  // the same commands; the wall clock only decides when, off the replicated path.
  void tracking_watch() {
    tracking_watch_timer_.expires_after(kTrackingWatchPeriod);
    tracking_watch_timer_.async_wait([this](const boost::system::error_code& ec) {
      if (ec || stopping_) return;
      const auto now = std::chrono::steady_clock::now();
      // A late tick means this loop stood still (a slow frame, a loaded machine): replies
      // may be waiting in the socket, so judge at the next, timely one.
      const bool on_time = now - last_watch_at_ <= 3 * kTrackingWatchPeriod;
      last_watch_at_ = now;
      if (on_time && !tracking_lost_ && last_input_at_ && now - *last_input_at_ >= kTrackingLost) {
        tracking_lost_ = true;
        operator_input(record::operator_command_event(
            0, protocol::InfoMessage{
                   .text = kTrackingLostText, .color = {1, 0.4f, 0.3f, 1}, .duration_ms = 0}));
        spdlog::warn(
            "imc-master: tracking lost: no input for {} ms; holding the last pose (info "
            "screen message at seq {})",
            std::chrono::duration_cast<std::chrono::milliseconds>(now - *last_input_at_).count(),
            core_.last_seq());
      }
      tracking_watch();
    });
  }

  void tracking_back() {
    if (!tracking_lost_ || stopping_) return;
    tracking_lost_ = false;
    const auto gone = std::chrono::steady_clock::now() - *last_input_at_;
    operator_input(record::operator_command_event(
        0, protocol::InfoMessage{
               .text = kTrackingBackText, .color = {1, 1, 1, 1}, .duration_ms = 3000}));
    spdlog::info(
        "imc-master: tracking back after {} ms without input (info screen message at seq "
        "{})",
        std::chrono::duration_cast<std::chrono::milliseconds>(gone).count(), core_.last_seq());
  }

  // --operator-events: those due after the input frames made so far.
  void apply_scheduled() {
    const auto& ops = o_.operator_events;
    while (next_operator_ < ops.size() &&
           ops[next_operator_].after_frames <= result_.input_frames) {
      operator_input(ops[next_operator_++].event);
    }
  }

  void frame_tick() {
    if (stopping_) return;
    LiveRequests req;
    const auto t0 = std::chrono::steady_clock::now();
    const bool keep = hooks_.on_frame(LiveFrame{core_, last_frame_, broadcaster_.stats(),
                                                broadcaster_.clients(), calc_ms_, false},
                                      req);
    calc_ms_ = 0.0;
    joystick_ = req.joystick;
    for (const room::ToolId id : req.tools)
      operator_input(record::operator_tool_event(0, static_cast<std::uint32_t>(id)));
    for (auto& c : req.commands) operator_input(record::operator_command_event(0, std::move(c)));
    if (req.save_reduced) save_reduced(*req.save_reduced);
    if (!keep || req.quit) {
      stop(req.quit ? "quit" : "window closed");
      return;
    }
    // The frame runs on the input thread: a slow one (software GL) would starve the
    // tracking ticks, so the pause after it is at least twice as long as it took.
    const auto took = std::chrono::steady_clock::now() - t0;
    frame_timer_.expires_after(std::max<std::chrono::steady_clock::duration>(
        std::chrono::milliseconds(std::max(1, o_.frame_interval_ms)), 2 * took));
    frame_timer_.async_wait([this](const boost::system::error_code& ec) {
      if (!ec) frame_tick();
    });
  }

  // The file is written as the save tool's is; a refusal is the info screen's line, sent
  // as an operator command (recorded, so the replay shows it too).
  void save_reduced(float keep_fraction) {
    if (auto saved = core_.save_reduced(keep_fraction); !saved) {
      spdlog::warn("save: {}", saved.error().message());
      operator_input(record::operator_command_event(
          0, protocol::InfoMessage{.text = "Not saved: " + saved.error().message(),
                                   .color = {1.0f, 0.3f, 0.3f, 1.0f},
                                   .duration_ms = 6000}));
      return;
    }
    for (auto& save : core_.take_save_requests()) write_save(save);
  }

  void write_save(const SaveRequest& save) {
    // Not the wall clock: the session's start plus the frame's tick time, so that the
    // replay of this session's capture offers the save under the same name.
    const std::string name =
        save_file_name(record::civil_plus(o_.session_start, last_frame_.timestamp_us), save.tool);
    if (o_.core.gallery_after_write) {
      // Replaying a library capture (--operator-events): its events say how it went.
      if (!o_.operator_events.empty()) return;
      const SaveOutcome outcome = save_to_library(o_.mesh_dir, name, save);
      if (!outcome.saved) {
        spdlog::error("save: {}", outcome.log_line);
      } else {
        spdlog::info("save: {}", outcome.log_line);
        offer(outcome.slot);
      }
      for (const protocol::Command& c : outcome.commands)
        operator_input(record::operator_command_event(0, c));
      if (outcome.saved && hooks_.on_saved) hooks_.on_saved(outcome.path, core_.scene());
      return;
    }
    // Older captures through --operator-events: the save tool sent MESH_SAVED already.
    if (!o_.mesh_dir.empty()) {
      const auto* data = reinterpret_cast<const std::uint8_t*>(save.ply_bytes.data());
      if (auto written = write_library_file(o_.mesh_dir, name, {data, save.ply_bytes.size()});
          !written) {
        spdlog::warn("save: {}", written.error().message());
      } else if (hooks_.on_saved) {
        hooks_.on_saved(o_.mesh_dir + "/" + name, core_.scene());
      }
    } else {
      spdlog::info("save: {} not written (a capture replayed without --mesh-dir)", name);
    }
    saves_.insert(saves_.begin(),
                  SavedMesh{name, protocol::MeshFormat::ply,
                            protocol::Bytes(save.ply_bytes.begin(), save.ply_bytes.end())});
    if (saves_.size() > 5) saves_.resize(5);
    core_.set_recent_saves(saves_);
  }

  // A mesh of the library becomes the newest load slot; recorded (a library_mesh event)
  // so that the replay of the capture offers the same slots.
  void offer(const SavedMesh& mesh) {
    if (hooks_.on_operator) {
      hooks_.on_operator(
          record::library_mesh_event(last_event_us_, mesh.format, mesh.name, mesh.bytes));
    }
    saves_.insert(saves_.begin(), mesh);
    if (saves_.size() > 5) saves_.resize(5);
    core_.set_recent_saves(saves_);
  }

  // At the start, with the mesh library: its newest five files (earlier sessions' too)
  // become the load slots and, in a new session, the gallery on every replica (MESH_SAVED
  // each, oldest first, so that the gallery and the slots agree, newest first). A
  // resumed session's gallery is in its Scene already.
  void offer_library() {
    if (!o_.core.gallery_after_write || !o_.operator_events.empty()) return;
    LibraryListing listing = newest_library_meshes(o_.mesh_dir, 5);
    for (const auto& e : listing.skipped) spdlog::warn("mesh library: {}", e.message());
    spdlog::info("mesh library {}: {} mesh(es) in the load slots", o_.mesh_dir,
                 listing.meshes.size());
    for (auto it = listing.meshes.rbegin(); it != listing.meshes.rend(); ++it) {
      // A mesh from elsewhere is re-tessellated to the session's quality (once, here);
      // the slot and its recorded event hold the result.
      const auto t0 = std::chrono::steady_clock::now();
      auto prepared = prepare_library_mesh(*it, o_.core.quality_edge_length_m);
      if (!prepared) {
        spdlog::warn("mesh library: {} left out: {}", it->name, prepared.error().message());
        continue;
      }
      if (prepared->retessellated) {
        spdlog::info(
            "mesh library: {} re-tessellated to {} m: {} -> {} faces in {:.0f} ms", it->name,
            o_.core.quality_edge_length_m, prepared->faces_in, prepared->faces_out,
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
      }
      offer(prepared->mesh);
      if (!o_.resume) {
        operator_input(
            record::operator_command_event(0, protocol::MeshSaved{.name = gallery_name(it->name)}));
      }
    }
  }

  // The tracking input from now on: the DTrack socket (open already) or the server.
  base::Status start_tracking() {
    if (o_.dtrack) {
      dtrack_.start();
      return base::Ok{};
    }
    return tracking_.start(o_.tracking_host, o_.tracking_port);
  }

  // --wait-replicas: the tracking (and so the session's input) starts once that many
  // replicas were admitted, so that each of them applies every command.
  void wait_then_track() {
    if (stopping_) return;
    if (broadcaster_.admitted_count() >= o_.wait_replicas) {
      spdlog::info("imc-master: {} replica(s) admitted; starting the tracking",
                   broadcaster_.admitted_count());
      if (auto started = start_tracking(); !started) {
        tracking_failed_ = std::move(started).error().within("tracking");
        io_.stop();
      }
      return;
    }
    wait_timer_.expires_after(std::chrono::milliseconds(5));
    wait_timer_.async_wait([this](const boost::system::error_code& ec) {
      if (!ec) wait_then_track();
    });
  }

  // The session log's keyframes (hooks.on_keyframe): the cached snapshot() blob.
  void keyframe_tick(bool force) {
    if (stopping_) return;
    const auto now = std::chrono::steady_clock::now();
    const bool due = now - last_keyframe_ >= std::chrono::milliseconds(o_.keyframe_interval_ms) &&
                     core_.last_seq() != keyframe_seq_;
    if (force || due || (hooks_.keyframe_wanted && hooks_.keyframe_wanted())) {
      hooks_.on_keyframe(snapshot(), core_.last_seq());
      keyframe_seq_ = core_.last_seq();
      last_keyframe_ = now;
    }
    keyframe_timer_.expires_after(std::chrono::milliseconds(100));
    keyframe_timer_.async_wait([this](const boost::system::error_code& ec) {
      if (!ec) keyframe_tick(false);
    });
  }

  void sync_tick() {
    if (stopping_) return;
    sync_.send(protocol::net::make_shared_bytes(protocol::encode_sync_buffer(
        make_sync(last_frame_, core_, o_.eye_separation_m, epoch_, ++sync_seq_))));
    ++result_.sync_sent;
    sync_timer_.expires_after(std::chrono::milliseconds(std::max(1, o_.sync_interval_ms)));
    sync_timer_.async_wait([this](const boost::system::error_code& ec) {
      if (!ec) sync_tick();
    });
  }

  void stop(const std::string& why) {
    if (stopping_) return;
    stopping_ = true;
    result_.stop_reason = why;
    spdlog::info("imc-master: stopping ({})", why);
    tracking_.stop();
    dtrack_.stop();
    exit_timer_.cancel();
    sync_timer_.cancel();
    frame_timer_.cancel();
    tracking_watch_timer_.cancel();
    wait_timer_.cancel();
    keyframe_timer_.cancel();
    signals_.cancel();
    auto shutdown = core_.submit(protocol::ServerShutdown{});
    if (shutdown) {
      send_all({shutdown.value()});
    } else {
      spdlog::error("imc-master: SERVER_SHUTDOWN refused: {}", shutdown.error().message());
    }
    stop_deadline_ =
        std::chrono::steady_clock::now() + std::chrono::milliseconds(o_.shutdown_wait_ms);
    wait_for_replicas();
  }

  // Replicas close their connection once they applied SERVER_SHUTDOWN; closing first
  // could reset a connection whose last bytes the replica has not read yet.
  void wait_for_replicas() {
    if (broadcaster_.admitted_count() == 0 || std::chrono::steady_clock::now() >= stop_deadline_) {
      if (broadcaster_.admitted_count() > 0)
        spdlog::warn("imc-master: {} replica(s) still connected after SERVER_SHUTDOWN",
                     broadcaster_.admitted_count());
      broadcaster_.close();
      io_.stop();
      return;
    }
    stop_timer_.expires_after(std::chrono::milliseconds(10));
    stop_timer_.async_wait([this](const boost::system::error_code& ec) {
      if (!ec) wait_for_replicas();
    });
  }

  const LiveMasterOptions& o_;
  const LiveMasterHooks& hooks_;
  LiveMasterResult& result_;
  asio::io_context io_;
  protocol::net::SteadyClock clock_;
  MasterCore core_;
  InputAssembler assembler_;
  InputFrame last_frame_;
  std::vector<SavedMesh> saves_;
  protocol::Bytes snapshot_;
  std::uint64_t snapshot_seq_ = 0;
  std::chrono::steady_clock::time_point last_keyframe_{};
  std::uint64_t keyframe_seq_ = 0;
  asio::signal_set signals_;
  asio::steady_timer exit_timer_;
  asio::steady_timer sync_timer_;
  asio::steady_timer stop_timer_;
  asio::steady_timer frame_timer_;
  asio::steady_timer tracking_watch_timer_;
  std::optional<std::chrono::steady_clock::time_point> last_input_at_;  // the last input frame
  std::chrono::steady_clock::time_point last_watch_at_{};
  bool tracking_lost_ = false;  // "Tracking lost" is on the info screen
  std::optional<protocol::JoystickButtons> joystick_;
  double calc_ms_ = 0.0;
  std::uint64_t last_event_us_ = 0;  // the last recorded tracking event's tick time
  std::size_t next_operator_ = 0;    // the next of o_.operator_events to apply
  asio::steady_timer wait_timer_;
  asio::steady_timer keyframe_timer_;
  std::optional<base::Error> tracking_failed_;
  std::chrono::steady_clock::time_point stop_deadline_{};
  protocol::net::UdpSender sync_;
  bool sync_open_ = false;
  std::uint32_t epoch_ = 0;
  std::uint64_t sync_seq_ = 0;
  bool stopping_ = false;
  net::Broadcaster broadcaster_;
  net::TrackingClient tracking_;
  net::DtrackReceiver dtrack_;
};

}  // namespace

record::CaptureInfo session_capture_info(const LiveMasterOptions& o, std::string config_toml) {
  const std::string tracking = o.dtrack ? o.dtrack->address + ":" + std::to_string(o.dtrack->port)
                                        : o.tracking_host + ":" + std::to_string(o.tracking_port);
  record::CaptureInfo info;
  info.session_name = "imc-master " + tracking;
  info.source = std::string("imc-master ") + (o.dtrack ? "--dtrack " : "--tracking ") + tracking;
  info.config_toml = std::move(config_toml);
  info.quality_edge_length_m = o.core.quality_edge_length_m;
  info.tracking_rate_hz = static_cast<std::uint32_t>(o.rate_hz);
  info.start_utc = record::format_utc(o.session_start);
  info.await_button = o.core.await_button;
  record_input_settings(o.core, info);
  return info;
}

void record_session(record::SessionFiles& files, LiveMasterHooks& hooks) {
  hooks.on_input = [&files](std::uint64_t t, bool timeout, const std::string& line) {
    files.on_input(t, timeout, line);
  };
  hooks.on_operator = [&files](const record::InputEvent& e) { files.on_operator(e); };
  hooks.on_command = [&files](const protocol::Command& c, std::uint64_t post) {
    files.on_command(c, post);
  };
}

std::string result_json(const LiveMasterResult& r) {
  const auto& t = r.tracking;
  const auto& b = r.broadcast;
  auto number = [](const char* key, std::uint64_t v) {
    return std::string("\"") + key + "\":" + std::to_string(v) + ",";
  };
  std::string s = "{";
  s += number("seq", r.seq);
  s += "\"hash\":\"" + protocol::hex64(r.hash) + "\",";
  s += number("commands", r.commands) + number("input_frames", r.input_frames);
  s += number("tracking_replies", t.replies) + number("tracking_timeouts", t.timeouts);
  s += number("tracking_malformed", t.malformed) + number("tracking_connections", t.connections);
  s += number("commands_sent", b.commands_sent) + number("snapshots_sent", b.snapshots_sent);
  s += number("divergence_reports", b.divergence_reports);
  s += number("rejected_handshakes", b.rejected_handshakes);
  s += number("refused_keys", b.refused_keys);
  s += number("protocol_violations", b.protocol_violations);
  s += number("dropped_stuck", b.dropped_stuck) + number("admitted", b.admitted);
  s += number("sync_sent", r.sync_sent);
  if (r.dtrack_input) {
    const DtrackInputStats& d = r.dtrack.input;
    s += number("dtrack_datagrams", d.datagrams) + number("dtrack_frames", d.frames);
    s += number("dtrack_lost", d.lost) + number("dtrack_late", d.late);
    s += number("dtrack_duplicates", d.duplicates);
    s += number("dtrack_malformed_lines", d.malformed_lines) + number("dtrack_refused", d.refused);
    s += number("dtrack_no_frame_counter", d.no_frame_counter);
    s += number("dtrack_restarts", d.restarts) + number("dtrack_head_untracked", d.head_untracked);
    s += number("dtrack_wand_untracked", d.wand_untracked);
    s += number("dtrack_bad_rotation", d.bad_rotation);
    s += number("dtrack_before_start", r.dtrack.before_start);
  }
  s += "\"stop_reason\":" + base::json_string(r.stop_reason) + ",\"clients\":[";
  for (std::size_t i = 0; i < r.clients.size(); ++i)
    s += (i ? "," : "") + base::json_string(r.clients[i]);
  return s + "]}\n";
}

base::Status run_live_master(const LiveMasterOptions& options, const LiveMasterHooks& hooks,
                             LiveMasterResult& result) {
  LiveMaster master(options, hooks, result);
  return master.run();
}

}  // namespace imc::master::net
