// Operator events (docs/capture_format.md kinds 4 and 5, and INFO's await_button): a
// session in which the operator used the master GUI between tracking frames (tool
// selection, chat, the debug-mesh toggle, a save and a load) and the joystick prompt
// was shown is recorded through the master's own recording code (master/cli/
// SessionFiles, the hooks LiveMaster calls) and must replay in-process, and through
// the lockstep schedule `imc-master --operator-events` uses, to the identical log.
#include <doctest/doctest.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "master/input_frame.h"
#include "master/master_core.h"
#include "master/master_replay.h"
#include "protocol/tracking.h"
#include "record/command_log.h"
#include "record/file_io.h"
#include "record/lockstep.h"
#include "record/session_files.h"

using namespace imc;
using namespace imc::record;
using namespace imc::master;

namespace {

// One GUI request as LiveMaster gets it from the window (GuiEffects): a tool or a command.
struct GuiRequest {
  std::optional<room::ToolId> tool;
  protocol::Command command;
};

protocol::Command chat(const std::string& text) {
  protocol::InfoMessage m;
  m.text = text;
  m.color = {0.4f, 0.9f, 1.0f, 1.0f};
  m.duration_ms = 8000;
  return m;
}

// What LiveMaster does with its inputs (master/net/live_master.cpp), in-process: each
// well-formed tracking reply is recorded and becomes an input frame stamped with its
// tick; timeouts are recorded; before event i the GUI requests of `gui[i]` are recorded
// (at the last tracking event's time) and applied; saves are named from the session's
// start plus the last frame's time and offered as load slots; SERVER_SHUTDOWN at the end.
struct LiveSession {
  std::vector<record::LogEntry> log;
  std::uint64_t hash = 0;
};

LiveSession run_live(const CaptureInfo& info, const std::vector<InputEvent>& tracking,
                     const std::map<std::size_t, std::vector<GuiRequest>>& gui,
                     const std::string& capture_path, const std::string& log_path) {
  master::MasterOptions options = master_options_for(info);
  options.await_button = info.await_button;
  master::MasterCore core(options);
  record::SessionFiles files;
  const replica::Scene start;
  const auto opened = files.open(capture_path, log_path, info, start.hash(), start.to_bytes());
  REQUIRE_MESSAGE(opened.ok(), opened.error());
  const record::CivilTime session_start = session_start_of(info);
  std::vector<master::SavedMesh> saves;
  std::uint64_t last_event_us = 0, last_frame_us = 0;
  auto send_all = [&](const std::vector<protocol::Command>& commands) {
    for (const auto& c : commands)
      files.on_command(c, core.log().entries[protocol::sequence_number(c) - 1].post_hash);
    for (auto& s : core.take_save_requests()) {
      saves.insert(
          saves.begin(),
          master::SavedMesh{
              master::save_file_name(civil_plus(session_start, last_frame_us), s.tool),
              protocol::MeshFormat::ply, protocol::Bytes(s.ply_bytes.begin(), s.ply_bytes.end())});
      if (saves.size() > 5) saves.resize(5);
      core.set_recent_saves(saves);
    }
  };
  send_all(core.start());
  master::InputAssembler assembler;
  for (std::size_t i = 0; i <= tracking.size(); ++i) {
    // The window's frame between tracking events i-1 and i.
    if (const auto it = gui.find(i); it != gui.end()) {
      for (const GuiRequest& r : it->second) {
        if (r.tool) {
          files.on_operator(
              operator_tool_event(last_event_us, static_cast<std::uint32_t>(*r.tool)));
          send_all(core.use_tool(*r.tool));
        } else {
          files.on_operator(operator_command_event(last_event_us, r.command));
          auto done = core.submit(r.command);
          REQUIRE(done.ok());
          send_all({done.value()});
        }
      }
    }
    if (i == tracking.size()) break;
    const InputEvent& e = tracking[i];
    if (e.kind == EventKind::tracking_timeout) {
      last_event_us = e.time_us;
      files.on_input(e.time_us, true, {});
    } else if (e.kind == EventKind::tracking_reply) {
      auto parsed = protocol::parse_reply(e.reply);
      if (parsed.ok()) {  // the tracking client drops a malformed line before the master sees it
        last_event_us = e.time_us;
        files.on_input(e.time_us, false, e.reply);
        last_frame_us = e.time_us;
        send_all(core.on_input(assembler.from_tracking(parsed.value(), e.time_us)));
      }
    }
  }
  auto shutdown = core.submit(protocol::ServerShutdown{});
  REQUIRE(shutdown.ok());
  send_all({shutdown.value()});
  const auto finished = files.finish();
  REQUIRE_MESSAGE(finished.ok(), finished.error());
  const auto& entries = core.log().entries;
  return {{entries.begin(), entries.end()}, core.scene().hash()};
}

template <class T>
std::size_t count_of(const std::vector<record::LogEntry>& log) {
  std::size_t n = 0;
  for (const auto& e : log) n += std::holds_alternative<T>(e.command);
  return n;
}

struct Recorded {
  CaptureInfo info;
  LiveSession live;
  Capture capture;
  CommandLogRead log_file;
};

Recorded record_gui_session(const std::string& name) {
  auto bundled = read_file(std::string(IMC_SOURCE_DIR) + "/captures/pipe_sketch.capture");
  REQUIRE(bundled.ok());
  const Capture base = read_capture(bundled.value()).capture;
  // 20 s of the real tracking stream.
  std::vector<InputEvent> tracking;
  for (const InputEvent& e : base.events) {
    if (e.time_us > 20'000'000) break;
    tracking.push_back(e);
  }
  Recorded out;
  out.info = base.info;
  out.info.session_name = "gui session";
  out.info.start_utc = "2026-12-12T09:59:58Z";
  out.info.await_button = true;  // a real joystick: the prompt at start
  using room::ToolId;
  std::map<std::size_t, std::vector<GuiRequest>> gui;
  gui[0] = {{{}, chat("before the first button")}};  // still under the prompt
  gui[40] = {{room::ToolId::blob_sphere, {}}, {{}, chat("a sphere from the menu")}};
  gui[41] = {{{}, protocol::ToggleDebugMesh{}}};
  gui[120] = {{room::ToolId::save, {}}};  // named from the frame before
  gui[121] = {{{}, protocol::ToggleDebugMesh{}}, {room::ToolId::pipes, {}}};
  gui[300] = {{room::ToolId::load_0, {}}, {{}, chat("loaded the save")}};
  gui[tracking.size()] = {{room::ToolId::landscape, {}}};  // after the last frame
  const auto dir = std::filesystem::path(IMC_BINARY_DIR) / "tests";
  std::filesystem::create_directories(dir);
  const std::string cap = (dir / (name + ".capture")).string(),
                    clog = (dir / (name + ".clog")).string();
  out.live = run_live(out.info, tracking, gui, cap, clog);
  const CaptureRead r = read_capture(read_file(cap).value());
  REQUIRE(r.complete());
  out.capture = r.capture;
  out.log_file = read_command_log(read_file(clog).value());
  REQUIRE(out.log_file.complete());
  return out;
}

}  // namespace

