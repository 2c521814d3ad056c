// Tracking protocol and transport speed: reply parse and write rate (replies/s), and
// the TCP round trip on loopback of one ACTION-sized frame (120 bytes) broadcast to 8
// clients that each answer with an 8-byte ack (p50/p99 in microseconds, server on the
// benchmark thread, the 8 clients on a second io_context thread).
// Run: imc-bench-protocol_tracking --benchmark_format=json
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include <boost/asio/executor_work_guard.hpp>

#include "protocol/net/tcp_client.h"
#include "protocol/net/tcp_server.h"
#include "protocol/tracking.h"
#include "tracksim/script.h"

using namespace imc::protocol;
using namespace imc::protocol::net;

namespace {

// A reply of the size the simulator sends: both targets with noisy numbers, joy0/joy1.
std::string sample_reply() {
  auto s = imc::tracksim::TrackSimScript::parse(
      "imc-tracksim-script 1\nnoise tremor 2 tracking 1\nglasses 0 pos 0 1.7 0.5 ypr 10 -12 0\n"
      "glasses 10 pos 1 1.7 0 ypr 60 -10 0\njoystick 0 pos 0.2 1.3 0.2 ypr 0 -20 5\n"
      "joystick 10 pos 0.9 1.2 -0.3 ypr 80 -30 0\ntrigger 0 0.5\n",
      "bench.track");
  SimSample x = s->sample(3.21);
  x.frame.id = 123456;
  return write_reply(x.frame).value();
}

void BM_TrackingParseReply(benchmark::State& state) {
  const std::string line = sample_reply();
  for (auto _ : state) {
    auto r = parse_reply(line);
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(line.size()));
  state.counters["reply_bytes"] = static_cast<double>(line.size());
}
BENCHMARK(BM_TrackingParseReply);

void BM_TrackingWriteReply(benchmark::State& state) {
  const TrackingFrame frame = parse_reply(sample_reply()).value();
  for (auto _ : state) {
    auto r = write_reply(frame);
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_TrackingWriteReply);

void BM_TcpBroadcastRoundTrip8(benchmark::State& state) {
  constexpr int kClients = 8;
  constexpr std::size_t kFrameBytes = 120;  // an encoded ACTION frame
  boost::asio::io_context server_io, client_io;
  std::size_t acked = 0;
  TcpServer server(
      server_io, {},
      {nullptr, [&](SessionId, std::span<const std::uint8_t> b) { acked += b.size(); }, nullptr});
  if (!server.listen("127.0.0.1", 0).ok()) {
    state.SkipWithError("listen failed");
    return;
  }
  const SharedBytes ack = make_shared_bytes(std::string(8, 'k'));
  std::vector<std::unique_ptr<TcpClient>> clients;
  std::vector<std::size_t> pending(kClients, 0);
  for (int i = 0; i < kClients; ++i) {
    clients.push_back(std::make_unique<TcpClient>(
        client_io, ClientOptions{},
        ClientHandlers{nullptr,
                       [&, i](std::span<const std::uint8_t> b) {
                         pending[i] += b.size();
                         for (; pending[i] >= kFrameBytes; pending[i] -= kFrameBytes)
                           clients[i]->send(ack);
                       },
                       nullptr}));
    (void)clients.back()->start("127.0.0.1", server.port());  // numeric address: cannot fail
  }
  auto guard = boost::asio::make_work_guard(client_io);
  std::thread client_thread([&] { client_io.run(); });
  while (server.session_count() < kClients) server_io.run_one_for(std::chrono::milliseconds(10));

  const SharedBytes frame = make_shared_bytes(std::vector<std::uint8_t>(kFrameBytes, 0x5a));
  std::vector<double> samples_us;
  std::size_t expected = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    server.broadcast(frame);
    expected += kClients * ack->size();
    while (acked < expected) server_io.run_one();
    const auto end = std::chrono::steady_clock::now();
    const double us = std::chrono::duration<double, std::micro>(end - start).count();
    samples_us.push_back(us);
    state.SetIterationTime(us * 1e-6);
  }
  guard.reset();
  client_io.stop();
  client_thread.join();
  clients.clear();
  if (!samples_us.empty()) {
    std::sort(samples_us.begin(), samples_us.end());
    auto pct = [&](double p) {
      return samples_us[static_cast<std::size_t>(p * static_cast<double>(samples_us.size() - 1))];
    };
    state.counters["p50_us"] = pct(0.50);
    state.counters["p99_us"] = pct(0.99);
    state.counters["max_us"] = samples_us.back();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_TcpBroadcastRoundTrip8)->UseManualTime()->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
