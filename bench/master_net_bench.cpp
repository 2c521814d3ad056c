// Live-cluster timings over loopback with the real transport (master/net Broadcaster,
// protocol/net TcpClient, ReplicaCore), one thread per replica as in a room:
//  BM_DragToAllReplicas: a drag ACTION made on the master (check data + apply) until all
//    8 replicas applied it, at 50 Hz, on an ~80k-face sphere: p50 / p99 (target p99 <= 2 ms).
//  BM_DragToAllReplicasWal: the same with the master's write-ahead log off / per tick.
//  BM_Resync: a replica's state is corrupted; from its rejection of the next command to
//    the snapshot (made by the master on request) restored and verified, at 80k / 320k
//    faces (target <= 150 ms at 320k), with the snapshot's bytes per face and the
//    encode / transfer / restore split. BM_ResyncCold: the same with the master's
//    snapshot cache dropped first (the first snapshot of a session).
// Snapshot encode/decode alone: bench/replica_apply_bench.cpp. Run with --benchmark_format=json.
#include <benchmark/benchmark.h>

#include <stdlib.h>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "bench/engine_fixtures.h"
#include "bench/live_cluster.h"
#include "master/net/broadcaster.h"
#include "master/net/durable_session.h"
#include "protocol/frame.h"
#include "protocol/net/large_buffers.h"
#include "protocol/net/tcp_client.h"
#include "protocol/snapshot_blob.h"
#include "replica/corruption.h"
#include "replica/replica_core.h"
#include "replica/scene.h"

using namespace imc;
using namespace imc::protocol;
using imc::bench::percentile;
using imc::bench::sphere;
using imc::bench::stamp;
using Clock = std::chrono::steady_clock;

