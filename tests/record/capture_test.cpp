// Captures: round trip, streaming writer = one-shot encoder, and replay up to the last
// intact chunk with an exact message for each kind of damage.
#include <doctest/doctest.h>

#include "protocol/bytes.h"
#include "record/capture.h"
#include "record/file_io.h"

using namespace imc::record;

namespace {

Capture sample_capture(std::uint32_t replies) {
  Capture c;
  c.info.session_name = "test";
  c.info.source = "capture_test";
  c.info.config_toml = "[modeller]\nquality_edge_length_m = 0.04\n";
  c.info.quality_edge_length_m = 0.04f;
  c.info.tracking_rate_hz = 50;
  c.initial_scene = {9, 8, 7};
  for (std::uint32_t i = 0; i < replies; ++i) {
    InputEvent e;
    e.time_us = i * 20000ull;
    e.reply =
        "57 Target glasses [0,1.7," + std::to_string(i) + "][1,0,0,0] MarkerPos joy0 [0,0,0]\n";
    if (i % 7 == 3) {
      e.kind = EventKind::tracking_timeout;
      e.reply.clear();
    }
    c.events.push_back(e);
    if (i % 11 == 5) {
      InputEvent j;
      j.time_us = e.time_us + 5;
      j.kind = EventKind::joystick;
      j.joystick = {1, 2, 1.0f};
      c.events.push_back(j);
    }
  }
  return c;
}

// Offsets of every chunk header in a well-formed file.
std::vector<std::size_t> chunk_offsets(const Bytes& file) {
  std::vector<std::size_t> at;
  for (std::size_t p = kFileHeaderBytes; p < file.size();
       p += kChunkHeaderBytes + imc::protocol::load_u32(file.data() + p + 8)) {
    at.push_back(p);
  }
  return at;
}

}  // namespace

TEST_CASE("capture: encode and read give back every field and event") {
  const Capture c = sample_capture(180);
  const Bytes file = encode_capture(c, 50);
  const CaptureRead r = read_capture(file);
  REQUIRE(r.complete());
  CHECK(r.has_header);
  CHECK(r.capture == c);
  // INFO, SCEN, ceil(events / 50) EVTS, END.
  CHECK(r.intact_chunks == 2 + (c.events.size() + 49) / 50 + 1);
}

TEST_CASE("capture: the streaming writer produces the same bytes as the one-shot encoder") {
  const Capture c = sample_capture(120);
  CaptureWriter w(c.info, c.initial_scene, 50);
  Bytes streamed = w.take_bytes();
  for (const InputEvent& e : c.events) {
    REQUIRE(w.add(e).ok());
    const Bytes more = w.take_bytes();
    streamed.insert(streamed.end(), more.begin(), more.end());
  }
  w.finish();
  const Bytes more = w.take_bytes();
  streamed.insert(streamed.end(), more.begin(), more.end());
  CHECK(streamed == encode_capture(c, 50));
}

TEST_CASE("capture: the writer refuses events it could not replay") {
  CaptureWriter w({}, {}, 50);
  InputEvent e;
  e.time_us = 100;
  e.reply = "0 \n";
  REQUIRE(w.add(e).ok());
  e.time_us = 99;
  CHECK(w.add(e).error().message() == "capture event 1: time_us: expected >= 100, got 99");
  e.time_us = 100;
  e.reply = "no newline";
  CHECK(w.add(e).error().message() ==
        "capture event 1: reply: expected a line ending in '\\n', got 10 bytes without "
        "it");
  w.finish();
  e.reply = "0 \n";
  CHECK(w.add(e).error().message() ==
        "capture event 1: state: expected an open capture, got add() after finish()");
}

TEST_CASE("capture: truncated mid-chunk replays every event before that chunk") {
  const Capture c = sample_capture(200);
  const Bytes file = encode_capture(c, 50);
  const auto at = chunk_offsets(file);
  REQUIRE(at.size() >= 6);
  // Cut inside the payload of the fourth chunk (the second EVTS).
  Bytes cut(file.begin(), file.begin() + static_cast<long>(at[3] + kChunkHeaderBytes + 20));
  const std::uint32_t stored = imc::protocol::load_u32(file.data() + at[3] + 8);
  const CaptureRead r = read_capture(cut);
  REQUIRE(r.error.has_value());
  CHECK(r.error->message() == "capture chunk 3 at offset " + std::to_string(at[3]) +
                                  ": truncated body: need " + std::to_string(stored) +
                                  " bytes for payload, 20 left");
  CHECK(r.has_header);
  CHECK(r.intact_chunks == 3);
  REQUIRE(r.capture.events.size() == 50);
  CHECK(std::equal(r.capture.events.begin(), r.capture.events.end(), c.events.begin()));
}

