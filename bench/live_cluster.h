// The live cluster of the network benches (bench/master_net_bench.cpp,
// bench/publish_nats_bench.cpp): a master Broadcaster on loopback and replicas, each a
// ReplicaCore on its own thread and io_context as imc-replica runs it, with the
// timestamps the benches read. Header-only; not a bench program.
#pragma once

#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <thread>
#include <vector>

#include "bench/engine_fixtures.h"
#include "master/net/broadcaster.h"
#include "protocol/frame.h"
#include "protocol/net/tcp_client.h"
#include "protocol/snapshot_blob.h"
#include "replica/replica_core.h"
#include "replica/scene.h"

namespace imc::bench {

using Clock = std::chrono::steady_clock;
using namespace imc::protocol;

inline std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

// One replica on its own thread and io_context, as imc-replica runs it.
class BenchReplica {
 public:
  explicit BenchReplica(std::uint16_t port)
      : client_(io_, {},
                {[this] { send(make_hello({})); },
                 [this](std::span<const std::uint8_t> b) { on_data(b); },
                 {}}) {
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
  std::atomic<std::int64_t> snapshot_rx_ns{0};
  std::atomic<std::int64_t> rx_ns{0};
  std::atomic<std::uint64_t> resyncs{0};

 private:
  void send(const Command& c) { client_.send(net::make_shared_bytes(encode_frame(c))); }
  void on_data(std::span<const std::uint8_t> bytes) {
    rx_ns = now_ns();  // this thread runs with the bytes in hand
    decoder_.feed(bytes);
    while (auto f = decoder_.next()) {
      if (!f->ok()) return;
      auto c = decode_command(f->value(), Limits{}, Peer::server);
      if (!c) continue;
      if (std::holds_alternative<Welcome>(c.value())) {
        core_.request_snapshot();
      } else {
        if (std::holds_alternative<Snapshot>(c.value()))
          snapshot_rx_ns = now_ns();  // whole blob arrived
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
      : scene(sphere(faces)), broadcaster(io, {}, {[this] { return snapshot(); }, {}, {}, {}}) {
    (void)broadcaster.listen("127.0.0.1", 0);
    for (int i = 0; i < replicas; ++i)
      nodes.push_back(std::make_unique<BenchReplica>(broadcaster.port()));
    // Every replica joins through a snapshot of the sphere.
    const auto deadline = Clock::now() + std::chrono::seconds(60);
    while (Clock::now() < deadline && !all_at(scene.last_seq()))
      io.run_for(std::chrono::milliseconds(1));
  }
  // As MasterCore::snapshot: canonical bytes, then the cached segment encoder. With
  // `columns` false the mesh records are deflated as they are (the snapshot of
  // before version 3's column segments, for a baseline in the same run).
  bool columns = true;
  Bytes snapshot() {
    const std::int64_t t0 = now_ns();
    contents.seq = scene.last_seq();
    contents.state_hash = scene.hash();
    scene.to_bytes_into(contents.raw);
    Bytes blob = columns ? encoder.encode(contents, replica::Scene::snapshot_sections(contents.raw))
                         : encoder.encode(contents, replica::Scene::section_offsets(contents.raw));
    encode_ns = now_ns() - t0;
    return blob;
  }
  bool all_at(std::uint64_t seq) const {
    for (const auto& n : nodes)
      if (n->applied_seq < seq || n->resyncs == 0) return false;
    return true;
  }
  // Sends one command and runs the master's loop until every replica applied it. The
  // loop blocks in the reactor between events, as imc-master's io_context.run() does:
  // a master thread spinning on poll() would take one of the machine's few cores from
  // the replicas it waits for (it did: p99 4-7 ms). The latency is read from the
  // replicas' own timestamps, so how soon this loop notices does not enter it.
  std::int64_t send_and_wait(const Command& c, std::int64_t limit_ms = 5000) {
    return send_and_wait_then([] {}, c, limit_ms);
  }
  // The same, running `after_send` right after the sockets got the command (where the
  // live master runs its on_command hooks: recording, publishing).
  template <class F>
  std::int64_t send_and_wait_then(F&& after_send, const Command& c, std::int64_t limit_ms = 5000) {
    broadcaster.send(c);
    sent_ns = now_ns();
    after_send();
    const auto deadline = Clock::now() + std::chrono::milliseconds(limit_ms);
    const std::uint64_t seq = sequence_number(c);
    while (Clock::now() < deadline) {
      io.run_for(std::chrono::microseconds(100));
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
  SnapshotEncoder encoder;
  SnapshotContents contents;   // reused canonical-bytes buffer
  std::int64_t sent_ns = 0;    // the last send_and_wait's command handed to the sockets
  std::int64_t encode_ns = 0;  // the last snapshot's encode time
  master::net::Broadcaster broadcaster;
  std::vector<std::unique_ptr<BenchReplica>> nodes;
};

}  // namespace imc::bench
