#include "record/capture.h"

#include <bit>

#include "protocol/bytes.h"

namespace imc::record {

using base::ErrorKind;

namespace {

constexpr std::uint32_t kMinEventBytes = 9;  // u64 time + u8 kind

protocol::Limits payload_limits() {
  protocol::Limits l;
  l.max_string_bytes = kMaxChunkBytes;
  l.max_blob_bytes = kMaxChunkBytes;
  l.max_list_items = kMaxChunkBytes / kMinEventBytes;
  return l;
}

std::uint8_t last_kind(std::uint32_t version) {
  return version >= 5 ? kLastEventKind : version >= 3 ? 5 : 3;
}

void write_event(protocol::Writer& w, const InputEvent& e) {
  w.u64("time_us", e.time_us);
  w.u8("kind", static_cast<std::uint8_t>(e.kind));
  switch (e.kind) {
    case EventKind::tracking_reply:
      w.string("reply", e.reply);
      break;
    case EventKind::tracking_timeout:
      break;
    case EventKind::joystick:
      w.u8("device", e.joystick.device);
      w.u8("button", e.joystick.button);
      w.f32("value", e.joystick.value);
      break;
    case EventKind::operator_tool:
      w.u32("tool", e.tool);
      break;
    case EventKind::operator_command:
    case EventKind::library_mesh:
      w.blob("command", protocol::encode(e.command));
      break;
  }
}

// An operator command as the reader accepts it: a whole replicated command (errors name
// the payload offset of the byte that was wrong).
bool read_command(protocol::Reader& r, protocol::Command& out) {
  const std::uint64_t at = r.offset() + 4;  // after the u32 length
  std::vector<std::uint8_t> bytes;
  if (!r.blob("command", bytes)) return false;
  protocol::DecodeOptions options;
  options.base_offset = at;
  auto decoded = protocol::decode(bytes, options);
  if (!decoded) return r.fail(nested_error(decoded.error(), r.context(), "command"));
  if (!protocol::is_replicated(decoded.value())) {
    return r.fail_at(at, ErrorKind::bad_value, "command", "a replicated command",
                     std::string(protocol::command_name(decoded.value())));
  }
  out = std::move(decoded.value());
  return true;
}

bool read_event(protocol::Reader& r, InputEvent& e, std::uint32_t version) {
  r.u64("time_us", e.time_us);
  const std::uint64_t at = r.offset();
  std::uint8_t kind = 0;
  if (!r.u8("kind", kind)) return false;
  const std::uint8_t last = last_kind(version);
  if (kind < 1 || kind > last) {
    return r.fail_at(at, ErrorKind::bad_value, "kind", "1.." + std::to_string(last),
                     std::to_string(kind));
  }
  e.kind = static_cast<EventKind>(kind);
  switch (e.kind) {
    case EventKind::tracking_reply:
      return r.string("reply", e.reply);
    case EventKind::tracking_timeout:
      return true;
    case EventKind::joystick:
      r.u8("device", e.joystick.device);
      r.u8("button", e.joystick.button);
      return r.f32("value", e.joystick.value);
    case EventKind::operator_tool:
      return r.u32("tool", e.tool);
    case EventKind::operator_command:
      return read_command(r, e.command);
    case EventKind::library_mesh:
      if (!read_command(r, e.command)) return false;
      if (!std::holds_alternative<protocol::LoadMesh>(e.command))
        return r.fail_at(at, ErrorKind::bad_value, "command", "a LOAD_MESH",
                         std::string(protocol::command_name(e.command)));
      return true;
  }
  return false;
}

}  // namespace

InputEvent operator_tool_event(std::uint64_t time_us, std::uint32_t tool) {
  InputEvent e;
  e.time_us = time_us;
  e.kind = EventKind::operator_tool;
  e.tool = tool;
  return e;
}

InputEvent library_mesh_event(std::uint64_t time_us, protocol::MeshFormat format, std::string name,
                              protocol::Bytes bytes) {
  InputEvent e;
  e.time_us = time_us;
  e.kind = EventKind::library_mesh;
  e.command =
      protocol::LoadMesh{.format = format, .name = std::move(name), .bytes = std::move(bytes)};
  return e;
}

InputEvent operator_command_event(std::uint64_t time_us, protocol::Command command) {
  InputEvent e;
  e.time_us = time_us;
  e.kind = EventKind::operator_command;
  protocol::set_check_data(command, 0, 0);
  e.command = std::move(command);
  return e;
}

namespace {
void read_f64(protocol::Reader& r, const char* field, double& v) {
  std::uint64_t bits = 0;
  if (r.u64(field, bits)) v = std::bit_cast<double>(bits);
}

void read_input_settings(protocol::Reader& r, CaptureInfo& info) {
  r.boolean("input_filter", info.input_filter);
  read_f64(r, "filter_min_cutoff_hz", info.filter_min_cutoff_hz);
  read_f64(r, "filter_beta_s_per_m", info.filter_beta_s_per_m);
  read_f64(r, "filter_d_cutoff_hz", info.filter_d_cutoff_hz);
  read_f64(r, "filter_speed_floor_m_per_s", info.filter_speed_floor_m_per_s);
  r.boolean("surface_cursor", info.surface_cursor);
  auto zero_or_one = [&r](const char* field, const char* expected, std::uint8_t& out) {
    const std::uint64_t at = r.offset();
    std::uint8_t v = 0;
    if (!r.u8(field, v)) return;
    if (v > 1) {
      r.fail_at(at, base::ErrorKind::bad_value, field, expected, std::to_string(v));
      return;
    }
    out = v;
  };
  zero_or_one("tool_selection", "0 (touch) or 1 (point)", info.tool_selection);
  zero_or_one("cursor_mode", "0 (eye line) or 1 (joystick rotation)", info.cursor_mode);
  r.boolean("landscape_cover_min", info.landscape_cover_min);
}
}  // namespace

CaptureWriter::CaptureWriter(const CaptureInfo& info, std::span<const std::uint8_t> initial_scene,
                             std::uint32_t events_per_chunk)
    : chunks_(kCaptureMagic, kCaptureVersion), events_(kEventsChunk, events_per_chunk) {
  Bytes payload;
  protocol::Writer w(payload);
  w.u32("tracking_rate_hz", info.tracking_rate_hz);
  w.f32("quality_edge_length_m", info.quality_edge_length_m);
  w.string("session_name", info.session_name);
  w.string("source", info.source);
  w.string("config_toml", info.config_toml);
  w.string("start_utc", info.start_utc);
  w.u8("await_button", info.await_button ? 1 : 0);
  w.boolean("input_filter", info.input_filter);
  w.u64("filter_min_cutoff_hz", std::bit_cast<std::uint64_t>(info.filter_min_cutoff_hz));
  w.u64("filter_beta_s_per_m", std::bit_cast<std::uint64_t>(info.filter_beta_s_per_m));
  w.u64("filter_d_cutoff_hz", std::bit_cast<std::uint64_t>(info.filter_d_cutoff_hz));
  w.u64("filter_speed_floor_m_per_s",
        std::bit_cast<std::uint64_t>(info.filter_speed_floor_m_per_s));
  w.boolean("surface_cursor", info.surface_cursor);
  w.u8("tool_selection", info.tool_selection);
  w.u8("cursor_mode", info.cursor_mode);
  w.boolean("landscape_cover_min", info.landscape_cover_min);
  w.boolean("gallery_after_write", info.gallery_after_write);
  w.boolean("scene_mode", info.scene_mode);
  w.boolean("help_images", info.help_images);
  w.boolean("load_as_saved", info.load_as_saved);
  w.boolean("pipe_edit", info.pipe_edit);
  w.f32("pipe_radius_m", info.pipe_radius_m);
  chunks_.add(kInfoChunk, payload);
  chunks_.add(kSceneChunk, initial_scene);
}

base::Status CaptureWriter::add(const InputEvent& event) {
  auto refuse = [&](std::string field, std::string expected, std::string got) {
    return base::Error{ErrorKind::bad_value,
                       "capture event " + std::to_string(event_count_),
                       {},
                       std::move(field),
                       std::move(expected),
                       std::move(got)};
  };
  if (finished_) return refuse("state", "an open capture", "add() after finish()");
  if (event.time_us < last_time_us_) {
    return refuse("time_us", ">= " + std::to_string(last_time_us_), std::to_string(event.time_us));
  }
  const auto kind = static_cast<std::uint8_t>(event.kind);
  if (kind < 1 || kind > kLastEventKind) {
    return refuse("kind", "1.." + std::to_string(kLastEventKind), std::to_string(kind));
  }
  if (event.kind == EventKind::operator_command && !protocol::is_replicated(event.command)) {
    return refuse("command", "a replicated command",
                  std::string(protocol::command_name(event.command)));
  }
  if (event.kind == EventKind::library_mesh &&
      !std::holds_alternative<protocol::LoadMesh>(event.command)) {
    return refuse("command", "a LOAD_MESH", std::string(protocol::command_name(event.command)));
  }
  if (event.kind == EventKind::tracking_reply &&
      (event.reply.empty() || event.reply.back() != '\n')) {
    return refuse("reply", "a line ending in '\\n'",
                  std::to_string(event.reply.size()) + " bytes without it");
  }
  protocol::Writer w(events_.records());
  write_event(w, event);
  last_time_us_ = event.time_us;
  ++event_count_;
  if (events_.added(chunks_)) ++event_chunks_;
  return base::Ok{};
}

void CaptureWriter::finish() {
  if (finished_) return;
  if (events_.flush(chunks_)) ++event_chunks_;
  Bytes payload;
  protocol::put_u64(payload, event_count_);
  protocol::put_u64(payload, last_time_us_);
  protocol::put_u32(payload, event_chunks_);
  chunks_.add(kEndChunk, payload);
  finished_ = true;
}

Bytes encode_capture(const Capture& capture, std::uint32_t events_per_chunk) {
  CaptureWriter w(capture.info, capture.initial_scene, events_per_chunk);
  for (const InputEvent& e : capture.events) {
    // Unwritable events are a caller bug; encode_capture is for well-formed values.
    if (!w.add(e)) break;
  }
  w.finish();
  return w.take_bytes();
}

CaptureRead read_capture(std::span<const std::uint8_t> file) {
  CaptureRead out;
  ChunkReader chunks(file, kCaptureMagic, kCaptureVersion, "capture", kOldestCaptureVersion);
  std::uint32_t event_chunks = 0;
  bool ended = false;
  auto stop = [&](base::Error e) {
    out.error = std::move(e);
    return out;
  };
  while (true) {
    auto next = chunks.next();
    if (!next) return stop(next.error());
    if (!next.value()) break;
    const Chunk& c = *next.value();
    out.version = chunks.file_version();
    const std::string where = "capture chunk " + std::to_string(c.index);
    auto wrong = [&](std::string field, std::string expected, std::string got) {
      return chunk_error("capture", c.index, c.offset, ErrorKind::bad_value, std::move(field),
                         std::move(expected), std::move(got));
    };
    const std::uint32_t expected_type = c.index == 0 ? kInfoChunk : c.index == 1 ? kSceneChunk : 0;
    if (ended) return stop(wrong("type", "the end of the file", chunk_type_name(c.type)));
    if (expected_type && c.type != expected_type) {
      return stop(wrong("type", chunk_type_name(expected_type), chunk_type_name(c.type)));
    }
    if (!expected_type && c.type != kEventsChunk && c.type != kEndChunk) {
      return stop(wrong("type", chunk_type_name(kEventsChunk) + " or " + chunk_type_name(kEndChunk),
                        chunk_type_name(c.type)));
    }
    protocol::Reader r(c.payload, where + " payload", 0, payload_limits());
    if (c.type == kInfoChunk) {
      CaptureInfo& info = out.capture.info;
      r.u32("tracking_rate_hz", info.tracking_rate_hz);
      r.f32("quality_edge_length_m", info.quality_edge_length_m);
      r.string("session_name", info.session_name);
      r.string("source", info.source);
      r.string("config_toml", info.config_toml);
      if (chunks.file_version() >= 2) r.string("start_utc", info.start_utc);
      if (chunks.file_version() >= 3) r.boolean("await_button", info.await_button);
      if (chunks.file_version() >= 4) read_input_settings(r, info);
      if (chunks.file_version() >= 5) {
        r.boolean("gallery_after_write", info.gallery_after_write);
        r.boolean("scene_mode", info.scene_mode);
      }
      if (chunks.file_version() >= 6) r.boolean("help_images", info.help_images);
      if (chunks.file_version() >= 7) r.boolean("load_as_saved", info.load_as_saved);
      if (chunks.file_version() >= 8) {
        r.boolean("pipe_edit", info.pipe_edit);
        r.f32("pipe_radius_m", info.pipe_radius_m);
      }
      if (r.ok()) r.expect_end("info");
    } else if (c.type == kSceneChunk) {
      out.capture.initial_scene = c.payload;
      out.has_header = true;
    } else if (c.type == kEventsChunk) {
      std::uint32_t n = 0;
      r.count("events", n, kMinEventBytes);
      std::vector<InputEvent> events(r.ok() ? n : 0);
      std::uint64_t last = out.capture.events.empty() ? 0 : out.capture.events.back().time_us;
      for (std::uint32_t i = 0; i < n && r.ok(); ++i) {
        const std::uint64_t at = r.offset();
        if (read_event(r, events[i], chunks.file_version()) && events[i].time_us < last) {
          r.fail_at(at, ErrorKind::bad_value, "event " + std::to_string(i) + " time_us",
                    ">= " + std::to_string(last), std::to_string(events[i].time_us));
        }
        last = events[i].time_us;
      }
      if (r.ok() && r.expect_end("events")) {
        out.capture.events.insert(out.capture.events.end(), std::make_move_iterator(events.begin()),
                                  std::make_move_iterator(events.end()));
        ++event_chunks;
      }
    } else {
      std::uint64_t count = 0, duration = 0;
      std::uint32_t nchunks = 0;
      r.u64("event_count", count);
      r.u64("duration_us", duration);
      r.u32("event_chunks", nchunks);
      if (r.ok() && r.expect_end("end chunk")) {
        const std::uint64_t have = out.capture.events.size();
        const std::uint64_t last = have ? out.capture.events.back().time_us : 0;
        if (count != have)
          return stop(wrong("event_count", std::to_string(have), std::to_string(count)));
        if (duration != last)
          return stop(wrong("duration_us", std::to_string(last), std::to_string(duration)));
        if (nchunks != event_chunks) {
          return stop(wrong("event_chunks", std::to_string(event_chunks), std::to_string(nchunks)));
        }
        ended = true;
      }
    }
    if (!r.ok()) return stop(r.error());
    out.intact_chunks = c.index + 1;
  }
  if (!ended) {
    return stop(chunk_error("capture", chunks.chunks_read(), chunks.offset(),
                            ErrorKind::truncated_header, "chunk header",
                            std::to_string(kChunkHeaderBytes), "0"));
  }
  return out;
}

}  // namespace imc::record