TEST_CASE("capture: a missing end chunk is a truncation at the chunk boundary") {
  const Bytes file = encode_capture(sample_capture(60), 50);
  const auto at = chunk_offsets(file);
  const Bytes cut(file.begin(), file.begin() + static_cast<long>(at.back()));
  const CaptureRead r = read_capture(cut);
  REQUIRE(r.error.has_value());
  CHECK(r.error->message() == "capture chunk " + std::to_string(at.size() - 1) + " at offset " +
                                  std::to_string(at.back()) +
                                  ": truncated header: need 24 bytes for chunk header, 0 left");
  CHECK(r.capture.events.size() == sample_capture(60).events.size());
}

TEST_CASE("capture: a corrupt checksum stops the replay at that chunk") {
  const Capture c = sample_capture(200);
  Bytes file = encode_capture(c, 50);
  const auto at = chunk_offsets(file);
  file[at[4] + kChunkHeaderBytes + 5] ^= 0x01;
  const CaptureRead r = read_capture(file);
  REQUIRE(r.error.has_value());
  CHECK(r.error->message().rfind(
            "capture chunk 4 at offset " + std::to_string(at[4]) + ": bad checksum: stored 0x",
            0) == 0);
  CHECK(r.capture.events.size() == 100);
}

TEST_CASE("capture: bad magic and bad version name the field") {
  Bytes file = encode_capture(sample_capture(3), 50);
  Bytes bad = file;
  bad[5] = 'L';
  CHECK(read_capture(bad).error->message() ==
        "capture at offset 0: magic: expected \"IMC-CAPT\", got \"IMC-CLPT\"");
  CHECK_FALSE(read_capture(bad).has_header);
  bad = file;
  bad[8] = 9;
  CHECK(read_capture(bad).error->message() ==
        "capture at offset 8: unsupported version: expected 1..8, got 9");
}

TEST_CASE("capture: the session's start time round-trips; version 1 files still read") {
  Capture c = sample_capture(5);
  c.info.start_utc = "2026-12-12T09:30:05Z";
  const CaptureRead r = read_capture(encode_capture(c, 50));
  CHECK(r.complete());
  CHECK(r.version == kCaptureVersion);
  CHECK(r.capture == c);
  // The bundled captures were written as version 1 (no start time).
  auto old = read_file(std::string(IMC_SOURCE_DIR) + "/captures/pipe_sketch.capture");
  REQUIRE(old.ok());
  const CaptureRead v1 = read_capture(old.value());
  CHECK(v1.complete());
  CHECK(v1.version == 1);
  CHECK(v1.capture.info.start_utc.empty());
  CHECK(v1.capture.events.size() > 2900);
}

TEST_CASE("capture: a command log is not a capture") {
  ChunkWriter w(Magic{'I', 'M', 'C', '-', 'C', 'A', 'P', 'T'}, kCaptureVersion);
  w.add(kSceneChunk, Bytes{});
  const CaptureRead r = read_capture(w.bytes());
  CHECK(r.error->message() ==
        "capture chunk 0 at offset 16: type: expected \"INFO\", got \"SCEN\"");
}

TEST_CASE("capture: an event kind outside the format is named with its payload offset") {
  ChunkWriter w(kCaptureMagic, kCaptureVersion);
  Bytes info;
  imc::protocol::Writer iw(info);
  iw.u32("rate", 50);
  iw.f32("q", 0.04f);
  iw.string("a", "");
  iw.string("b", "");
  iw.string("c", "");
  iw.string("start_utc", "");  // version 2
  iw.u8("await_button", 0);    // version 3
  iw.u8("input_filter", 0);    // version 4
  for (int i = 0; i < 4; ++i) iw.u64("filter", 0);
  iw.u8("surface_cursor", 0);
  iw.u8("tool_selection", 0);
  iw.u8("cursor_mode", 0);
  iw.u8("landscape_cover_min", 0);
  iw.u8("gallery_after_write", 0);  // version 5
  iw.u8("scene_mode", 0);
  iw.u8("help_images", 0);    // version 6
  iw.u8("load_as_saved", 0);  // version 7
  iw.u8("pipe_edit", 0);      // version 8
  iw.f32("pipe_radius_m", 0.025f);
  w.add(kInfoChunk, info);
  w.add(kSceneChunk, Bytes{});
  Bytes events;
  imc::protocol::put_u32(events, 2);
  imc::protocol::put_u64(events, 10);
  events.push_back(2);  // a timeout: no body
  imc::protocol::put_u64(events, 20);
  events.push_back(9);  // offset 4 + 9 + 8 = 21
  w.add(kEventsChunk, events);
  const CaptureRead r = read_capture(w.bytes());
  CHECK(r.error->message() == "capture chunk 2 payload at offset 21: kind: expected 1..6, got 9");
  CHECK(r.capture.events.empty());  // a chunk counts whole or not at all
}

