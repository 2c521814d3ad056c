// LiveMaster: the running master program (DESIGN.md §3): TrackingClient ticks (or DTrack
// datagrams, DtrackReceiver) -> InputFrame (stamped with the tick or frame time) ->
// MasterCore -> Broadcaster, the UDP sync buffer every
// sync interval, and a clean stop (exit-after, SIGINT/SIGTERM) that sends SERVER_SHUTDOWN
// after the last command and waits (bounded) for the replicas to leave. Recording hooks
// let the program stream the capture and command log. One io_context thread; the core's
// Scene is the replicated state, everything around it is not.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "base/error.h"
#include "master/master_core.h"
#include "master/net/broadcaster.h"
#include "master/net/dtrack_receiver.h"
#include "master/net/tracking_client.h"
#include "protocol/net/session_key.h"
#include "protocol/net/udp.h"
#include "protocol/tracking.h"
#include "record/capture.h"
#include "record/lockstep.h"
#include "record/session_files.h"

namespace imc::master::net {

// A session's state rebuilt from its directory (master/net/durable_session.h).
struct ResumePoint {
  replica::Scene scene;    // after log's last entry
  record::CommandLog log;  // every entry from seq 1
};

struct LiveMasterOptions {
  std::string tracking_host = "127.0.0.1";
  std::uint16_t tracking_port = 7700;
  // Set: the tracking input is an ART DTrack system (docs/dtrack.md), not the server at
  // tracking_host:tracking_port; its frames take the TrackingClient's path (same hooks,
  // same capture events). rate_hz should then be its frame rate (the capture's).
  std::optional<DtrackReceiverOptions> dtrack;
  std::string listen_host = "127.0.0.1";
  std::uint16_t listen_port = 7000;
  double rate_hz = 50.0;
  double exit_after_s = 0.0;                           // 0: until a signal
  std::vector<protocol::net::UdpTarget> sync_targets;  // empty: no sync buffer
  int sync_interval_ms = 10;
  double eye_separation_m = 0.065;
  std::size_t replica_queue_limit_bytes = 64u << 20;
  std::optional<protocol::net::SessionKey> session_key;  // [network] key_file
  int stall_timeout_ms = 3000;
  int send_buffer_bytes = 0;    // SO_SNDBUF per replica; 0: the OS default (autotuned)
  int shutdown_wait_ms = 3000;  // how long replicas get to leave after SERVER_SHUTDOWN
  std::string build_id;
  // The mesh library (master/net/mesh_library.h): with core.gallery_after_write, saves
  // are written here durably before MESH_SAVED is sent, and its newest five files are the
  // load slots and (in a new session) the gallery at start. Empty: saves are not
  // written (a replay with --operator-events of an older capture and no --mesh-dir).
  std::string mesh_dir;
  int frame_interval_ms = 16;  // how often hooks.on_frame runs (when set)
  bool lockstep = false;  // tracking in lockstep (TrackingClientOptions::lockstep); ends with it
  std::uint32_t wait_replicas = 0;  // start the tracking once this many replicas were admitted
  // Saved meshes are named from this (UTC) plus the saving frame's tick time, as a replay
  // of the session's capture names them (record/civil_time.h civil_plus).
  record::CivilTime session_start;
  MasterOptions core;
  // Operator events of a capture (imc-master --operator-events, with lockstep): each is
  // applied, like a GUI request, right after the master's `after_frames`-th input frame
  // (0: right after the start commands), so the lockstep master makes the capture's
  // command log (record/lockstep.h lockstep_operators).
  std::vector<record::LockstepOperator> operator_events;
  // Commands the program submits right after the start commands, as operator inputs
  // (recorded in the capture, so its replay makes them too): config [undo]'s
  // SET_UNDO_LIMITS when it differs from the Scene's defaults. Not with operator_events,
  // whose capture holds them already.
  std::vector<protocol::Command> start_commands;
  // With hooks.on_keyframe (the session log, docs/nats.md): a keyframe right after the
  // start commands, then every keyframe_interval_ms when commands were made since the
  // last one, and whenever hooks.keyframe_wanted says so (checked every 100 ms).
  int keyframe_interval_ms = 10000;
  // imc-master --resume: the state rebuilt from the session directory (taken, once,
  // when the master starts: MasterCore::resume); no start commands are made then.
  std::shared_ptr<ResumePoint> resume;
};

// What the program's frame (the master window) sees.
struct LiveFrame {
  const MasterCore& core;
  const InputFrame& input;  // the last input frame
  const net::BroadcasterStats& broadcast;
  const net::ClientTable& clients;
  double calc_ms = 0.0;  // time spent in MasterCore since the last frame
  bool last = false;     // the final frame, after the session ended
};

// What the frame asks the master to do, right after it returns: tools as if pointed at
// (MasterCore::use_tool) and commands (MasterCore::submit), in order, then quit.
struct LiveRequests {
  std::vector<room::ToolId> tools;
  std::vector<protocol::Command> commands;
  // The GUI's "Save at N %": MasterCore::save_reduced with this fraction of the faces.
  std::optional<float> save_reduced;
  bool quit = false;
  // The adopted real joystick's buttons (nullopt: the emulation markers): from the next
  // tracking reply on they replace its joystick markers, in the recorded line too.
  std::optional<protocol::JoystickButtons> joystick;
};

struct LiveMasterHooks {
  // Every tracking event as received: reply line (with '\n') or timeout (empty line).
  std::function<void(std::uint64_t tick_us, bool timeout, const std::string& line)> on_input;
  // Every operator input (a GUI request's tool or command, or a scheduled operator
  // event) as a capture event (record::EventKind::operator_tool / operator_command),
  // called just before the master applies it; its time is the last tracking event's.
  std::function<void(const record::InputEvent&)> on_operator;
  // Every command the core made, with the Scene hash after it, before it is sent.
  std::function<void(const protocol::Command&, std::uint64_t post_hash)> on_command;
  // After on_command of each batch of commands (a tick's, an operator input's) and
  // before any of them is sent: the write-ahead log writes them here.
  std::function<void()> before_send;
  // After a batch was sent, with the master's state: the keyframes are taken here.
  std::function<void(const MasterCore&)> after_send;
  // Called once with the listening port (before any replica can connect).
  std::function<void(std::uint16_t port)> on_listening;
  // With options.dtrack: called once with the bound UDP port, right after on_listening.
  std::function<void(std::uint16_t port)> on_dtrack_listening;
  // The program's frame (window, GUI, audio), every frame_interval_ms between input
  // ticks and once more with `last` after the session ended. False: stop ("window closed").
  std::function<bool(const LiveFrame&, LiveRequests&)> on_frame;
  // A mesh saved to `path` (the file is complete, its MESH_SAVED applied), with the
  // Scene it was saved from.
  std::function<void(const std::string& path, const replica::Scene& scene)> on_saved;
  // Keyframes of the session log: the snapshot blob the replicas would get, at `seq`.
  std::function<void(const protocol::Bytes& snapshot, std::uint64_t seq)> on_keyframe;
  std::function<bool()> keyframe_wanted;  // a keyframe now, please (after dropped commands)
};

struct LiveMasterResult {
  std::uint64_t seq = 0;
  std::uint64_t hash = 0;
  std::uint64_t commands = 0;
  std::uint64_t input_frames = 0;
  net::TrackingClientStats tracking;
  bool dtrack_input = false;        // options.dtrack was set
  net::DtrackReceiverStats dtrack;  // with options.dtrack
  net::BroadcasterStats broadcast;
  std::uint64_t sync_sent = 0;
  std::vector<std::string> clients;  // the client table at exit
  std::string stop_reason;
};

// The capture header of the session `options` runs (imc-master --record): its name and
// source from the tracking server, the room configuration as text, quality, rate, start
// time and the joystick prompt (the window decides about it before the capture opens).
[[nodiscard]] record::CaptureInfo session_capture_info(const LiveMasterOptions& options,
                                                       std::string config_toml);

// Hooks that stream every tracking event, operator input and command into `files`
// (imc-master --record / --command-log); the other hooks stay as they are.
void record_session(record::SessionFiles& files, LiveMasterHooks& hooks);

// The counters of a finished session as one JSON object and a newline (--json).
[[nodiscard]] std::string result_json(const LiveMasterResult& r);

// Runs until exit-after, a signal, or a fatal start error (the listening socket, the
// tracking connection: "tracking: <reason>").
[[nodiscard]] base::Status run_live_master(const LiveMasterOptions& options,
                                           const LiveMasterHooks& hooks, LiveMasterResult& result);

}  // namespace imc::master::net
