// The session log on NATS JetStream (publish/, docs/nats.md), over loopback with a real
// nats-server: start one and name it, e.g.
//   nats-server -js -a 127.0.0.1 -p 4333 -sd /tmp/imc-bench-nats &
//   IMC_NATS_URL=nats://127.0.0.1:4333 imc-bench-publish_nats --benchmark_format=json
// (without IMC_NATS_URL the benchmarks that need the server skip themselves).
//  BM_DragToFollower: a drag ACTION made on the master (check data + apply), handed to
//    the Publisher, until a follower (publish::run_follow, its ReplicaCore) applied it,
//    at 50 Hz on an ~80k-face sphere: p50 / p99 of master -> follower applied.
//  BM_LateJoin: a follower started on a stream whose newest keyframe is an ~N-face
//    sphere, until it applied the command after the keyframe (its live hash): the
//    keyframe read (chunks), decode, restore and first apply, at 80k and 320k faces.
//  BM_DragToAllReplicas: the eight local replicas' drag latency (bench/master_net_bench's
//    measure) with publishing off (0), on (1: every command also to the Publisher, as
//    imc-master --publish does) and to a server that is down (2: nats://127.0.0.1:9).
#include <benchmark/benchmark.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "bench/engine_fixtures.h"
#include "bench/live_cluster.h"
#include "publish/follower.h"
#include "publish/nats_stream.h"
#include "publish/publisher.h"

using namespace imc;
using namespace imc::protocol;
using imc::bench::Cluster;
using imc::bench::now_ns;
using imc::bench::percentile;
using imc::bench::sphere;
using imc::bench::stamp;

namespace {

std::string nats_url() {
  const char* url = std::getenv("IMC_NATS_URL");
  return url == nullptr ? std::string{} : std::string(url);
}

// A session name of its own per run, so reruns on one server never share a stream.
std::string fresh_session(const char* what) {
  return std::string(what) + std::to_string(now_ns());
}

std::unique_ptr<publish::Publisher> start_publisher(const std::string& url,
                                                    const std::string& session) {
  publish::PublisherOptions o;
  o.servers = {url};
  o.names = publish::stream_names(session).value();
  auto p = publish::Publisher::start(o);
  return p ? std::move(p).value() : nullptr;
}

Command drag(replica::Scene& scene, std::uint64_t step) {
  const float d = 0.002f * static_cast<float>(step % 20 < 10 ? step % 20 : 20 - step % 20);
  return stamp(scene, Action{.button = 1,
                             .radius = 0.08f,
                             .vertex_id = 0,
                             .phase = DragPhase::move,
                             .drag_displacement = {0, d, d}});
}

void BM_DragToFollower(benchmark::State& state) {
  const std::string url = nats_url();
  if (url.empty()) {
    state.SkipWithError("IMC_NATS_URL is not set (a nats-server -js to publish to)");
    return;
  }
  replica::Scene scene = sphere(state.range(0));
  const std::string session = fresh_session("bench");
  auto publisher = start_publisher(url, session);
  if (!publisher) {
    state.SkipWithError("no publisher");
    return;
  }
  {  // the keyframe the follower joins from
    SnapshotContents s;
    s.seq = scene.last_seq();
    s.state_hash = scene.hash();
    scene.to_bytes_into(s.raw);
    publisher->keyframe(encode_snapshot(s, 1, replica::Scene::snapshot_sections(s.raw)),
                        scene.last_seq());
  }
  std::atomic<std::uint64_t> applied_seq{0};
  std::atomic<std::int64_t> applied_ns{0};
  publish::FollowOptions fo;
  fo.servers = {url};
  fo.names = publish::stream_names(session).value();
  fo.exit_after_s = 600.0;
  fo.on_applied = [&](const replica::Scene& s) {
    applied_ns = now_ns();
    applied_seq = s.last_seq();
  };
  std::thread follower([&] { (void)publish::run_follow(fo); });
  const auto wait_applied = [&](std::uint64_t seq, int limit_ms) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(limit_ms);
    while (applied_seq < seq && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::microseconds(20));
    return applied_seq >= seq;
  };
  Command begin =
      stamp(scene, Action{.button = 1, .radius = 0.08f, .vertex_id = 0, .phase = DragPhase::begin});
  publisher->command(begin);
  const bool joined = wait_applied(scene.last_seq(), 30000);
  std::vector<double> latency_us;
  std::uint64_t step = 0;
  auto next = std::chrono::steady_clock::now();
  for (auto _ : state) {
    if (!joined) {
      state.SkipWithError("the follower did not join within 30 s");
      break;
    }
    const std::int64_t t0 = now_ns();
    const Command c = drag(scene, ++step);
    publisher->command(c);
    if (!wait_applied(scene.last_seq(), 5000)) {
      state.SkipWithError("the follower did not apply the drag within 5 s");
      break;
    }
    const double us = static_cast<double>(applied_ns - t0) / 1e3;
    latency_us.push_back(us);
    state.SetIterationTime(us / 1e6);
    next += std::chrono::milliseconds(20);  // 50 Hz, as the tracking rate
    std::this_thread::sleep_until(next);
  }
  Command stop = ServerShutdown{};
  publisher->command(stamp(scene, stop));
  const auto stats = publisher->finish();
  follower.join();
  state.counters["faces"] = scene.mesh().face_count();
  state.counters["p50_us"] = percentile(latency_us, 0.5);
  state.counters["p99_us"] = percentile(latency_us, 0.99);
  state.counters["max_us"] = percentile(latency_us, 1.0);
  state.counters["keyframe_chunks"] = static_cast<double>(stats.chunks);
}
BENCHMARK(BM_DragToFollower)
    ->Arg(80000)
    ->Iterations(250)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