namespace {

// A capture file written chunk by chunk, as a writer of `version` would: INFO with the
// fields of that version, an empty SCEN, one EVTS chunk of `events` (already encoded,
// `count` of them), and END. when `end` is true.
Bytes handmade(std::uint32_t version, std::uint32_t count, const Bytes& events,
               std::uint64_t last_us, bool end = true) {
  ChunkWriter w(kCaptureMagic, version);
  Bytes info;
  imc::protocol::Writer iw(info);
  iw.u32("rate", 50);
  iw.f32("q", 0.04f);
  iw.string("a", "hand");
  iw.string("b", "made");
  iw.string("c", "");
  if (version >= 2) iw.string("start_utc", "2026-12-12T09:30:05Z");
  if (version >= 3) iw.u8("await_button", 1);
  w.add(kInfoChunk, info);
  w.add(kSceneChunk, Bytes{});
  Bytes payload;
  imc::protocol::put_u32(payload, count);
  payload.insert(payload.end(), events.begin(), events.end());
  w.add(kEventsChunk, payload);
  if (end) {
    Bytes e;
    imc::protocol::put_u64(e, count);
    imc::protocol::put_u64(e, last_us);
    imc::protocol::put_u32(e, 1);
    w.add(kEndChunk, e);
  }
  return w.bytes();
}

Bytes reply_event(std::uint64_t t) {
  Bytes b;
  imc::protocol::put_u64(b, t);
  b.push_back(1);
  const std::string line = "1 Target glasses [0,1.7,0][1,0,0,0]\n";
  imc::protocol::put_u32(b, static_cast<std::uint32_t>(line.size()));
  b.insert(b.end(), line.begin(), line.end());
  return b;
}

}  // namespace

TEST_CASE("capture: operator events (GUI tools and commands) and the joystick prompt round-trip") {
  Capture c = sample_capture(60);
  c.info.await_button = true;
  // Between tracking events, at the time of the event before them, as imc-master records.
  imc::protocol::InfoMessage chat;
  chat.text = "hello from the GUI";
  chat.color = {0.4f, 0.9f, 1.0f, 1.0f};
  chat.duration_ms = 8000;
  chat.seq = 77;             // check data is the master's business at submit:
  chat.pre_state_hash = 99;  // the event clears it
  const std::uint64_t t = c.events[10].time_us;
  c.events.insert(c.events.begin() + 11, operator_tool_event(t, 12));
  c.events.insert(c.events.begin() + 12, operator_command_event(t, chat));
  c.events.insert(c.events.begin() + 13,
                  operator_command_event(t, imc::protocol::ToggleDebugMesh{}));
  c.events.push_back(operator_tool_event(c.events.back().time_us, 3));
  REQUIRE(std::get<imc::protocol::InfoMessage>(c.events[12].command).seq == 0);
  REQUIRE(std::get<imc::protocol::InfoMessage>(c.events[12].command).pre_state_hash == 0);
  for (const std::uint32_t per_chunk : {1u, 7u, 50u}) {
    const CaptureRead r = read_capture(encode_capture(c, per_chunk));
    REQUIRE(r.complete());
    CHECK(r.version == kCaptureVersion);
    CHECK(r.capture == c);
  }
  // The streaming writer refuses a command the master does not submit.
  CaptureWriter w(c.info, {});
  InputEvent hello = operator_command_event(0, imc::protocol::Hello{});
  const auto refused = w.add(hello);
  REQUIRE_FALSE(refused.ok());
  CHECK(refused.error().message() ==
        "capture event 0: command: expected a replicated command, got HELLO");
  CHECK(w.add(operator_tool_event(0, 1)).ok());
}

TEST_CASE("capture: version 2 files still read (no prompt flag) and know no operator events") {
  const Bytes v2 = handmade(2, 1, reply_event(20000), 20000);
  const CaptureRead r = read_capture(v2);
  REQUIRE(r.complete());
  CHECK(r.version == 2);
  CHECK(r.capture.info.start_utc == "2026-12-12T09:30:05Z");
  CHECK_FALSE(r.capture.info.await_button);
  REQUIRE(r.capture.events.size() == 1);
  CHECK(r.capture.events[0].kind == EventKind::tracking_reply);
  // A version 3 file of the same content has the flag.
  CHECK(read_capture(handmade(3, 1, reply_event(20000), 20000)).capture.info.await_button);
  // Kind 4 did not exist in version 2: named as out of that version's range.
  Bytes tool;
  imc::protocol::put_u64(tool, 20000);
  tool.push_back(4);  // offset 4 + 8 = 12
  imc::protocol::put_u32(tool, 3);
  const CaptureRead old = read_capture(handmade(2, 1, tool, 20000));
  REQUIRE(old.error);
  CHECK(old.error->message() == "capture chunk 2 payload at offset 12: kind: expected 1..3, got 4");
  const CaptureRead now = read_capture(handmade(3, 1, tool, 20000));
  REQUIRE(now.complete());
  CHECK(now.capture.events[0] == operator_tool_event(20000, 3));
}