namespace {

using imc::bench::BenchReplica;
using imc::bench::Cluster;
using imc::bench::now_ns;

// The master's write-ahead log as imc-master writes it (master/net/durable_session.h):
// mode 0 none, 1 wal_flush "off" (chunks of 64, no sync), 2 "tick" (each command's
// batch written before the send, fdatasync on the writer thread), 3 "tick" with
// wal_sync_interval_ms = 1000 (at most one fdatasync a second); keyframes every 300
// commands or 5 s from canonical bytes copied on this thread, written by the keyframe
// thread. Into a fresh folder under $TMPDIR (default /tmp).
struct BenchWal {
  explicit BenchWal(int mode, const replica::Scene& scene) : mode(mode) {
    if (mode == 0) return;
    char tmpl[] = "/tmp/imc-wal-bench.XXXXXX";
    dir = ::mkdtemp(tmpl);
    (void)file.open(dir + "/master.clog", 0, mode >= 2, mode == 3 ? 1000 : 0);
    // The chain goes on from the sphere's commands (the bytes' meaning does not matter
    // here, their size and the write pattern do).
    log.emplace(record::CommandLogWriter::continuing(0, 0, scene.last_seq(), scene.hash()));
    keyframes = std::make_unique<master::net::KeyframeWriter>(dir);
    last_keyframe = Clock::now();
  }
  ~BenchWal() {
    if (mode == 0) return;
    (void)file.close();
    (void)keyframes->close();
    std::filesystem::remove_all(dir);
  }
  void before_send(const Command& c, std::uint64_t post_hash) {
    if (mode == 0) return;
    if (!log->add(c, post_hash)) std::abort();  // the chain is the bench's own
    if (mode >= 2) log->flush_commands();
    const auto bytes = log->take_bytes();
    if (bytes.empty()) return;
    (void)file.append(bytes);
    file.request_sync();
  }
  void after_send(const replica::Scene& scene) {
    if (mode == 0) return;
    const auto now = Clock::now();
    if (scene.last_seq() - keyframe_seq < 300 && now - last_keyframe < std::chrono::seconds(5))
      return;
    keyframe_seq = scene.last_seq();
    last_keyframe = now;
    keyframes->submit(record::Keyframe{scene.last_seq(), scene.hash(), scene.to_bytes()});
  }
  int mode;
  std::string dir;
  master::net::WalFile file;
  std::optional<record::CommandLogWriter> log;
  std::unique_ptr<master::net::KeyframeWriter> keyframes;
  std::uint64_t keyframe_seq = 0;
  Clock::time_point last_keyframe;
};

void drag_to_all(benchmark::State& state, int wal_mode) {
  Cluster cluster(state.range(0), 8);
  if (!cluster.all_at(cluster.scene.last_seq())) {
    state.SkipWithError("replicas did not join");
    return;
  }
  const float radius = 0.08f;
  (void)cluster.send_and_wait(
      stamp(cluster.scene,
            Action{.button = 1, .radius = radius, .vertex_id = 0, .phase = DragPhase::begin}));
  BenchWal wal(wal_mode, cluster.scene);
  std::vector<double> latency_us, master_us, deliver_us, apply_us;
  std::uint64_t step = 0;
  auto next = Clock::now();
  for (auto _ : state) {
    ++step;
    const float d = 0.002f * static_cast<float>(step % 20 < 10 ? step % 20 : 20 - step % 20);
    const std::int64_t t0 = now_ns();  // command creation starts: check data + master apply
    const Command c = stamp(cluster.scene, Action{.button = 1,
                                                  .radius = radius,
                                                  .vertex_id = 0,
                                                  .phase = DragPhase::move,
                                                  .drag_displacement = {0, d, d}});
    wal.before_send(c, cluster.scene.hash());
    const std::int64_t t1 = cluster.send_and_wait(c);
    wal.after_send(cluster.scene);
    if (t1 < 0) {
      state.SkipWithError("a replica did not apply the drag within 5 s");
      break;
    }
    const double us = static_cast<double>(t1 - t0) / 1e3;
    latency_us.push_back(us);
    // Where the time goes: the master (check data, apply, frame, 8 socket writes),
    // then until the last replica thread ran with the bytes (loopback + wake-up +
    // waiting for a core), then until the last one had applied.
    std::int64_t last_rx = 0;
    for (const auto& n : cluster.nodes) last_rx = std::max<std::int64_t>(last_rx, n->rx_ns);
    master_us.push_back(static_cast<double>(cluster.sent_ns - t0) / 1e3);
    deliver_us.push_back(static_cast<double>(last_rx - cluster.sent_ns) / 1e3);
    apply_us.push_back(static_cast<double>(t1 - last_rx) / 1e3);
    state.SetIterationTime(us / 1e6);
    next += std::chrono::milliseconds(20);  // 50 Hz, as the tracking rate
    while (Clock::now() < next) cluster.io.run_for(std::chrono::microseconds(500));
  }
  state.counters["faces"] = cluster.scene.mesh().face_count();
  state.counters["replicas"] = 8;
  state.counters["p50_us"] = percentile(latency_us, 0.5);
  state.counters["p99_us"] = percentile(latency_us, 0.99);
  state.counters["max_us"] = percentile(latency_us, 1.0);
  state.counters["master_p50_us"] = percentile(master_us, 0.5);
  state.counters["master_p99_us"] = percentile(master_us, 0.99);
  state.counters["deliver_p50_us"] = percentile(deliver_us, 0.5);
  state.counters["deliver_p99_us"] = percentile(deliver_us, 0.99);
  state.counters["last_apply_p50_us"] = percentile(apply_us, 0.5);
  state.counters["last_apply_p99_us"] = percentile(apply_us, 0.99);
  if (wal_mode != 0) {
    state.counters["wal_syncs"] = static_cast<double>(wal.file.syncs());
    state.counters["keyframes"] = static_cast<double>(wal.keyframes->written());
  }
}
void BM_DragToAllReplicas(benchmark::State& state) {
  drag_to_all(state, 0);
}
BENCHMARK(BM_DragToAllReplicas)
    ->Arg(80000)
    ->Iterations(250)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);
// The same with the write-ahead log: Args(faces, mode) as BenchWal (0: none, the
// baseline in the same run; 1: wal_flush "off"; 2: "tick"; 3: "tick", 1 s sync bound). 500 drags =
// 10 s at 50 Hz, so two keyframes fall inside.
void BM_DragToAllReplicasWal(benchmark::State& state) {
  drag_to_all(state, static_cast<int>(state.range(1)));
}
BENCHMARK(BM_DragToAllReplicasWal)
    ->Args({80000, 0})
    ->Args({80000, 1})
    ->Args({80000, 2})
    ->Args({80000, 3})
    ->Iterations(500)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

