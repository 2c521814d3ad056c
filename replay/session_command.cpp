#include "replay/session_command.h"

#include <algorithm>
#include <filesystem>
#include <optional>
#include <system_error>
#include <vector>

#include "master/master_replay.h"
#include "protocol/bytes.h"
#include "record/command_log.h"
#include "record/file_io.h"
#include "replay/file_commands.h"
#include "replay/log.h"
#include "replica/scene.h"

namespace imc::replay {

namespace {

std::string name_of(const record::LogEntry& e) {
  return std::string(protocol::command_name(e.command)) + " " + protocol::hex64(e.post_hash);
}

// Applies the log from its seq 0 keyframe, every post hash checked: the content hash at
// its end, or the first difference (logged).
std::optional<std::uint64_t> apply_log(const std::string& path, const record::CommandLog& log) {
  if (log.keyframes.empty() || log.keyframes.front().seq != 0) {
    imc::replay::log(Level::error, path + ": no keyframe at seq 0");
    return std::nullopt;
  }
  auto scene = replica::Scene::from_bytes(log.keyframes.front().scene);
  if (!scene || scene.value().hash() != log.initial_hash) {
    imc::replay::log(Level::error, path +
                                       ": the keyframe at seq 0 does not restore to the log's "
                                       "initial hash");
    return std::nullopt;
  }
  for (const record::LogEntry& e : log.entries) {
    const replica::ApplyResult applied = scene.value().apply(e.command);
    if (!applied || scene.value().hash() != e.post_hash) {
      imc::replay::log(Level::error,
                       path + ": seq " + std::to_string(e.seq()) + " " +
                           (applied ? "post hash " + protocol::hex64(scene.value().hash()) +
                                          ", the log has " + protocol::hex64(e.post_hash)
                                    : "refused: " + applied.rejection().message()));
      return std::nullopt;
    }
  }
  return scene.value().content_hash();
}

}  // namespace

int session(const std::string& dir, std::FILE* out) {
  const std::string path = dir + "/master.clog";
  auto bytes = record::read_file(path);
  if (!bytes) {
    log(Level::error, bytes.error().message());
    return kExitUsage;
  }
  const record::CommandLogRead read = record::read_command_log(bytes.value());
  int status = kExitOk;
  if (read.damaged(bytes.value().size())) {
    log(Level::error, path + ": " + read.error->message() + " (checking the " +
                          std::to_string(read.log.entries.size()) + " commands before it)");
    status = kExitDamaged;
  }
  const auto final_hash = apply_log(path, read.log);
  if (!final_hash) return kExitMismatch;
  std::fprintf(out, "log: %zu commands, chain intact%s\n", read.log.entries.size(),
               read.ended ? "" : " (no end chunk: the last run did not finish)");

  std::vector<std::string> resumed;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind("resume-", 0) == 0 && it->path().extension() == ".capture")
      resumed.push_back(name);
  }
  std::sort(resumed.begin(), resumed.end());
  int capture_status = kExitOk;
  auto capture = load_capture(dir + "/session.capture", capture_status);
  if (!capture) return kExitUsage;
  // A run that was killed (a resumed run follows it) leaves its capture without the end
  // chunk: replayed as far as it was written, not an error.
  if (capture_status != kExitOk && resumed.empty()) status = std::max(status, capture_status);
  auto run = master::run_master(*capture);
  if (!run) {
    log(Level::error, run.error().message());
    return kExitUsage;
  }
  // The first run's commands end where the first resumed run began (its capture's seq):
  // what the killed run made after that point is not in the log (a cut tail).
  std::uint64_t first_resume = read.log.last_seq();
  for (const auto& r : resumed)
    first_resume = std::min<std::uint64_t>(first_resume, std::stoull(r.substr(7)));
  auto replayed = run.value().log;
  const auto& logged = read.log.entries;
  // A replay ends with SERVER_SHUTDOWN, a killed run did not: not compared then.
  if (!replayed.empty() &&
      std::holds_alternative<protocol::ServerShutdown>(replayed.back().command) &&
      (replayed.size() > logged.size() ||
       !std::holds_alternative<protocol::ServerShutdown>(logged[replayed.size() - 1].command)))
    replayed.pop_back();
  const std::size_t n = std::min<std::size_t>({replayed.size(), logged.size(), first_resume});
  for (std::size_t i = 0; i < n; ++i) {
    if (replayed[i] == logged[i]) continue;
    std::fprintf(out, "session.capture: DIFFERS at seq %llu: log has %s, replay has %s\n",
                 static_cast<unsigned long long>(logged[i].seq()), name_of(logged[i]).c_str(),
                 name_of(replayed[i]).c_str());
    return kExitMismatch;
  }
  if (resumed.empty() && replayed.size() > logged.size()) {
    std::fprintf(out, "session.capture: DIFFERS: the replay makes %zu commands, the log has %zu\n",
                 replayed.size(), logged.size());
    return kExitMismatch;
  }
  std::fprintf(out, "session.capture: %zu commands replayed, identical to the log's first %zu\n",
               replayed.size(), n);
  for (const auto& r : resumed)
    std::fprintf(out, "%s: a resumed run's capture, not replayed (checked by the log's chain)\n",
                 r.c_str());

  std::fprintf(out, "final seq=%llu hash=%s\n",
               static_cast<unsigned long long>(read.log.last_seq()),
               protocol::hex64(*final_hash).c_str());
  return status;
}

}  // namespace imc::replay
