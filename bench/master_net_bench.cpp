// Live-cluster timings over loopback with the real transport (master/net Broadcaster,
// protocol/net TcpClient, ReplicaCore), one thread per replica as in a room:
//  BM_DragToAllReplicas: a drag ACTION made on the master (check data + apply) until all
//    8 replicas applied it, at 50 Hz, on an ~80k-face sphere: p50 / p99 (target p99 <= 2 ms).
//  BM_Resync: a replica's state is corrupted; from its rejection of the next command to
//    the snapshot (made by the master on request) restored and verified, at 80k / 320k
//    faces (target <= 150 ms at 320k), with the snapshot's bytes per face.
// Snapshot encode/decode alone: bench/replica_apply_bench.cpp. Run with --benchmark_format=json.
#include <benchmark/benchmark.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "master/net/broadcaster.h"
#include "protocol/frame.h"
#include "protocol/net/tcp_client.h"
#include "protocol/snapshot_blob.h"
#include "replica/corruption.h"
#include "replica/replica_core.h"
#include "replica/scene.h"

using namespace imc;
using namespace imc::protocol;
using Clock = std::chrono::steady_clock;

namespace {

std::int64_t now_ns() { return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count(); }

Command stamp(replica::Scene& master, Command c) {
  set_check_data(c, master.last_seq() + 1, master.hash());
  if (auto* a = std::get_if<Action>(&c)) {
    const glm::vec3 p = master.mesh().position(mesh::VertexId(a->vertex_id));
    a->vertex_position = {p.x, p.y, p.z};
    a->vertex_degree = master.mesh().degree(mesh::VertexId(a->vertex_id));
  }
  if (!master.apply(c)) std::abort();
  return c;
}

replica::Scene sphere(std::int64_t faces) {
  double n = 1;
  while (20.0 * n * n < static_cast<double>(faces)) n += 1;
  replica::Scene s;
  stamp(s, SetQuality{.edge_length_m = static_cast<float>(0.3 * 1.2 / n)});
  Create c;
  c.kind = ModellerKind::blob;
  c.shape = BlobShape::sphere;
  c.centre = {0, 1.1f, -0.3f};
  c.size_m = 0.3f;
  stamp(s, c);
  return s;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

// One replica on its own thread and io_context, as imc-replica runs it.
class BenchReplica {
 public:
  explicit BenchReplica(std::uint16_t port)
      : client_(io_, {}, {[this] { send(make_hello({})); }, [this](std::span<const std::uint8_t> b) { on_data(b); }, {}}) {
    (void)client_.start("127.0.0.1", port);
    thread_ = std::thread([this] { io_.run(); });
  }
  ~BenchReplica() {
    boost::asio::post(io_, [this] {
      client_.stop();
      io_.stop();
    });
    thread_.join();
  }
  // Runs `f` on the replica's thread and waits for it.
  void run(const std::function<void(replica::ReplicaCore&)>& f) {
    std::atomic<bool> done{false};
    boost::asio::post(io_, [&] {
      f(core_);
      done = true;
    });
    while (!done) std::this_thread::yield();
  }
  std::atomic<std::uint64_t> applied_seq{0};
  std::atomic<std::int64_t> applied_ns{0};
  std::atomic<std::int64_t> rejected_ns{0};
  std::atomic<std::int64_t> restored_ns{0};
  std::atomic<std::uint64_t> resyncs{0};

 private:
  void send(const Command& c) { client_.send(net::make_shared_bytes(encode_frame(c))); }
  void on_data(std::span<const std::uint8_t> bytes) {
    decoder_.feed(bytes);
    while (auto f = decoder_.next()) {
      if (!f->ok()) return;
      auto c = decode_command(f->value(), Limits{}, Peer::server);
      if (!c) continue;
      if (std::holds_alternative<Welcome>(c.value())) {
        core_.request_snapshot();
      } else {
        core_.receive(std::move(c.value()));
      }
    }
    const std::uint64_t rejected = core_.counters().rejected;
    core_.drain();
    const std::int64_t t = now_ns();
    if (core_.counters().rejected > rejected) rejected_ns = t;
    for (const auto& c : core_.take_outbox()) send(c);
    (void)core_.take_log();
    if (core_.counters().resyncs > resyncs) {
      restored_ns = t;
      resyncs = core_.counters().resyncs;
    }
    if (core_.phase() == replica::ReplicaPhase::running) {
      applied_ns = t;
      applied_seq = core_.scene().last_seq();
    }
  }

  boost::asio::io_context io_;
  replica::ReplicaCore core_;
  FrameDecoder decoder_;
  net::TcpClient client_;
  std::thread thread_;
};

struct Cluster {
  Cluster(std::int64_t faces, int replicas)
      : scene(sphere(faces)),
        broadcaster(io, {}, {[this] { return encode_snapshot({scene.last_seq(), scene.hash(), scene.to_bytes()}); }, {}, {}}) {
    (void)broadcaster.listen("127.0.0.1", 0);
    for (int i = 0; i < replicas; ++i) nodes.push_back(std::make_unique<BenchReplica>(broadcaster.port()));
    // Every replica joins through a snapshot of the sphere.
    const auto deadline = Clock::now() + std::chrono::seconds(60);
    while (Clock::now() < deadline && !all_at(scene.last_seq())) io.run_for(std::chrono::milliseconds(1));
  }
  bool all_at(std::uint64_t seq) const {
    for (const auto& n : nodes)
      if (n->applied_seq < seq || n->resyncs == 0) return false;
    return true;
  }
  // Sends one command and polls the master's loop until every replica applied it.
  std::int64_t send_and_wait(const Command& c, std::int64_t limit_ms = 5000) {
    broadcaster.send(c);
    const auto deadline = Clock::now() + std::chrono::milliseconds(limit_ms);
    const std::uint64_t seq = sequence_number(c);
    while (Clock::now() < deadline) {
      io.poll();
      bool all = true;
      std::int64_t last = 0;
      for (const auto& n : nodes) {
        if (n->applied_seq < seq) {
          all = false;
          break;
        }
        last = std::max<std::int64_t>(last, n->applied_ns);
      }
      if (all) return last;
    }
    return -1;
  }

  boost::asio::io_context io;
  replica::Scene scene;
  master::net::Broadcaster broadcaster;
  std::vector<std::unique_ptr<BenchReplica>> nodes;
};

void BM_DragToAllReplicas(benchmark::State& state) {
  Cluster cluster(state.range(0), 8);
  if (!cluster.all_at(cluster.scene.last_seq())) {
    state.SkipWithError("replicas did not join");
    return;
  }
  const float radius = 0.08f;
  (void)cluster.send_and_wait(stamp(cluster.scene, Action{.button = 1, .radius = radius, .vertex_id = 0, .phase = DragPhase::begin}));
  std::vector<double> latency_us;
  std::uint64_t step = 0;
  auto next = Clock::now();
  for (auto _ : state) {
    ++step;
    const float d = 0.002f * static_cast<float>(step % 20 < 10 ? step % 20 : 20 - step % 20);
    const std::int64_t t0 = now_ns();  // command creation starts: check data + master apply
    const Command c = stamp(cluster.scene, Action{.button = 1, .radius = radius, .vertex_id = 0,
                                                  .phase = DragPhase::move, .drag_displacement = {0, d, d}});
    const std::int64_t t1 = cluster.send_and_wait(c);
    if (t1 < 0) {
      state.SkipWithError("a replica did not apply the drag within 5 s");
      break;
    }
    const double us = static_cast<double>(t1 - t0) / 1e3;
    latency_us.push_back(us);
    state.SetIterationTime(us / 1e6);
    next += std::chrono::milliseconds(20);  // 50 Hz, as the tracking rate
    while (Clock::now() < next) cluster.io.run_for(std::chrono::microseconds(500));
  }
  state.counters["faces"] = cluster.scene.mesh().face_count();
  state.counters["replicas"] = 8;
  state.counters["p50_us"] = percentile(latency_us, 0.5);
  state.counters["p99_us"] = percentile(latency_us, 0.99);
  state.counters["max_us"] = percentile(latency_us, 1.0);
}
BENCHMARK(BM_DragToAllReplicas)->Arg(80000)->Iterations(250)->UseManualTime()->Unit(benchmark::kMicrosecond);

void BM_Resync(benchmark::State& state) {
  Cluster cluster(state.range(0), 1);
  if (!cluster.all_at(cluster.scene.last_seq())) {
    state.SkipWithError("replica did not join");
    return;
  }
  BenchReplica& r = *cluster.nodes.front();
  std::vector<double> ms;
  std::uint64_t salt = 0;
  for (auto _ : state) {
    r.run([&](replica::ReplicaCore& core) { (void)replica::corrupt(core.mutable_scene_for_corruption(), replica::CorruptionKind::far_vertex, ++salt); });
    const std::uint64_t before = r.resyncs;
    cluster.broadcaster.send(stamp(cluster.scene, SetCursorRadius{.radius_m = 0.1f + 0.001f * static_cast<float>(salt % 50)}));
    const auto deadline = Clock::now() + std::chrono::seconds(30);
    while (r.resyncs == before && Clock::now() < deadline) cluster.io.run_for(std::chrono::microseconds(200));
    if (r.resyncs == before) {
      state.SkipWithError("no resync within 30 s");
      break;
    }
    const double t = static_cast<double>(r.restored_ns - r.rejected_ns) / 1e6;
    ms.push_back(t);
    state.SetIterationTime(t / 1e3);
  }
  const auto blob = encode_snapshot({cluster.scene.last_seq(), cluster.scene.hash(), cluster.scene.to_bytes()});
  state.counters["faces"] = cluster.scene.mesh().face_count();
  state.counters["p50_ms"] = percentile(ms, 0.5);
  state.counters["max_ms"] = percentile(ms, 1.0);
  state.counters["snapshot_bytes_per_face"] = static_cast<double>(blob.size()) / cluster.scene.mesh().face_count();
}
BENCHMARK(BM_Resync)->Arg(80000)->Arg(320000)->Iterations(10)->UseManualTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
