#include "replay/proof_commands.h"

#include <algorithm>
#include <optional>

#include "base/json.h"
#include "protocol/bytes.h"
#include "replay/file_commands.h"
#include "replay/log.h"

namespace imc::replay {

namespace {

using base::json_escape;

std::string hex(std::uint64_t v) {
  return protocol::hex64(v);
}

// printf into a string (the reports keep the printf forms they always had).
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

void drop_after(record::Capture& capture, double seconds) {
  if (seconds <= 0.0) return;
  const auto limit = static_cast<std::uint64_t>(seconds * 1e6);
  std::erase_if(capture.events, [&](const record::InputEvent& e) { return e.time_us >= limit; });
}

}  // namespace

std::string run_report_text(const HarnessReport& r, const std::string& path) {
  std::string s = format("capture %s: %llu events, %llu commands, %llu hash comparisons\n",
                         path.c_str(), ull(r.events), ull(r.commands), ull(r.comparisons));
  s += format("  master     seq=%llu hash=%s\n", ull(r.master_seq), hex(r.master_hash).c_str());
  for (std::size_t i = 0; i < r.replica_hash.size(); ++i) {
    const bool same = r.replica_hash[i] == r.master_hash && r.replica_seq[i] == r.master_seq;
    s += format("  replica %zu  seq=%llu hash=%s%s\n", i, ull(r.replica_seq[i]),
                hex(r.replica_hash[i]).c_str(), same ? "" : "  DIFFERS");
  }
  const auto same_hash = static_cast<std::size_t>(
      std::count(r.replica_hash.begin(), r.replica_hash.end(), r.master_hash));
  s += format("identical: %s (%zu/%zu instances)\n", r.identical() ? "yes" : "no", 1 + same_hash,
              r.replica_hash.size() + 1);
  if (r.divergence) {
    const Divergence& d = *r.divergence;
    s += format("first divergence: replica %u at seq %llu (%s): expected %s found %s\n", d.replica,
                ull(d.seq), d.command.c_str(), hex(d.expected_hash).c_str(),
                hex(d.found_hash).c_str());
    for (const std::string& line : d.differences) s += "  " + line + "\n";
  }
  return s;
}

std::string run_report_json(const HarnessReport& r, const std::string& path) {
  std::string s = format(
      "{\"capture\":\"%s\",\"events\":%llu,\"commands\":%llu,\"comparisons\":%llu,\"master\":{"
      "\"seq\":%llu,\"hash\":\"%s\"},\"replicas\":[",
      json_escape(path).c_str(), ull(r.events), ull(r.commands), ull(r.comparisons),
      ull(r.master_seq), hex(r.master_hash).c_str());
  for (std::size_t i = 0; i < r.replica_hash.size(); ++i) {
    s += format("%s{\"seq\":%llu,\"hash\":\"%s\"}", i ? "," : "", ull(r.replica_seq[i]),
                hex(r.replica_hash[i]).c_str());
  }
  s += format("],\"identical\":%s", r.identical() ? "true" : "false");
  if (r.divergence) {
    s += format(",\"divergence\":{\"replica\":%u,\"seq\":%llu,\"command\":\"%s\",\"differences\":[",
                r.divergence->replica, ull(r.divergence->seq), r.divergence->command.c_str());
    for (std::size_t i = 0; i < r.divergence->differences.size(); ++i) {
      s += format("%s\"%s\"", i ? "," : "", json_escape(r.divergence->differences[i]).c_str());
    }
    s += "]}";
  }
  return s + "}\n";
}

int run(const RunOptions& o, std::FILE* out) {
  int status = kExitOk;
  auto capture = load_capture(o.capture_path, status);
  if (!capture) return status;
  drop_after(*capture, o.seconds);
  HarnessOptions h;
  h.replicas = o.replicas;
  h.jitter_seed = o.jitter_seed;
  if (o.progress_bar) {
    h.progress = [out](std::uint64_t done, std::uint64_t total) {
      const int width = 40;
      const int filled = total ? static_cast<int>(done * width / total) : width;
      std::fprintf(out, "\r[%.*s%*s] %5.1f s", filled, "########################################",
                   width - filled, "", static_cast<double>(done) / 1e6);
      std::fflush(out);
    };
  }
  auto report = run_harness(*capture, h);
  if (o.progress_bar) std::fprintf(out, "\r%60s\r", "");
  if (!report) {
    log(Level::error, report.error().message());
    return kExitUsage;
  }
  const HarnessReport& r = report.value();
  const std::string text =
      o.json ? run_report_json(r, o.capture_path) : run_report_text(r, o.capture_path);
  std::fputs(text.c_str(), out);
  for (const std::string& n : r.notes) log(Level::debug, n);
  if (!r.identical() || r.false_alarms) return kExitMismatch;
  return status;
}

bool FuzzSummary::add(std::uint64_t seed, const HarnessReport& r) {
  ++seeds;
  injections += r.injections.size();
  detections += r.detections;
  resyncs += r.resyncs;
  misses += r.misses;
  false_alarms += r.false_alarms;
  comparisons += r.comparisons;
  const bool bad =
      !r.identical() || r.misses || r.false_alarms || r.detections != r.injections.size();
  if (bad) {
    ++failed_seeds;
    if (!first_failed_seed) first_failed_seed = seed;
  }
  return bad;
}

std::string fuzz_report_json(const FuzzSummary& s, const FuzzOptions& o) {
  return format(
      "{\"capture\":\"%s\",\"seeds\":%llu,\"injections\":%llu,\"detections\":%llu,\"resyncs\":%"
      "llu,\"misses\":%llu,\"false_alarms\":%llu,\"failed_seeds\":%llu,\"comparisons\":%llu}\n",
      json_escape(o.capture_path).c_str(), ull(s.seeds), ull(s.injections), ull(s.detections),
      ull(s.resyncs), ull(s.misses), ull(s.false_alarms), ull(s.failed_seeds), ull(s.comparisons));
}

std::string fuzz_report_text(const FuzzSummary& s, const FuzzOptions& o) {
  std::string text = format(
      "fuzz %s: %llu seeds, %llu injections, %llu detected at the first command after them, %llu "
      "resyncs, %llu misses, %llu false alarms, %llu seeds not ending %u/%u identical\n",
      o.capture_path.c_str(), ull(s.seeds), ull(s.injections), ull(s.detections), ull(s.resyncs),
      ull(s.misses), ull(s.false_alarms), ull(s.failed_seeds), o.replicas + 1, o.replicas + 1);
  if (s.first_failed_seed) text += format("first failing seed: %llu\n", ull(*s.first_failed_seed));
  return text;
}

int fuzz(const FuzzOptions& o, std::FILE* out) {
  int status = kExitOk;
  auto capture = load_capture(o.capture_path, status);
  if (!capture) return status;
  FuzzSummary summary;
  for (std::uint64_t s = o.first_seed; s < o.first_seed + o.seeds; ++s) {
    HarnessOptions h;
    h.replicas = o.replicas;
    h.jitter_seed = s;
    h.inject_ppm = static_cast<std::uint32_t>(o.inject_rate * 1e6);
    auto report = run_harness(*capture, h);
    if (!report) {
      log(Level::error, report.error().message());
      return kExitUsage;
    }
    if (summary.add(s, report.value())) {
      for (const std::string& n : report.value().notes)
        log(Level::warn, "seed " + std::to_string(s) + ": " + n);
    }
  }
  std::fputs((o.json ? fuzz_report_json(summary, o) : fuzz_report_text(summary, o)).c_str(), out);
  if (summary.injections < o.min_injections) {
    log(Level::error, "only " + std::to_string(summary.injections) +
                          " injections, --min-injections asks for " +
                          std::to_string(o.min_injections));
    return kExitMismatch;
  }
  if (summary.failed_seeds || summary.misses || summary.false_alarms) return kExitMismatch;
  return status;
}

}  // namespace imc::replay