TEST_CASE("capture: a corrupt operator command names the chunk and the payload offset") {
  const Bytes good_cmd = imc::protocol::encode(imc::protocol::ToggleDebugMesh{});
  auto command_event = [](const Bytes& cmd) {
    Bytes b;
    imc::protocol::put_u64(b, 40000);
    b.push_back(5);
    imc::protocol::put_u32(b, static_cast<std::uint32_t>(cmd.size()));
    b.insert(b.end(), cmd.begin(), cmd.end());  // the command starts at 4 + 8 + 1 + 4 = 17
    return b;
  };
  {
    const CaptureRead r = read_capture(handmade(3, 1, command_event(good_cmd), 40000));
    REQUIRE(r.complete());
    CHECK(std::holds_alternative<imc::protocol::ToggleDebugMesh>(r.capture.events[0].command));
  }
  Bytes bad_category = good_cmd;
  bad_category[0] = 0x7e;
  CaptureRead r = read_capture(handmade(3, 1, command_event(bad_category), 40000));
  REQUIRE(r.error);
  CHECK(r.error->message() == "capture chunk 2 payload at offset 17: unknown category 126");
  CHECK(r.capture.events.empty());
  // A command cut short: its last field (INFO_FIXED's flag, at 17 + 2 + 8 + 8 = 35) is missing.
  Bytes short_cmd = imc::protocol::encode(imc::protocol::InfoFixed{.fixed = true});
  short_cmd.pop_back();
  r = read_capture(handmade(3, 1, command_event(short_cmd), 40000));
  REQUIRE(r.error);
  CHECK(r.error->message() ==
        "capture chunk 2 payload at offset 35: truncated body: need 1 bytes for command fixed, 0 "
        "left");
  // A session command is no operator input.
  r = read_capture(handmade(
      3, 1, command_event(imc::protocol::encode(imc::protocol::SnapshotRequest{})), 40000));
  REQUIRE(r.error);
  CHECK(r.error->message() ==
        "capture chunk 2 payload at offset 17: command: expected a replicated command, got "
        "SNAPSHOT_REQUEST");
}

TEST_CASE("capture: version 8 records pipe editing; older files read with it off") {
  Capture c = sample_capture(5);
  c.info.pipe_edit = true;
  c.info.pipe_radius_m = 0.03125f;
  const CaptureRead r = read_capture(encode_capture(c, 50));
  REQUIRE(r.complete());
  CHECK(r.version == kCaptureVersion);
  CHECK(r.capture == c);
  auto old = read_file(std::string(IMC_SOURCE_DIR) + "/captures/scene_session.capture");
  REQUIRE(old.ok());
  const CaptureRead o = read_capture(old.value());
  CHECK(o.version == 5);
  CHECK_FALSE(o.capture.info.pipe_edit);
  CHECK(o.capture.info.pipe_radius_m == 0.025f);
}

TEST_CASE("capture: version 4 records the input settings; older files read without the filter") {
  Capture c = sample_capture(5);
  c.info.input_filter = true;
  c.info.filter_min_cutoff_hz = 0.25;
  c.info.filter_beta_s_per_m = 12.5;
  c.info.filter_d_cutoff_hz = 2.0;
  c.info.filter_speed_floor_m_per_s = 0.0625;
  c.info.surface_cursor = true;
  c.info.tool_selection = 1;
  c.info.cursor_mode = 1;
  c.info.landscape_cover_min = true;
  c.info.gallery_after_write = true;  // version 5
  c.info.scene_mode = true;
  c.info.help_images = true;    // version 6
  c.info.load_as_saved = true;  // version 7
  const CaptureRead r = read_capture(encode_capture(c, 50));
  REQUIRE(r.complete());
  CHECK(r.version == kCaptureVersion);
  CHECK(r.capture == c);
  // Every bundled capture predates version 4: no filter, no surface cursor, touch.
  for (const char* name : {"pipe_sketch", "blob_animal", "undo_session", "dtrack_pipes"}) {
    auto old = read_file(std::string(IMC_SOURCE_DIR) + "/captures/" + name + ".capture");
    REQUIRE(old.ok());
    const CaptureRead o = read_capture(old.value());
    CHECK(o.version < 4);
    CHECK_FALSE(o.capture.info.input_filter);
    CHECK_FALSE(o.capture.info.surface_cursor);
    CHECK(o.capture.info.tool_selection == 0);
    CHECK(o.capture.info.cursor_mode == 0);
  }
}