TEST_CASE(
    "operator events: a GUI session with the joystick prompt replays to the master's command log") {
  const Recorded rec = record_gui_session("gui_session");
  const auto& live = rec.live.log;
  // The session really used what it claims (else the test proves nothing).
  CHECK(rec.capture.info.await_button);
  std::size_t tools = 0, commands = 0;
  for (const InputEvent& e : rec.capture.events) {
    tools += e.kind == EventKind::operator_tool;
    commands += e.kind == EventKind::operator_command;
  }
  CHECK(tools == 5);
  CHECK(commands == 5);
  CHECK(count_of<protocol::ToggleDebugMesh>(live) == 2);
  CHECK(count_of<protocol::LoadMesh>(live) == 1);
  CHECK(count_of<protocol::InfoFixed>(live) == 2);  // the prompt and its release
  bool chat_seen = false;
  for (const auto& e : live)
    if (const auto* m = std::get_if<protocol::InfoMessage>(&e.command))
      chat_seen |= m->text == "loaded the save";
  CHECK(chat_seen);

  // The command log file is the master's log.
  REQUIRE(rec.log_file.log.entries.size() == live.size());
  for (std::size_t i = 0; i < live.size(); ++i) {
    CHECK(rec.log_file.log.entries[i].command == live[i].command);
    CHECK(rec.log_file.log.entries[i].post_hash == live[i].post_hash);
  }

  // In-process replay (imc-replay run/verify/chain): the same log, command for command.
  auto replayed = run_master(rec.capture);
  REQUIRE(replayed.ok());
  REQUIRE(replayed.value().log.size() == live.size());
  for (std::size_t i = 0; i < live.size(); ++i) {
    INFO("seq " << i + 1);
    REQUIRE(replayed.value().log[i].command == live[i].command);
    REQUIRE(replayed.value().log[i].post_hash == live[i].post_hash);
  }
  CHECK(replayed.value().final_hash == rec.live.hash);

  // Without its operator events, or without the prompt, the capture is another session.
  Capture no_gui = rec.capture;
  std::erase_if(no_gui.events, [](const InputEvent& e) { return is_operator_event(e); });
  CHECK(run_master(no_gui).value().final_hash != rec.live.hash);
  Capture no_prompt = rec.capture;
  no_prompt.info.await_button = false;
  CHECK(run_master(no_prompt).value().final_hash != rec.live.hash);
}