// Per resync: total = replica's rejection -> restored and verified; encode = the
// master's snapshot hook; restore = whole blob received -> restored and verified
// (decode + inflate + from_bytes + hash check); transfer = the rest (request, frame
// encode, loopback, reads). `cold` drops the master's segment cache before each
// request (every segment deflated, as for the first snapshot of a session).
void resync(benchmark::State& state, bool cold) {
  Cluster cluster(state.range(0), 1);
  if (!cluster.all_at(cluster.scene.last_seq())) {
    state.SkipWithError("replica did not join");
    return;
  }
  cluster.columns = state.range(1) != 0;
  BenchReplica& r = *cluster.nodes.front();
  std::vector<double> ms, encode_ms, restore_ms, transfer_ms;
  std::uint64_t salt = 0;
  for (auto _ : state) {
    r.run([&](replica::ReplicaCore& core) {
      (void)replica::corrupt(core.mutable_scene_for_corruption(),
                             replica::CorruptionKind::far_vertex, ++salt);
    });
    if (cold) cluster.encoder = SnapshotEncoder{};
    const std::uint64_t before = r.resyncs;
    cluster.broadcaster.send(stamp(
        cluster.scene, SetCursorRadius{.radius_m = 0.1f + 0.001f * static_cast<float>(salt % 50)}));
    const auto deadline = Clock::now() + std::chrono::seconds(30);
    while (r.resyncs == before && Clock::now() < deadline)
      cluster.io.run_for(std::chrono::microseconds(200));
    if (r.resyncs == before) {
      state.SkipWithError("no resync within 30 s");
      break;
    }
    const double t = static_cast<double>(r.restored_ns - r.rejected_ns) / 1e6;
    ms.push_back(t);
    encode_ms.push_back(static_cast<double>(cluster.encode_ns) / 1e6);
    restore_ms.push_back(static_cast<double>(r.restored_ns - r.snapshot_rx_ns) / 1e6);
    transfer_ms.push_back(t - encode_ms.back() - restore_ms.back());
    state.SetIterationTime(t / 1e3);
  }
  SnapshotContents contents{cluster.scene.last_seq(), cluster.scene.hash(),
                            cluster.scene.to_bytes()};
  const auto blob =
      cluster.columns
          ? encode_snapshot(contents, 1, replica::Scene::snapshot_sections(contents.raw))
          : encode_snapshot(contents, 1, replica::Scene::section_offsets(contents.raw));
  state.counters["faces"] = cluster.scene.mesh().face_count();
  state.counters["p50_ms"] = percentile(ms, 0.5);
  state.counters["max_ms"] = percentile(ms, 1.0);
  state.counters["encode_p50_ms"] = percentile(encode_ms, 0.5);
  state.counters["transfer_p50_ms"] = percentile(transfer_ms, 0.5);
  state.counters["restore_p50_ms"] = percentile(restore_ms, 0.5);
  state.counters["snapshot_bytes_per_face"] =
      static_cast<double>(blob.size()) / cluster.scene.mesh().face_count();
}
void BM_Resync(benchmark::State& state) {
  resync(state, false);
}
void BM_ResyncCold(benchmark::State& state) {
  resync(state, true);
}
// Arguments: faces, columns (1: the master's snapshot, version 3 column segments; 0: the
// mesh records deflated as they are, the snapshot before them, as a baseline).
BENCHMARK(BM_Resync)
    ->ArgsProduct({{80000, 320000, 1000000}, {0, 1}})
    ->Iterations(10)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ResyncCold)
    ->ArgsProduct({{80000, 320000, 1000000}, {0, 1}})
    ->Iterations(5)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

// As in imc-master and imc-replica, whose Broadcaster / ReplicaLink set it before the
// session builds any mesh: here the spheres are built before the cluster, so first.
int main(int argc, char** argv) {
  imc::protocol::net::keep_large_buffers();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
