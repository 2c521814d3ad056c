#include "replay/cli/engine_commands.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <optional>

#if defined(_WIN32)
#include <io.h>
#define IMC_ISATTY(fd) _isatty(fd)
#else
#include <unistd.h>
#define IMC_ISATTY(fd) isatty(fd)
#endif

#include "base/json.h"
#include "master/master_replay.h"
#include "protocol/bytes.h"
#include "record/file_io.h"
#include "replay/cli/commands.h"
#include "replay/harness.h"
#include "replay/log.h"
#if IMC_REPLAY_HAS_PROCESSES
#include "replay/processes/process_run.h"
#endif

namespace imc::replay::cli {

namespace {

using imc::base::json_escape;

std::optional<record::Capture> load_whole_capture(const std::string& path, int& status) {
  auto bytes = record::read_file(path);
  if (!bytes) {
    log(Level::error, bytes.error().message());
    status = kExitUsage;
    return std::nullopt;
  }
  record::CaptureRead r = record::read_capture(bytes.value());
  if (r.error) {
    log(Level::error, path + ": " + r.error->message() + " (replaying the " +
                          std::to_string(r.capture.events.size()) + " events before it)");
    status = kExitDamaged;
    if (!r.has_header) return std::nullopt;
  }
  return std::move(r.capture);
}

std::string hex(std::uint64_t v) {
  return protocol::hex64(v);
}

void print_report_text(const HarnessReport& r, const std::string& path) {
  std::printf("capture %s: %llu events, %llu commands, %llu hash comparisons\n", path.c_str(),
              static_cast<unsigned long long>(r.events),
              static_cast<unsigned long long>(r.commands),
              static_cast<unsigned long long>(r.comparisons));
  std::printf("  master     seq=%llu hash=%s\n", static_cast<unsigned long long>(r.master_seq),
              hex(r.master_hash).c_str());
  for (std::size_t i = 0; i < r.replica_hash.size(); ++i) {
    std::printf(
        "  replica %zu  seq=%llu hash=%s%s\n", i, static_cast<unsigned long long>(r.replica_seq[i]),
        hex(r.replica_hash[i]).c_str(),
        r.replica_hash[i] == r.master_hash && r.replica_seq[i] == r.master_seq ? "" : "  DIFFERS");
  }
  std::printf("identical: %s (%zu/%zu instances)\n", r.identical() ? "yes" : "no",
              1 + static_cast<std::size_t>(
                      std::count_if(r.replica_hash.begin(), r.replica_hash.end(),
                                    [&](std::uint64_t h) { return h == r.master_hash; })),
              r.replica_hash.size() + 1);
  if (r.divergence) {
    const Divergence& d = *r.divergence;
    std::printf("first divergence: replica %u at seq %llu (%s): expected %s found %s\n", d.replica,
                static_cast<unsigned long long>(d.seq), d.command.c_str(),
                hex(d.expected_hash).c_str(), hex(d.found_hash).c_str());
    for (const std::string& line : d.differences) std::printf("  %s\n", line.c_str());
  }
}

}  // namespace

int run(const RunOptions& o) {
  if (o.processes) {
#if !IMC_REPLAY_HAS_PROCESSES
    log(Level::error, "--processes: not available in this build (POSIX processes)");
    return kExitUsage;
#else
    processes::ProcessRunOptions p;
    p.capture_path = o.capture_path;
    p.replicas = o.replicas;
    p.seconds = o.seconds;
    p.timeout_s = o.timeout_s;
    p.json = o.json;
    p.bin_dir = o.bin_dir;
    p.keep_logs = o.keep_logs;
    p.replica_args = o.replica_args;
    p.expect_hash = o.expect_hash;
    return processes::run_processes(p);
#endif
  }
  int status = kExitOk;
  auto capture = load_whole_capture(o.capture_path, status);
  if (!capture) return status;
  if (o.seconds > 0.0) {
    const auto limit = static_cast<std::uint64_t>(o.seconds * 1e6);
    std::erase_if(capture->events, [&](const record::InputEvent& e) { return e.time_us >= limit; });
  }
  HarnessOptions h;
  h.replicas = o.replicas;
  h.jitter_seed = o.jitter_seed;
  const bool bar = !o.json && IMC_ISATTY(1);
  if (bar) {
    h.progress = [](std::uint64_t done, std::uint64_t total) {
      const int width = 40;
      const int filled = total ? static_cast<int>(done * width / total) : width;
      std::fprintf(stdout, "\r[%.*s%*s] %5.1f s", filled,
                   "########################################", width - filled, "",
                   static_cast<double>(done) / 1e6);
      std::fflush(stdout);
    };
  }
  auto report = run_harness(*capture, h);
  if (bar) std::printf("\r%60s\r", "");
  if (!report) {
    log(Level::error, report.error().message());
    return kExitUsage;
  }
  const HarnessReport& r = report.value();
  if (o.json) {
    std::printf(
        "{\"capture\":\"%s\",\"events\":%llu,\"commands\":%llu,\"comparisons\":%llu,\"master\":{"
        "\"seq\":%llu,"
        "\"hash\":\"%s\"},\"replicas\":[",
        json_escape(o.capture_path).c_str(), static_cast<unsigned long long>(r.events),
        static_cast<unsigned long long>(r.commands), static_cast<unsigned long long>(r.comparisons),
        static_cast<unsigned long long>(r.master_seq), hex(r.master_hash).c_str());
    for (std::size_t i = 0; i < r.replica_hash.size(); ++i) {
      std::printf("%s{\"seq\":%llu,\"hash\":\"%s\"}", i ? "," : "",
                  static_cast<unsigned long long>(r.replica_seq[i]),
                  hex(r.replica_hash[i]).c_str());
    }
    std::printf("],\"identical\":%s", r.identical() ? "true" : "false");
    if (r.divergence) {
      std::printf(
          ",\"divergence\":{\"replica\":%u,\"seq\":%llu,\"command\":\"%s\",\"differences\":[",
          r.divergence->replica, static_cast<unsigned long long>(r.divergence->seq),
          r.divergence->command.c_str());
      for (std::size_t i = 0; i < r.divergence->differences.size(); ++i) {
        std::printf("%s\"%s\"", i ? "," : "", json_escape(r.divergence->differences[i]).c_str());
      }
      std::printf("]}");
    }
    std::printf("}\n");
  } else {
    print_report_text(r, o.capture_path);
  }
  for (const std::string& n : r.notes) log(Level::debug, n);
  if (!r.identical() || r.false_alarms) return kExitMismatch;
  return status;
}

int fuzz(const FuzzOptions& o) {
  int status = kExitOk;
  auto capture = load_whole_capture(o.capture_path, status);
  if (!capture) return status;
  std::uint64_t seeds = o.seeds;
  if (const char* env = std::getenv("IMC_FUZZ_SEEDS"); env && *env)
    seeds = std::strtoull(env, nullptr, 10);
  std::uint64_t injections = 0, detections = 0, resyncs = 0, misses = 0, false_alarms = 0,
                diverged = 0, comparisons = 0;
  std::optional<std::uint64_t> first_bad_seed;
  for (std::uint64_t s = o.first_seed; s < o.first_seed + seeds; ++s) {
    HarnessOptions h;
    h.replicas = o.replicas;
    h.jitter_seed = s;
    h.inject_ppm = static_cast<std::uint32_t>(o.inject_rate * 1e6);
    auto report = run_harness(*capture, h);
    if (!report) {
      log(Level::error, report.error().message());
      return kExitUsage;
    }
    const HarnessReport& r = report.value();
    injections += r.injections.size();
    detections += r.detections;
    resyncs += r.resyncs;
    misses += r.misses;
    false_alarms += r.false_alarms;
    comparisons += r.comparisons;
    const bool bad =
        !r.identical() || r.misses || r.false_alarms || r.detections != r.injections.size();
    if (bad) {
      ++diverged;
      if (!first_bad_seed) first_bad_seed = s;
      for (const std::string& n : r.notes) log(Level::warn, "seed " + std::to_string(s) + ": " + n);
    }
  }
  if (o.json) {
    std::printf(
        "{\"capture\":\"%s\",\"seeds\":%llu,\"injections\":%llu,\"detections\":%llu,\"resyncs\":%"
        "llu,"
        "\"misses\":%llu,\"false_alarms\":%llu,\"failed_seeds\":%llu,\"comparisons\":%llu}\n",
        json_escape(o.capture_path).c_str(), static_cast<unsigned long long>(seeds),
        static_cast<unsigned long long>(injections), static_cast<unsigned long long>(detections),
        static_cast<unsigned long long>(resyncs), static_cast<unsigned long long>(misses),
        static_cast<unsigned long long>(false_alarms), static_cast<unsigned long long>(diverged),
        static_cast<unsigned long long>(comparisons));
  } else {
    std::printf(
        "fuzz %s: %llu seeds, %llu injections, %llu detected at the first command after them, %llu "
        "resyncs, "
        "%llu misses, %llu false alarms, %llu seeds not ending %u/%u identical\n",
        o.capture_path.c_str(), static_cast<unsigned long long>(seeds),
        static_cast<unsigned long long>(injections), static_cast<unsigned long long>(detections),
        static_cast<unsigned long long>(resyncs), static_cast<unsigned long long>(misses),
        static_cast<unsigned long long>(false_alarms), static_cast<unsigned long long>(diverged),
        o.replicas + 1, o.replicas + 1);
    if (first_bad_seed)
      std::printf("first failing seed: %llu\n", static_cast<unsigned long long>(*first_bad_seed));
  }
  if (injections < o.min_injections) {
    log(Level::error, "only " + std::to_string(injections) +
                          " injections, --min-injections asks for " +
                          std::to_string(o.min_injections));
    return kExitMismatch;
  }
  if (diverged || misses || false_alarms) return kExitMismatch;
  return status;
}

bool master_chain_lines(const std::string& capture_path, std::vector<std::string>& lines,
                        std::string& final_line, int& status) {
  auto capture = load_whole_capture(capture_path, status);
  if (!capture) return false;
  auto run = master::run_master(*capture);
  if (!run) {
    log(Level::error, run.error().message());
    status = kExitUsage;
    return false;
  }
  std::uint64_t seq = 0;
  for (const record::LogEntry& e : run.value().log) {
    seq = protocol::sequence_number(e.command);
    lines.push_back("seq " + std::to_string(seq) + " " +
                    std::string(protocol::command_name(e.command)) + " " +
                    protocol::hex64(e.post_hash));
  }
  final_line =
      "final seq=" + std::to_string(seq) + " hash=" + protocol::hex64(run.value().final_hash);
  return true;
}

}  // namespace imc::replay::cli
