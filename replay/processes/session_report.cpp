#include "replay/processes/session_report.h"

#include <cstdio>

#include "base/json.h"
#include "protocol/bytes.h"

namespace imc::replay::processes {

namespace {

using base::json_escape;

template <class... A>
std::string format(const char* f, A... args) {
  const int n = std::snprintf(nullptr, 0, f, args...);
  std::string s(static_cast<std::size_t>(n > 0 ? n : 0) + 1, '\0');
  std::snprintf(s.data(), s.size(), f, args...);
  s.pop_back();
  return s;
}

unsigned long long ull(std::uint64_t v) {
  return static_cast<unsigned long long>(v);
}

std::string hex(std::uint64_t v) {
  return protocol::hex64(v);
}

}  // namespace

LogCheck compare_logs(const std::vector<record::LogEntry>& want,
                      const record::CommandLogRead& from_master) {
  const auto& got = from_master.log.entries;
  std::size_t i = 0;
  while (i < want.size() && i < got.size() && got[i].command == want[i].command &&
         got[i].post_hash == want[i].post_hash) {
    ++i;
  }
  if (from_master.error)
    return {false, "the master's command log: " + from_master.error->message()};
  if (i == want.size() && i == got.size()) {
    return {true, "identical (" + std::to_string(i) + " commands)"};
  }
  if (i < want.size() && i < got.size()) {
    return {false, "differs first at seq " +
                       std::to_string(protocol::sequence_number(want[i].command)) + " (" +
                       std::string(protocol::command_name(want[i].command)) + " in-process, " +
                       std::string(protocol::command_name(got[i].command)) + " from imc-master)"};
  }
  return {false, "imc-master logged " + std::to_string(got.size()) +
                     " commands, the in-process replay " + std::to_string(want.size())};
}

std::size_t SessionResult::same() const {
  std::size_t n = 0;
  for (const InstanceResult& i : instances) n += i.final && *i.final == reference ? 1 : 0;
  return n;
}

bool SessionResult::identical() const {
  const std::size_t all = 1 + static_cast<std::size_t>(replicas);
  return failure.empty() && instances.size() == all && same() == all && log.same;
}

std::string session_report_json(const SessionResult& r) {
  std::string s = format(
      "{\"capture\":\"%s\",\"mode\":\"processes\",\"events\":%zu,\"commands\":%zu,\"wall_s\":%.3f,"
      "\"in_process\":{\"seq\":%llu,\"hash\":\"%s\"},\"instances\":[",
      json_escape(r.capture_path).c_str(), r.events, r.commands, r.wall_s, ull(r.reference.seq),
      hex(r.reference.hash).c_str());
  for (std::size_t i = 0; i < r.instances.size(); ++i) {
    const InstanceResult& in = r.instances[i];
    s += format("%s{\"name\":\"%s\",\"exit\":%d", i ? "," : "", in.name.c_str(), in.exit_code);
    if (in.final) {
      s += format(",\"seq\":%llu,\"hash\":\"%s\"", ull(in.final->seq), hex(in.final->hash).c_str());
    }
    s += "}";
  }
  return s + format("],\"command_log\":\"%s\",\"identical\":%s,\"failure\":\"%s\"}\n",
                    json_escape(r.log.text).c_str(), r.identical() ? "true" : "false",
                    json_escape(r.failure).c_str());
}

std::string session_report_text(const SessionResult& r) {
  std::string s = format(
      "capture %s: %zu events, %zu commands, through imc-tracksim, imc-master and %u imc-replica "
      "processes over loopback in %.2f s\n",
      r.capture_path.c_str(), r.events, r.commands, r.replicas, r.wall_s);
  s += format("  in-process seq=%llu hash=%s%s\n", ull(r.reference.seq),
              hex(r.reference.hash).c_str(), r.reference_given ? "  (given by --expect-hash)" : "");
  for (std::size_t i = 0; i < r.instances.size(); ++i) {
    const InstanceResult& in = r.instances[i];
    const std::string label = i == 0 ? "master    " : "replica " + std::to_string(i - 1) + " ";
    if (in.final) {
      s += format("  %s seq=%llu hash=%s%s\n", label.c_str(), ull(in.final->seq),
                  hex(in.final->hash).c_str(), *in.final == r.reference ? "" : "  DIFFERS");
    } else {
      s += format("  %s no final line (%s)\n", label.c_str(), in.exit_text.c_str());
    }
  }
  if (!r.log.text.empty()) s += "  master's command log vs in-process: " + r.log.text + "\n";
  s += format("identical: %s (%zu/%zu instances%s)\n", r.identical() ? "yes" : "no", r.same(),
              1 + static_cast<std::size_t>(r.replicas),
              r.failure.empty() && !r.log.same ? "; the master's command log differs" : "");
  if (!r.failure.empty()) s += "failure: " + r.failure + "\n";
  return s;
}

}  // namespace imc::replay::processes