TEST_CASE(
    "operator events: the lockstep schedule gives the same log (imc-master --lockstep "
    "--operator-events)") {
  const Recorded rec = record_gui_session("gui_session_lockstep");
  auto replies = lockstep_replies(rec.capture);
  REQUIRE(replies.ok());
  const auto ops = lockstep_operators(rec.capture);
  REQUIRE(ops.size() == 10);
  CHECK(ops.front().after_frames == 0);  // before the first frame
  CHECK(ops.back().after_frames == replies.value().size());
  // What LiveMaster does in lockstep: frames stamped tick x period, the operator events
  // applied after their frame count.
  const std::uint64_t period = capture_period_us(rec.capture.info);
  master::MasterCore core(master_options_for(rec.capture.info));
  (void)core.start();
  master::InputAssembler assembler;
  std::size_t next = 0;
  std::uint64_t frames = 0;
  auto apply_due = [&] {
    while (next < ops.size() && ops[next].after_frames <= frames) {
      const InputEvent& e = ops[next++].event;
      if (e.kind == EventKind::operator_tool) {
        (void)core.use_tool(static_cast<room::ToolId>(e.tool));
      } else {
        REQUIRE(core.submit(e.command).ok());
      }
    }
  };
  apply_due();
  std::vector<master::SavedMesh> saves;
  for (const LockstepReply& r : replies.value()) {
    (void)core.on_input(assembler.from_tracking(r.frame, r.tick * period));
    ++frames;
    apply_due();
    for (auto& s : core.take_save_requests()) {
      saves.insert(
          saves.begin(),
          master::SavedMesh{
              master::save_file_name(
                  civil_plus(session_start_of(rec.capture.info), r.tick * period), s.tool),
              protocol::MeshFormat::ply, protocol::Bytes(s.ply_bytes.begin(), s.ply_bytes.end())});
      core.set_recent_saves(saves);
    }
  }
  (void)core.submit(protocol::ServerShutdown{});
  const auto& entries = core.log().entries;
  REQUIRE(entries.size() == rec.live.log.size());
  for (std::size_t i = 0; i < entries.size(); ++i) {
    INFO("seq " << i + 1);
    REQUIRE(entries[i].command == rec.live.log[i].command);
  }
  CHECK(core.scene().hash() == rec.live.hash);
}
