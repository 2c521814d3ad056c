// A big frame through tiny socket buffers over loopback (the e2e `stuck` scenario's
// resync: --send-buffer 4096 on the master, --receive-buffer 4096 on the replica, a
// ~224 KB SNAPSHOT with small frames queued behind it, after the replica did not read
// for a while). The server runs on a thread of its own so that the client can stand still
// (not read) while the server goes on sending, as the stalled replica did.
#include <doctest/doctest.h>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/post.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>
#include <vector>

#include "protocol/net/tcp_client.h"
#include "protocol/net/tcp_server.h"
#include "tests/support/net_test_util.h"

using namespace imc::protocol::net;
using imc::protocol::net::test::run_until;
using namespace std::chrono_literals;

namespace {

std::vector<std::uint8_t> pattern(std::size_t size, std::uint32_t seed) {
  std::vector<std::uint8_t> bytes(size);
  std::uint32_t x = seed;
  for (auto& b : bytes) {
    x = x * 1664525u + 1013904223u;
    b = static_cast<std::uint8_t>(x >> 24);
  }
  return bytes;
}

}  // namespace

TEST_CASE(
    "tcp: a 256 KB frame and 64 small frames behind it cross 4 KB socket buffers after the "
    "client stood still, whole and in order") {
  // The client's SO_RCVBUF must be in place before its SYN: Linux picks the window scale
  // and the first advertised window from it (man 7 tcp). Set after connect (as
  // TcpClient did), the sender kept a 64 KB window in mind (segments of up to 32 KB,
  // half the largest window seen) against an 8 KB buffer: while the client stood still
  // its kernel dropped what did not fit and the sender backed off its retransmissions
  // (seconds), and afterwards every segment was larger than the window, so data moved
  // only by zero-window probes (one window per probe: ~40 KB/s), stalling for whole
  // seconds as the probe timer backed off.
  std::vector<std::uint8_t> expected = pattern(256 * 1024, 1);
  std::vector<SharedBytes> frames{make_shared_bytes(expected)};
  for (std::uint32_t i = 0; i < 64; ++i) {
    frames.push_back(make_shared_bytes(pattern(64, 100 + i)));
    expected.insert(expected.end(), frames.back()->begin(), frames.back()->end());
  }

  boost::asio::io_context server_io;
  auto work = boost::asio::make_work_guard(server_io);
  ServerOptions server_options;
  server_options.send_buffer_bytes = 4096;
  std::atomic<bool> all_queued{false};
  TcpServer* server_ptr = nullptr;
  TcpServer server(server_io, server_options,
                   {[&](SessionId id, const std::string&) {
                      for (const auto& f : frames) server_ptr->send(id, f);
                      all_queued = true;
                    },
                    nullptr, nullptr});
  server_ptr = &server;
  REQUIRE(server.listen("127.0.0.1", 0).ok());
  const std::uint16_t port = server.port();
  std::thread server_thread([&] { server_io.run(); });

  boost::asio::io_context io;
  ClientOptions client_options;
  client_options.receive_buffer_bytes = 4096;
  std::vector<std::uint8_t> received;
  TcpClient client(io, client_options,
                   {nullptr,
                    [&](std::span<const std::uint8_t> b) {
                      received.insert(received.end(), b.begin(), b.end());
                    },
                    nullptr});
  REQUIRE(client.start("127.0.0.1", port).ok());
  const bool connected = run_until(io, [&] { return client.is_connected() && all_queued; });
  // The client stands still (its loop blocked, nothing read) while the server sends.
  std::this_thread::sleep_for(500ms);
  const auto t0 = std::chrono::steady_clock::now();
  const bool arrived =
      connected && run_until(
                       io, [&] { return received.size() >= expected.size(); }, 3000ms);
  const auto took = std::chrono::steady_clock::now() - t0;

  client.stop();
  boost::asio::post(server_io, [&] { server.close(); });
  work.reset();
  server_thread.join();

  REQUIRE(connected);
  INFO("received " << received.size() << " of " << expected.size() << " bytes in "
                   << std::chrono::duration_cast<std::chrono::milliseconds>(took).count() << " ms");
  REQUIRE(arrived);
  CHECK(received == expected);  // whole, in order: the small frames after the big one
}