void BM_LateJoin(benchmark::State& state) {
  const std::string url = nats_url();
  if (url.empty()) {
    state.SkipWithError("IMC_NATS_URL is not set (a nats-server -js to publish to)");
    return;
  }
  replica::Scene scene = sphere(state.range(0));
  const std::string session = fresh_session("join");
  auto publisher = start_publisher(url, session);
  if (!publisher) {
    state.SkipWithError("no publisher");
    return;
  }
  std::size_t blob_bytes = 0;
  {
    SnapshotContents s;
    s.seq = scene.last_seq();
    s.state_hash = scene.hash();
    scene.to_bytes_into(s.raw);
    const Bytes blob = encode_snapshot(s, 1, replica::Scene::snapshot_sections(s.raw));
    blob_bytes = blob.size();
    publisher->keyframe(blob, scene.last_seq());
  }
  publisher->command(stamp(
      scene, Action{.button = 1, .radius = 0.08f, .vertex_id = 0, .phase = DragPhase::begin}));
  const std::uint64_t live = scene.last_seq();
  (void)publisher->finish();  // everything stored before the followers start
  std::vector<double> join_ms;
  for (auto _ : state) {
    std::atomic<std::int64_t> live_ns{0};
    publish::FollowOptions fo;
    fo.servers = {url};
    fo.names = publish::stream_names(session).value();
    fo.exit_after_s = 60.0;
    std::atomic<bool> stop{false};
    fo.on_applied = [&](const replica::Scene& s) {
      if (s.last_seq() >= live && live_ns == 0) live_ns = now_ns();
    };
    fo.on_frame = [&](const replica::Scene&, bool) { return !stop.load(); };
    fo.frame_interval_ms = 1;
    const std::int64_t t0 = now_ns();
    std::thread follower([&] { (void)publish::run_follow(fo); });
    while (live_ns == 0 && now_ns() - t0 < 60'000'000'000LL)
      std::this_thread::sleep_for(std::chrono::microseconds(100));
    stop = true;
    follower.join();
    const double ms = static_cast<double>(live_ns - t0) / 1e6;
    join_ms.push_back(ms);
    state.SetIterationTime(ms / 1e3);
  }
  state.counters["faces"] = scene.mesh().face_count();
  state.counters["keyframe_bytes"] = static_cast<double>(blob_bytes);
  state.counters["p50_ms"] = percentile(join_ms, 0.5);
  state.counters["max_ms"] = percentile(join_ms, 1.0);
}
BENCHMARK(BM_LateJoin)
    ->Arg(80000)
    ->Arg(320000)
    ->Iterations(5)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

void BM_DragToAllReplicas(benchmark::State& state) {
  const int mode = static_cast<int>(state.range(1));
  std::unique_ptr<publish::Publisher> publisher;
  if (mode == 1) {
    if (nats_url().empty()) {
      state.SkipWithError("IMC_NATS_URL is not set (a nats-server -js to publish to)");
      return;
    }
    publisher = start_publisher(nats_url(), fresh_session("local"));
  } else if (mode == 2) {
    publisher = start_publisher("nats://127.0.0.1:9", fresh_session("down"));
  }
  if (mode != 0 && !publisher) {
    state.SkipWithError("no publisher");
    return;
  }
  Cluster cluster(state.range(0), 8);
  if (!cluster.all_at(cluster.scene.last_seq())) {
    state.SkipWithError("replicas did not join");
    return;
  }
  const auto send = [&](const Command& c) {
    const std::int64_t t = cluster.send_and_wait_then(
        [&] {
          if (publisher) publisher->command(c);  // as LiveMaster's on_command hook
        },
        c);
    return t;
  };
  (void)send(
      stamp(cluster.scene,
            Action{.button = 1, .radius = 0.08f, .vertex_id = 0, .phase = DragPhase::begin}));
  std::vector<double> latency_us;
  std::uint64_t step = 0;
  auto next = std::chrono::steady_clock::now();
  for (auto _ : state) {
    const std::int64_t t0 = now_ns();
    const Command c = drag(cluster.scene, ++step);
    const std::int64_t t1 = send(c);
    if (t1 < 0) {
      state.SkipWithError("a replica did not apply the drag within 5 s");
      break;
    }
    const double us = static_cast<double>(t1 - t0) / 1e3;
    latency_us.push_back(us);
    state.SetIterationTime(us / 1e6);
    next += std::chrono::milliseconds(20);
    while (std::chrono::steady_clock::now() < next)
      cluster.io.run_for(std::chrono::microseconds(500));
  }
  if (publisher) {
    const auto stats = publisher->finish();
    state.counters["published"] = static_cast<double>(stats.commands);
  }
  state.counters["faces"] = cluster.scene.mesh().face_count();
  state.counters["publishing"] = mode;
  state.counters["p50_us"] = percentile(latency_us, 0.5);
  state.counters["p99_us"] = percentile(latency_us, 0.99);
  state.counters["max_us"] = percentile(latency_us, 1.0);
}
BENCHMARK(BM_DragToAllReplicas)
    ->Args({80000, 0})
    ->Args({80000, 1})
    ->Args({80000, 2})
    ->Iterations(250)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
