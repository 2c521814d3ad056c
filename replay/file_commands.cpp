#include "replay/file_commands.h"

#include <algorithm>
#include <array>
#include <bit>
#include <set>
#include <sstream>
#include <string_view>

#include "master/master_replay.h"
#include "protocol/bytes.h"
#include "record/command_log.h"
#include "record/file_io.h"
#include "replay/chain_json.h"
#include "replay/dtrack_capture.h"
#include "replay/input_chain.h"
#include "replay/script_capture.h"
#include "tracksim/script.h"

namespace imc::replay {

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

std::string input_line(const std::vector<InputLink>& links) {
  return "input events=" + std::to_string(links.size()) +
         " hash=" + protocol::hex64(links.empty() ? 0 : links.back().hash);
}

int info_command_log(const std::string& path, const protocol::Bytes& bytes, bool json,
                     std::FILE* out) {
  const record::CommandLogRead r = record::read_command_log(bytes);
  const std::uint64_t last = r.log.entries.empty() ? 0 : r.log.entries.back().seq();
  if (json) {
    std::fprintf(out,
                 "{\"kind\":\"command_log\",\"commands\":%zu,\"keyframes\":%zu,\"last_seq\":%llu,"
                 "\"intact\":%s}\n",
                 r.log.entries.size(), r.log.keyframes.size(),
                 static_cast<unsigned long long>(last), r.complete() ? "true" : "false");
  } else {
    std::fprintf(out, "command log %s: session '%s', %zu commands (last seq %llu), %zu keyframes\n",
                 path.c_str(), r.log.session_name.c_str(), r.log.entries.size(),
                 static_cast<unsigned long long>(last), r.log.keyframes.size());
  }
  if (r.error) log(Level::error, path + ": " + r.error->message());
  return r.error ? kExitDamaged : kExitOk;
}

int info_capture(const std::string& path, const protocol::Bytes& bytes, bool json, std::FILE* out) {
  const record::CaptureRead r = record::read_capture(bytes);
  std::size_t replies = 0, timeouts = 0, joystick = 0, operator_events = 0;
  for (const record::InputEvent& e : r.capture.events) {
    replies += e.kind == record::EventKind::tracking_reply;
    timeouts += e.kind == record::EventKind::tracking_timeout;
    joystick += e.kind == record::EventKind::joystick;
    operator_events += record::is_operator_event(e);
  }
  const record::CaptureInfo& ci = r.capture.info;
  const double seconds = r.capture.events.empty() ? 0.0 : r.capture.events.back().time_us / 1e6;
  if (json) {
    std::fprintf(
        out,
        "{\"kind\":\"capture\",\"session\":\"%s\",\"events\":%zu,\"replies\":%zu,\"timeouts\":%zu,"
        "\"joystick\":%zu,\"operator\":%zu,\"await_button\":%s,\"seconds\":%.3f,\"rate_hz\":%u,"
        "\"version\":%u,\"start_utc\":\"%s\",\"intact\":%s}\n",
        ci.session_name.c_str(), r.capture.events.size(), replies, timeouts, joystick,
        operator_events, ci.await_button ? "true" : "false", seconds, ci.tracking_rate_hz,
        r.version, ci.start_utc.c_str(), r.complete() ? "true" : "false");
  } else {
    std::fprintf(
        out,
        "capture %s: session '%s' (%s), %.2f s at %u Hz: %zu replies, %zu timeouts, %zu joystick "
        "events, %zu operator events, initial scene %zu bytes, quality %g m, version %u, started "
        "%s%s\n",
        path.c_str(), ci.session_name.c_str(), ci.source.c_str(), seconds, ci.tracking_rate_hz,
        replies, timeouts, joystick, operator_events, r.capture.initial_scene.size(),
        static_cast<double>(ci.quality_edge_length_m), r.version,
        ci.start_utc.empty() ? "(no start time)" : ci.start_utc.c_str(),
        ci.await_button ? ", joystick prompt at start" : "");
  }
  if (r.error) log(Level::error, path + ": " + r.error->message());
  return r.error ? kExitDamaged : kExitOk;
}

int chain_command_log(const std::string& path, const protocol::Bytes& bytes, std::FILE* out) {
  const record::CommandLogRead r = record::read_command_log(bytes);
  std::fprintf(out, "initial hash=%s\n", protocol::hex64(r.log.initial_hash).c_str());
  for (const record::LogEntry& e : r.log.entries) {
    std::fprintf(out, "seq %llu %s %s\n", static_cast<unsigned long long>(e.seq()),
                 std::string(protocol::command_name(e.command)).c_str(),
                 protocol::hex64(e.post_hash).c_str());
  }
  if (r.error) {
    log(Level::error, path + ": " + r.error->message());
    return kExitDamaged;
  }
  return kExitOk;
}

// The expected lines of a hash file against the computed ones, by their first word.
int compare_hashes(const VerifyOptions& o, const std::string& hash_path,
                   const std::string& expected_text, const std::vector<std::string>& computed,
                   std::FILE* out) {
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
        std::fprintf(out, "%s: MISMATCH: %s:%d expects '%s', replay gives '%s'\n",
                     o.capture_path.c_str(), hash_path.c_str(), lineno, line.c_str(), c.c_str());
        return kExitMismatch;
      }
      ++checked;
    }
    if (!found) {
      std::fprintf(out, "%s: %s:%d: '%s' cannot be checked by this build\n", o.capture_path.c_str(),
                   hash_path.c_str(), lineno, line.c_str());
      return kExitMismatch;
    }
  }
  if (checked == 0) {
    std::fprintf(out, "%s: %s holds no hash to check\n", o.capture_path.c_str(), hash_path.c_str());
    return kExitMismatch;
  }
  for (const std::string& c : computed) {  // the lines the file holds (older ones: no scene)
    std::string key(1, '\n');              // appended: GCC 12 -O3 warns on "\n" + a string
    key.append(c, 0, c.find(' ')).append(" ");
    if (expected_text.rfind(key.substr(1), 0) == 0 || expected_text.find(key) != std::string::npos)
      std::fprintf(out, "%s: ok %s\n", o.capture_path.c_str(), c.c_str());
  }
  return kExitOk;
}

