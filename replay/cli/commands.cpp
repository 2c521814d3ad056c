#include "replay/cli/commands.h"

#include <cstdio>
#include <optional>
#include <sstream>
#include <string_view>

#include "config/config.h"
#include "protocol/bytes.h"
#include "record/capture.h"
#include "record/command_log.h"
#include "record/file_io.h"
#include "replay/cli/engine_commands.h"
#include "replay/dtrack_capture.h"
#include "replay/input_chain.h"
#include "replay/log.h"
#include "replay/script_capture.h"
#include "tracksim/script.h"

namespace imc::replay::cli {

namespace {

enum class FileKind { capture, command_log, unknown };

FileKind kind_of(const protocol::Bytes& b) {
  if (b.size() >= 8 &&
      std::equal(record::kCaptureMagic.begin(), record::kCaptureMagic.end(), b.begin()))
    return FileKind::capture;
  if (b.size() >= 8 &&
      std::equal(record::kCommandLogMagic.begin(), record::kCommandLogMagic.end(), b.begin())) {
    return FileKind::command_log;
  }
  return FileKind::unknown;
}

std::optional<protocol::Bytes> load(const std::string& path) {
  auto r = record::read_file(path);
  if (!r) {
    log(Level::error, r.error().message());
    return std::nullopt;
  }
  return std::move(r.value());
}

std::string file_name(const std::string& path) {
  const auto slash = path.find_last_of("/\\");
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// Reads a capture; damage is reported and the intact part returned (nullopt when
// not even the header survived).
std::optional<record::CaptureRead> load_capture(const std::string& path, int& status) {
  auto bytes = load(path);
  if (!bytes) {
    status = kExitUsage;
    return std::nullopt;
  }
  record::CaptureRead r = record::read_capture(*bytes);
  if (r.error) {
    log(Level::error, path + ": " + r.error->message() + " (replaying the " +
                          std::to_string(r.capture.events.size()) + " events before it)");
    status = kExitDamaged;
    if (!r.has_header) return std::nullopt;
  }
  return r;
}

// record-script --dtrack: the stream as imc-tracksim --dtrack would send it with this
// configuration.
tracksim::DtrackStreamOptions dtrack_stream(const RecordOptions& o, const config::Config& c) {
  const config::DtrackConfig& d = c.dtrack;
  tracksim::DtrackStreamOptions s;
  s.frame_rate_hz = static_cast<std::uint32_t>(d.frame_rate_hz);
  s.faults = {o.dtrack_duplicate_ppm, o.dtrack_reorder_ppm, o.dtrack_seed};
  s.mapping.rotation = d.rotation;
  s.mapping.translation_m = d.translation_m;
  s.mapping.head_body = d.head_body;
  s.mapping.wand_flystick = d.wand_flystick;
  s.mapping.buttons = {d.buttons.trigger, d.buttons.pull_out, d.buttons.cursor_up,
                       d.buttons.push_in, d.buttons.cursor_down};
  s.mapping.cursor_axis = d.cursor_axis;
  return s;
}

// The capture of `o`: through the thesis protocol's replies or the DTrack path.
base::Result<record::Capture> record_capture(const RecordOptions& o,
                                             const tracksim::TrackSimScript& script,
                                             const config::Config& config,
                                             record::CaptureInfo info) {
  if (!o.dtrack) return capture_from_script(script, std::move(info), o.seconds);
  auto made =
      capture_from_script_dtrack(script, std::move(info), o.seconds, dtrack_stream(o, config));
  if (!made) return std::move(made).error();
  const auto& s = made->sent;
  const auto& r = made->received;
  log(Level::info, "dtrack: " + std::to_string(s.datagrams) + " datagrams (" +
                       std::to_string(s.dropped) + " dropped, " + std::to_string(s.duplicated) +
                       " duplicated, " + std::to_string(s.reordered) + " reordered), " +
                       std::to_string(r.frames) + " frames (" + std::to_string(r.late) + " late, " +
                       std::to_string(r.duplicates) + " duplicates, " + std::to_string(r.lost) +
                       " lost)");
  return std::move(made->capture);
}

std::string input_line(const std::vector<InputLink>& links) {
  return "input events=" + std::to_string(links.size()) +
         " hash=" + protocol::hex64(links.empty() ? 0 : links.back().hash);
}

}  // namespace

int record_script(const RecordOptions& o) {
  auto text = load(o.script_path);
  if (!text) return kExitUsage;
  const std::string_view script_text(reinterpret_cast<const char*>(text->data()), text->size());
  auto script = tracksim::TrackSimScript::parse(script_text, o.script_path);
  if (!script.ok()) {
    log(Level::error, script.error().message());
    return kExitUsage;
  }
  const std::string config_path = o.config_path.empty() ? IMC_DEFAULT_CONFIG : o.config_path;
  auto config_bytes = load(config_path);
  if (!config_bytes) return kExitUsage;
  record::CaptureInfo info;
  info.config_toml.assign(config_bytes->begin(), config_bytes->end());
  const auto config = config::load_string(info.config_toml, config_path);
  if (!config.ok()) {
    log(Level::error, config.error().message());
    return kExitUsage;
  }
  info.quality_edge_length_m = static_cast<float>(config->quality_edge_length_m);
  info.tracking_rate_hz = static_cast<std::uint32_t>(config->tracking_rate_hz);
  info.session_name = o.name.empty() ? file_name(o.script_path) : o.name;
  info.source = "imc-replay record-script " + std::string(o.dtrack ? "--dtrack " : "") +
                file_name(o.script_path);
  auto capture = record_capture(o, script.value(), config.value(), info);
  if (!capture) {
    log(Level::error, capture.error().message());
    return kExitUsage;
  }
  const protocol::Bytes out = record::encode_capture(capture.value());
  if (auto s = record::write_file(o.out_path, out); !s) {
    log(Level::error, s.error().message());
    return kExitUsage;
  }
  std::printf("%s: %zu events, %.1f s, %zu bytes\n", o.out_path.c_str(),
              capture.value().events.size(), o.seconds, out.size());
  return kExitOk;
}

int info(const std::string& path, bool json) {
  auto bytes = load(path);
  if (!bytes) return kExitUsage;
  if (kind_of(*bytes) == FileKind::command_log) {
    const record::CommandLogRead r = record::read_command_log(*bytes);
    const std::uint64_t last = r.log.entries.empty() ? 0 : r.log.entries.back().seq();
    if (json) {
      std::printf(
          "{\"kind\":\"command_log\",\"commands\":%zu,\"keyframes\":%zu,\"last_seq\":%llu,"
          "\"intact\":%s}\n",
          r.log.entries.size(), r.log.keyframes.size(), static_cast<unsigned long long>(last),
          r.complete() ? "true" : "false");
    } else {
      std::printf("command log %s: session '%s', %zu commands (last seq %llu), %zu keyframes\n",
                  path.c_str(), r.log.session_name.c_str(), r.log.entries.size(),
                  static_cast<unsigned long long>(last), r.log.keyframes.size());
    }
    if (r.error) log(Level::error, path + ": " + r.error->message());
    return r.error ? kExitDamaged : kExitOk;
  }
  const record::CaptureRead r = record::read_capture(*bytes);
  std::size_t replies = 0, timeouts = 0, joystick = 0, operator_events = 0;
  for (const record::InputEvent& e : r.capture.events) {
    replies += e.kind == record::EventKind::tracking_reply;
    timeouts += e.kind == record::EventKind::tracking_timeout;
    joystick += e.kind == record::EventKind::joystick;
    operator_events += record::is_operator_event(e);
  }
  const char* prompt = r.capture.info.await_button ? "true" : "false";
  const double seconds = r.capture.events.empty() ? 0.0 : r.capture.events.back().time_us / 1e6;
  if (json) {
    std::printf(
        "{\"kind\":\"capture\",\"session\":\"%s\",\"events\":%zu,\"replies\":%zu,\"timeouts\":%zu,"
        "\"joystick\":%zu,\"operator\":%zu,\"await_button\":%s,\"seconds\":%.3f,\"rate_hz\":%u,"
        "\"version\":%u,"
        "\"start_utc\":\"%s\",\"intact\":%s}\n",
        r.capture.info.session_name.c_str(), r.capture.events.size(), replies, timeouts, joystick,
        operator_events, prompt, seconds, r.capture.info.tracking_rate_hz, r.version,
        r.capture.info.start_utc.c_str(), r.complete() ? "true" : "false");
  } else {
    std::printf(
        "capture %s: session '%s' (%s), %.2f s at %u Hz: %zu replies, %zu timeouts, %zu joystick "
        "events, "
        "%zu operator events, initial scene %zu bytes, quality %g m, version %u, started %s%s\n",
        path.c_str(), r.capture.info.session_name.c_str(), r.capture.info.source.c_str(), seconds,
        r.capture.info.tracking_rate_hz, replies, timeouts, joystick, operator_events,
        r.capture.initial_scene.size(), static_cast<double>(r.capture.info.quality_edge_length_m),
        r.version,
        r.capture.info.start_utc.empty() ? "(no start time)" : r.capture.info.start_utc.c_str(),
        r.capture.info.await_button ? ", joystick prompt at start" : "");
  }
  if (r.error) log(Level::error, path + ": " + r.error->message());
  return r.error ? kExitDamaged : kExitOk;
}

int chain(const ChainOptions& o) {
  auto bytes = load(o.path);
  if (!bytes) return kExitUsage;
  if (kind_of(*bytes) == FileKind::command_log) {
    const record::CommandLogRead r = record::read_command_log(*bytes);
    std::printf("initial hash=%s\n", protocol::hex64(r.log.initial_hash).c_str());
    for (const record::LogEntry& e : r.log.entries) {
      std::printf("seq %llu %s %s\n", static_cast<unsigned long long>(e.seq()),
                  std::string(protocol::command_name(e.command)).c_str(),
                  protocol::hex64(e.post_hash).c_str());
    }
    if (r.error) {
      log(Level::error, o.path + ": " + r.error->message());
      return kExitDamaged;
    }
    return kExitOk;
  }
  int status = kExitOk;
  if (!o.input) {
    std::vector<std::string> lines;
    std::string final_line;
    if (!master_chain_lines(o.path, lines, final_line, status)) return status;
    for (const std::string& line : lines) std::printf("%s\n", line.c_str());
    std::printf("%s\n", final_line.c_str());
    return status;
  }
  auto r = load_capture(o.path, status);
  if (!r) return status;
  const auto links = input_chain(r->capture);
  for (const InputLink& l : links) {
    std::printf("event %llu t=%llu %s%s\n", static_cast<unsigned long long>(l.index),
                static_cast<unsigned long long>(l.time_us), protocol::hex64(l.hash).c_str(),
                l.malformed ? " malformed" : "");
  }
  std::printf("%s\n", input_line(links).c_str());
  return status;
}

int verify(const VerifyOptions& o) {
  std::string hash_path = o.hash_path;
  if (hash_path.empty()) {
    hash_path = o.capture_path;
    const std::string ext = ".capture";
    if (hash_path.size() > ext.size() &&
        hash_path.compare(hash_path.size() - ext.size(), ext.size(), ext) == 0) {
      hash_path.resize(hash_path.size() - ext.size());
    }
    hash_path += ".hash";
  }
  int status = kExitOk;
  auto r = load_capture(o.capture_path, status);
  if (!r || status != kExitOk) return status == kExitOk ? kExitUsage : status;
  std::vector<std::string> computed{input_line(input_chain(r->capture))};
  // The expected lines, read first: the master's chain is computed only when the file
  // holds a "final" line (or when writing one).
  std::string expected_text;
  if (!o.write) {
    auto expected_bytes = load(hash_path);
    if (!expected_bytes) return kExitUsage;
    expected_text.assign(expected_bytes->begin(), expected_bytes->end());
  }
  const bool wants_final = o.write ? !o.input_only
                                   : expected_text.find("\nfinal ") != std::string::npos ||
                                         expected_text.rfind("final ", 0) == 0;
  if (wants_final) {
    std::vector<std::string> lines;
    std::string final_line;
    if (!master_chain_lines(o.capture_path, lines, final_line, status)) return status;
    computed.push_back(final_line);
  }
  if (o.write) {
    std::string text =
        "# Expected hashes of " + file_name(o.capture_path) + " (imc-replay verify).\n";
    for (const std::string& line : computed) text += line + "\n";
    if (auto s = record::write_file(
            hash_path, std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
        !s) {
      log(Level::error, s.error().message());
      return kExitUsage;
    }
    std::printf("wrote %s\n", hash_path.c_str());
    return kExitOk;
  }
  std::istringstream expected(expected_text);
  std::string line;
  std::size_t checked = 0;
  int lineno = 0;
  while (std::getline(expected, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    const std::string key = line.substr(0, line.find(' '));
    bool found = false;
    for (const std::string& c : computed) {
      if (c.substr(0, c.find(' ')) != key) continue;
      found = true;
      if (c != line) {
        std::printf("%s: MISMATCH: %s:%d expects '%s', replay gives '%s'\n", o.capture_path.c_str(),
                    hash_path.c_str(), lineno, line.c_str(), c.c_str());
        return kExitMismatch;
      }
      ++checked;
    }
    if (!found) {
      std::printf("%s: %s:%d: '%s' cannot be checked by this build\n", o.capture_path.c_str(),
                  hash_path.c_str(), lineno, line.c_str());
      return kExitMismatch;
    }
  }
  if (checked == 0) {
    std::printf("%s: %s holds no hash to check\n", o.capture_path.c_str(), hash_path.c_str());
    return kExitMismatch;
  }
  for (const std::string& c : computed)
    std::printf("%s: ok %s\n", o.capture_path.c_str(), c.c_str());
  return kExitOk;
}

}  // namespace imc::replay::cli