// "scene seq=N hash=0x...": the Scene hash after the master's last command (the undo
// history included), from master_chain's lines (the last "seq N NAME 0x..." before "final").
std::optional<std::string> scene_line(const std::vector<std::string>& lines) {
  if (lines.size() < 2) return std::nullopt;
  const std::string& last = lines[lines.size() - 2];
  const std::size_t name = last.find(' ', 4);
  const std::size_t hash = last.rfind(' ');
  if (last.rfind("seq ", 0) != 0 || name == std::string::npos || hash == std::string::npos)
    return std::nullopt;
  std::string out = "scene seq=";
  out.append(last, 4, name - 4).append(" hash=").append(last, hash + 1, std::string::npos);
  return out;
}

// chain --json: a command log's entries or a capture's master log, replayed.
int chain_json_of(const std::string& path, const protocol::Bytes& bytes, std::FILE* out) {
  int status = kExitOk;
  std::vector<record::LogEntry> entries;
  if (kind_of(bytes) == FileKind::command_log) {
    record::CommandLogRead r = record::read_command_log(bytes);
    if (r.error) {
      log(Level::error, path + ": " + r.error->message());
      status = kExitDamaged;
    }
    entries = std::move(r.log.entries);
  } else {
    auto capture = load_capture(path, status);
    if (!capture) return status;
    auto run = master::run_master(*capture);
    if (!run) {
      log(Level::error, run.error().message());
      return kExitUsage;
    }
    entries = std::move(run.value().log);
  }
  auto json = chain_json(entries);
  if (!json) {
    log(Level::error, path + ": " + json.error().message());
    return kExitMismatch;
  }
  for (const std::string& line : *json) std::fprintf(out, "%s\n", line.c_str());
  return status;
}

}  // namespace

std::optional<record::Capture> load_capture(const std::string& path, int& status) {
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
  return std::move(r.capture);
}

// The capture of `o`: through the thesis protocol's replies or the DTrack path.
base::Result<record::Capture> record_capture(const RecordOptions& o,
                                             const tracksim::TrackSimScript& script,
                                             record::CaptureInfo info) {
  if (!o.dtrack) return capture_from_script(script, std::move(info), o.seconds);
  auto made = capture_from_script_dtrack(script, std::move(info), o.seconds, *o.dtrack);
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

int record_script(const RecordOptions& o, std::FILE* out) {
  auto text = load(o.script_path);
  if (!text) return kExitUsage;
  const std::string_view script_text(reinterpret_cast<const char*>(text->data()), text->size());
  auto script = tracksim::TrackSimScript::parse(script_text, o.script_path);
  if (!script.ok()) {
    log(Level::error, script.error().message());
    return kExitUsage;
  }
  record::CaptureInfo info = o.info;
  if (info.session_name.empty()) info.session_name = file_name(o.script_path);
  if (info.source.empty()) {
    info.source = "imc-replay record-script " + std::string(o.dtrack ? "--dtrack " : "") +
                  file_name(o.script_path);
  }
  auto capture = record_capture(o, script.value(), std::move(info));
  if (!capture) {
    log(Level::error, capture.error().message());
    return kExitUsage;
  }
  const protocol::Bytes bytes = record::encode_capture(capture.value());
  if (auto s = record::write_file(o.out_path, bytes); !s) {
    log(Level::error, s.error().message());
    return kExitUsage;
  }
  std::fprintf(out, "%s: %zu events, %.1f s, %zu bytes\n", o.out_path.c_str(),
               capture.value().events.size(), o.seconds, bytes.size());
  return kExitOk;
}

int info(const std::string& path, bool json, std::FILE* out) {
  auto bytes = load(path);
  if (!bytes) return kExitUsage;
  if (kind_of(*bytes) == FileKind::command_log) return info_command_log(path, *bytes, json, out);
  return info_capture(path, *bytes, json, out);
}

int chain(const ChainOptions& o, std::FILE* out) {
  auto bytes = load(o.path);
  if (!bytes) return kExitUsage;
  if (o.json) return chain_json_of(o.path, *bytes, out);
  if (kind_of(*bytes) == FileKind::command_log) return chain_command_log(o.path, *bytes, out);
  int status = kExitOk;
  auto capture = load_capture(o.path, status);
  if (!capture) return status;
  if (!o.input) {
    const auto lines = master_chain(*capture);
    if (!lines) {
      log(Level::error, lines.error().message());
      return kExitUsage;
    }
    for (const std::string& line : *lines) std::fprintf(out, "%s\n", line.c_str());
    return status;
  }
  const auto links = input_chain(*capture);
  for (const InputLink& l : links) {
    std::fprintf(out, "event %llu t=%llu %s%s\n", static_cast<unsigned long long>(l.index),
                 static_cast<unsigned long long>(l.time_us), protocol::hex64(l.hash).c_str(),
                 l.malformed ? " malformed" : "");
  }
  std::fprintf(out, "%s\n", input_line(links).c_str());
  return status;
}

std::string hash_path_of(const std::string& capture_path) {
  std::string hash_path = capture_path;
  const std::string ext = ".capture";
  if (hash_path.size() > ext.size() &&
      hash_path.compare(hash_path.size() - ext.size(), ext.size(), ext) == 0) {
    hash_path.resize(hash_path.size() - ext.size());
  }
  return hash_path + ".hash";
}

int verify(const VerifyOptions& o, std::FILE* out) {
  const std::string hash_path = o.hash_path.empty() ? hash_path_of(o.capture_path) : o.hash_path;
  int status = kExitOk;
  auto capture = load_capture(o.capture_path, status);
  if (!capture || status != kExitOk) return status == kExitOk ? kExitUsage : status;
  std::vector<std::string> computed{input_line(input_chain(*capture))};
  // The expected lines, read first: the master's chain is computed only when the file
  // holds a "final" line (or when writing one).
  std::string expected_text;
  if (!o.write) {
    auto expected_bytes = load(hash_path);
    if (!expected_bytes) return kExitUsage;
    expected_text.assign(expected_bytes->begin(), expected_bytes->end());
  }
  auto holds = [&](const char* key) {
    std::string at_line_start(1, '\n');  // appended: GCC 12 -O3 warns on "\n" + key
    at_line_start += key;
    return expected_text.find(at_line_start) != std::string::npos ||
           expected_text.rfind(key, 0) == 0;
  };
  const bool wants_final = o.write ? !o.input_only : holds("final ") || holds("scene ");
  if (wants_final) {
    const auto lines = master_chain(*capture);
    if (!lines) {
      log(Level::error, lines.error().message());
      return kExitUsage;
    }
    computed.push_back(lines->back());
    if (auto scene = scene_line(*lines)) computed.push_back(*scene);
  }
  if (!o.write) return compare_hashes(o, hash_path, expected_text, computed, out);
  std::string text =
      "# Expected hashes of " + file_name(o.capture_path) + " (imc-replay verify).\n";
  for (const std::string& line : computed) text += line + "\n";
  if (auto s = record::write_file(
          hash_path, std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
      !s) {
    log(Level::error, s.error().message());
    return kExitUsage;
  }
  std::fprintf(out, "wrote %s\n", hash_path.c_str());
  return kExitOk;
}

base::Result<std::vector<std::string>> master_chain(const record::Capture& capture) {
  auto run = master::run_master(capture);
  if (!run) return std::move(run).error();
  std::vector<std::string> lines;
  std::uint64_t seq = 0;
  for (const record::LogEntry& e : run.value().log) {
    seq = protocol::sequence_number(e.command);
    lines.push_back("seq " + std::to_string(seq) + " " +
                    std::string(protocol::command_name(e.command)) + " " +
                    protocol::hex64(e.post_hash));
  }
  lines.push_back("final seq=" + std::to_string(seq) +
                  " hash=" + protocol::hex64(run.value().final_hash));
  return lines;
}

}  // namespace imc::replay

namespace imc::replay {
namespace {

const char* kind_word(protocol::ModellerKind k) {
  switch (k) {
    case protocol::ModellerKind::pipes:
      return "pipes";
    case protocol::ModellerKind::landscape:
      return "landscape";
    case protocol::ModellerKind::blob:
      return "blob";
  }
  return "blob";
}

std::size_t distinct_colours(const mesh::Mesh& m) {
  std::set<std::array<std::uint32_t, 4>> seen;
  for (std::uint32_t i = 0; i < m.vertex_slots(); ++i) {
    const mesh::VertexId v(i);
    if (!m.is_live(v)) continue;
    const glm::vec4 c = m.color(v);
    seen.insert({std::bit_cast<std::uint32_t>(c.r), std::bit_cast<std::uint32_t>(c.g),
                 std::bit_cast<std::uint32_t>(c.b), std::bit_cast<std::uint32_t>(c.a)});
  }
  return seen.size();
}

std::string object_text(std::uint32_t id, bool active, const replica::CreationRecord& c,
                        const protocol::Transform& t, const mesh::Mesh& m, bool json) {
  // One argument list, two layouts.
  const char* format =
      json ? "{\"id\":%u,\"active\":%s,\"kind\":\"%s\",\"shape\":%d,\"faces\":%zu,"
             "\"vertices\":%zu,\"position\":[%.9g,%.9g,%.9g],\"rotation\":[%.9g,%.9g,%.9g,"
             "%.9g],\"scale\":%.9g,\"colours\":%zu}"
           : "object %u%s %s shape=%d faces=%zu vertices=%zu at (%.3f, %.3f, %.3f) "
             "rotation (%.3f, %.3f, %.3f, %.3f) scale %.3f colours=%zu";
  const char* active_text = json ? (active ? "true" : "false") : (active ? " (active)" : "");
  char buf[512];
  std::snprintf(buf, sizeof buf, format, id, active_text, kind_word(c.kind),
                static_cast<int>(c.shape), static_cast<std::size_t>(m.face_count()),
                static_cast<std::size_t>(m.vertex_count()), double(t.position[0]),
                double(t.position[1]), double(t.position[2]), double(t.rotation[0]),
                double(t.rotation[1]), double(t.rotation[2]), double(t.rotation[3]),
                double(t.scale), distinct_colours(m));
  return buf;
}

}  // namespace

int scene(const std::string& path, bool json, std::FILE* out) {
  int status = kExitOk;
  auto capture = load_capture(path, status);
  if (!capture) return status;
  auto run = master::run_master(*capture);
  if (!run) {
    log(Level::error, run.error().message());
    return kExitUsage;
  }
  const replica::Scene& s = run->scene;
  const replica::ObjectTable& t = s.objects();
  std::vector<std::string> objects;
  bool active_done = false;
  auto active = [&] {
    objects.push_back(
        object_text(t.active_id, true, s.creation(), t.active_transform, s.mesh(), json));
    active_done = true;
  };
  for (const replica::SceneObject& o : t.parked) {
    if (!active_done && t.active_id < o.id) active();
    objects.push_back(object_text(o.id, false, o.creation, o.transform, o.mesh, json));
  }
  if (!active_done) active();
  if (json) {
    std::fprintf(out, "{\"seq\":%llu,\"hash\":\"%s\",\"objects\":[",
                 static_cast<unsigned long long>(s.last_seq()),
                 protocol::hex64(s.content_hash()).c_str());
    for (std::size_t i = 0; i < objects.size(); ++i)
      std::fprintf(out, "%s%s", i ? "," : "", objects[i].c_str());
    std::fprintf(out, "]}\n");
  } else {
    std::fprintf(out, "final seq=%llu hash=%s, %zu object(s)\n",
                 static_cast<unsigned long long>(s.last_seq()),
                 protocol::hex64(s.content_hash()).c_str(), objects.size());
    for (const std::string& o : objects) std::fprintf(out, "%s\n", o.c_str());
  }
  return status;
}

}  // namespace imc::replay
