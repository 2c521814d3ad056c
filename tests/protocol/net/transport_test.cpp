// The Boost.Asio transport over loopback (127.0.0.1, ephemeral ports): round trip,
// broadcast of one shared buffer to 8 clients, the bounded write queue, reconnect with
// backoff after a server restart, UDP datagrams.
#include <doctest/doctest.h>
#include <boost/asio/ip/tcp.hpp>

#include <map>
#include <string>
#include <vector>

#include "protocol/net/backoff.h"
#include "protocol/net/tcp_client.h"
#include "protocol/net/tcp_server.h"
#include "protocol/net/udp.h"
#include "tests/support/net_test_util.h"

using namespace imc::protocol::net;
using imc::protocol::net::test::drain;
using imc::protocol::net::test::run_until;
using namespace std::chrono_literals;

TEST_CASE("backoff: exponential, capped, overflow-free") {
  BackoffPolicy p{100ms, 5000ms, 2};
  std::vector<long> got;
  for (std::uint32_t a = 0; a < 9; ++a)
    got.push_back(static_cast<long>(backoff_delay(p, a).count()));
  CHECK(got == std::vector<long>{100, 200, 400, 800, 1600, 3200, 5000, 5000, 5000});
  CHECK(backoff_delay(p, 4000000000u) == 5000ms);
  CHECK(backoff_delay({250ms, 1000ms, 1}, 30) == 250ms);
  CHECK(backoff_delay({9000ms, 1000ms, 2}, 0) == 1000ms);
  CHECK(backoff_delay({0ms, 1000ms, 2}, 5) == 0ms);
  CHECK(backoff_delay({3ms, 1000ms, 10}, 2) == 300ms);
  CHECK(backoff_delay({3ms, 1000ms, 0}, 2) == 3ms);  // factor 0 reads as 1
}

TEST_CASE("tcp: round trip between a client and an echo server") {
  boost::asio::io_context io;
  std::string peer;
  TcpServer* server_ptr = nullptr;
  TcpServer server(io, {},
                   {[&](SessionId, const std::string& p) { peer = p; },
                    [&](SessionId id, std::span<const std::uint8_t> b) {
                      server_ptr->send(
                          id, make_shared_bytes(std::vector<std::uint8_t>(b.begin(), b.end())));
                    },
                    nullptr});
  server_ptr = &server;
  REQUIRE(server.listen("127.0.0.1", 0).ok());
  REQUIRE(server.port() != 0);
  std::string received;
  TcpClient client(
      io, {}, {nullptr, [&](std::span<const std::uint8_t> b) { received += as_text(b); }, nullptr});
  REQUIRE(client.start("127.0.0.1", server.port()).ok());
  REQUIRE(run_until(io, [&] { return client.is_connected(); }));
  CHECK_FALSE(client.send(nullptr));
  REQUIRE(client.send(make_shared_bytes("hello, master\n")));
  REQUIRE(run_until(io, [&] { return received.size() >= 14; }));
  CHECK(received == "hello, master\n");
  CHECK(peer.rfind("127.0.0.1:", 0) == 0);
  CHECK(server.session_count() == 1);
  CHECK(client.connections() == 1);
}

TEST_CASE("tcp: listen and connect errors are values") {
  boost::asio::io_context io;
  TcpServer a(io, {}, {});
  REQUIRE(a.listen("127.0.0.1", 0).ok());
  TcpServer b(io, {}, {});
  const auto taken = b.listen("127.0.0.1", a.port());
  REQUIRE_FALSE(taken.ok());
  CHECK(taken.error().message() ==
        "listen 127.0.0.1:" + std::to_string(a.port()) + ": Address already in use");
  CHECK(taken.error().kind() == imc::base::ErrorKind::io);
  const auto bad = b.listen("300.1.2.3", 0);
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().message().rfind("listen: bad address '300.1.2.3': ", 0) == 0);
  TcpClient c(io, {}, {});
  CHECK(c.start("not-an-address", 1)
            .error()
            .message()
            .rfind("connect: bad address 'not-an-address': ", 0) == 0);
}

TEST_CASE("tcp: one shared buffer broadcast to 8 clients, no copies") {
  boost::asio::io_context io;
  TcpServer server(io, {}, {});
  REQUIRE(server.listen("127.0.0.1", 0).ok());
  std::vector<std::unique_ptr<TcpClient>> clients;
  std::vector<std::string> received(8);
  for (int i = 0; i < 8; ++i) {
    clients.push_back(std::make_unique<TcpClient>(
        io, ClientOptions{},
        ClientHandlers{nullptr,
                       [&, i](std::span<const std::uint8_t> b) { received[i] += as_text(b); },
                       nullptr}));
    REQUIRE(clients.back()->start("127.0.0.1", server.port()).ok());
  }
  REQUIRE(run_until(io, [&] { return server.session_count() == 8; }));
  const std::string payload(120, 'A');
  const SharedBytes frame = make_shared_bytes(payload);
  CHECK(server.broadcast(frame) == 8);
  CHECK(frame.use_count() == 9);  // each session queues the same buffer
  REQUIRE(run_until(io, [&] {
    for (const auto& r : received)
      if (r.size() < payload.size()) return false;
    return true;
  }));
  for (const auto& r : received) CHECK(r == payload);
  CHECK(frame.use_count() == 1);  // released once written
}

TEST_CASE(
    "tcp: a client that never reads is disconnected at the queue limit; the others keep "
    "receiving") {
  boost::asio::io_context io;
  ServerOptions options;
  options.write_queue_limit_bytes = 64 * 1024;
  options.send_buffer_bytes = 4096;
  std::map<SessionId, std::string> disconnects;
  TcpServer server(io, options, {nullptr, nullptr, [&](SessionId id, const std::string& why) {
                                   disconnects[id] = why;
                                 }});
  REQUIRE(server.listen("127.0.0.1", 0).ok());

  // The stuck client: a tiny receive buffer and no read, ever. It connects first (session 1).
  boost::asio::ip::tcp::socket stuck(io);
  stuck.open(boost::asio::ip::tcp::v4());
  stuck.set_option(boost::asio::socket_base::receive_buffer_size(2048));
  stuck.connect({boost::asio::ip::make_address("127.0.0.1"), server.port()});
  REQUIRE(run_until(io, [&] { return server.session_count() == 1; }));

  std::vector<std::unique_ptr<TcpClient>> readers;
  std::vector<std::size_t> got(7, 0);
  for (int i = 0; i < 7; ++i) {
    readers.push_back(std::make_unique<TcpClient>(
        io, ClientOptions{},
        ClientHandlers{nullptr, [&, i](std::span<const std::uint8_t> b) { got[i] += b.size(); },
                       nullptr}));
    REQUIRE(readers.back()->start("127.0.0.1", server.port()).ok());
  }
  REQUIRE(run_until(io, [&] { return server.session_count() == 8; }));

  const SharedBytes chunk = make_shared_bytes(std::vector<std::uint8_t>(1024, 7));
  std::size_t sent = 0;
  std::size_t stuck_queue_before = 0;
  for (int round = 0; round < 4000 && disconnects.empty(); ++round) {
    stuck_queue_before = server.queued_bytes(1);
    server.broadcast(chunk);
    sent += chunk->size();
    REQUIRE(run_until(io, [&] {
      for (std::size_t g : got)
        if (g < sent) return false;
      return true;
    }));
  }
  REQUIRE(disconnects.size() == 1);
  REQUIRE(disconnects.count(1) == 1);
  CHECK(disconnects[1] == "write queue limit: 65536 bytes queued + 1024 would exceed 65536");
  CHECK(stuck_queue_before == 65536);  // it went on the limit, not on a timer
  CHECK(server.session_count() == 7);
  // The others go on receiving everything (each round drained, so their queues stay short).
  for (int round = 0; round < 100; ++round) {
    CHECK(server.broadcast(chunk) == 7);
    sent += chunk->size();
    REQUIRE(run_until(io, [&] {
      for (std::size_t g : got)
        if (g < sent) return false;
      return true;
    }));
  }
  for (std::size_t g : got) CHECK(g == sent);
  CHECK(disconnects.size() == 1);
}

TEST_CASE("tcp: the client's write queue is bounded too; past it the client reconnects") {
  boost::asio::io_context io;
  TcpServer server(io, {}, {});
  REQUIRE(server.listen("127.0.0.1", 0).ok());
  std::vector<std::string> reasons;
  ClientOptions options;
  options.write_queue_limit_bytes = 4096;
  options.backoff = {1ms, 1ms, 2};
  TcpClient client(io, options, {nullptr, nullptr, [&](const std::string& why, std::int64_t) {
                                   reasons.push_back(why);
                                 }});
  REQUIRE(client.start("127.0.0.1", server.port()).ok());
  REQUIRE(run_until(io, [&] { return client.is_connected(); }));
  const SharedBytes chunk = make_shared_bytes(std::vector<std::uint8_t>(1024, 1));
  for (int i = 0; i < 4; ++i) CHECK(client.send(chunk));  // no io runs: nothing is written yet
  CHECK_FALSE(client.send(chunk));
  REQUIRE(reasons.size() == 1);
  CHECK(reasons[0] == "write queue limit: 4096 bytes queued + 1024 would exceed 4096");
  CHECK_FALSE(client.is_connected());
  REQUIRE(run_until(io, [&] { return client.connections() == 2; }));
}

TEST_CASE("tcp: the server refuses sessions past max_sessions") {
  boost::asio::io_context io;
  ServerOptions options;
  options.max_sessions = 2;
  TcpServer server(io, options, {});
  REQUIRE(server.listen("127.0.0.1", 0).ok());
  std::vector<std::unique_ptr<TcpClient>> clients;
  for (int i = 0; i < 3; ++i) {
    clients.push_back(
        std::make_unique<TcpClient>(io, ClientOptions{{1000ms, 1000ms, 2}}, ClientHandlers{}));
    REQUIRE(clients.back()->start("127.0.0.1", server.port()).ok());
  }
  REQUIRE(run_until(io, [&] { return server.rejected_connections() == 1; }));
  CHECK(server.session_count() == 2);
}

TEST_CASE("tcp: the client retries with backoff and reconnects after a server restart") {
  boost::asio::io_context io;
  // A free port with nobody listening on it.
  std::uint16_t port = 0;
  {
    TcpServer probe(io, {}, {});
    REQUIRE(probe.listen("127.0.0.1", 0).ok());
    port = probe.port();
  }
  std::vector<std::string> reasons;
  std::vector<std::int64_t> delays;
  int connects = 0;
  std::string received;
  ClientOptions options;
  options.backoff = {4ms, 16ms, 2};
  TcpClient client(
      io, options,
      {[&] { ++connects; }, [&](std::span<const std::uint8_t> b) { received += as_text(b); },
       [&](const std::string& why, std::int64_t retry) {
         reasons.push_back(why);
         delays.push_back(retry);
       }});
  REQUIRE(client.start("127.0.0.1", port).ok());
  REQUIRE(run_until(io, [&] { return delays.size() >= 4; }));
  CHECK(reasons[0] == "connect 127.0.0.1:" + std::to_string(port) + ": Connection refused");
  CHECK(std::vector<std::int64_t>(delays.begin(), delays.begin() + 4) ==
        std::vector<std::int64_t>{4, 8, 16, 16});

  auto greet = [](TcpServer*& self) {
    return ServerHandlers{
        [&self](SessionId id, const std::string&) { self->send(id, make_shared_bytes("hi\n")); },
        nullptr, nullptr};
  };
  TcpServer* first_ptr = nullptr;
  auto first = std::make_unique<TcpServer>(io, ServerOptions{}, greet(first_ptr));
  first_ptr = first.get();
  REQUIRE(first->listen("127.0.0.1", port).ok());
  REQUIRE(run_until(io, [&] { return connects == 1 && received == "hi\n"; }));
  CHECK(client.failed_attempts() == 0);

  reasons.clear();
  delays.clear();
  first->close();
  first.reset();
  REQUIRE(run_until(io, [&] { return !reasons.empty(); }));
  CHECK(reasons[0] == "server closed the connection");
  CHECK(delays[0] == 4);  // a fresh connection loss starts the schedule again
  CHECK_FALSE(client.is_connected());
  CHECK_FALSE(client.send(make_shared_bytes("lost\n")));

  TcpServer* second_ptr = nullptr;
  TcpServer second(io, {}, greet(second_ptr));
  second_ptr = &second;
  REQUIRE(second.listen("127.0.0.1", port).ok());
  REQUIRE(run_until(io, [&] { return connects == 2 && received == "hi\nhi\n"; }));
  CHECK(client.connections() == 2);
  client.stop();
  CHECK(reasons.back() == "client stopped");
  CHECK(delays.back() == -1);
}

TEST_CASE("udp: datagrams to a list of unicast targets") {
  boost::asio::io_context io;
  std::vector<std::string> a, b;
  std::string sender;
  UdpReceiver ra(io, [&](std::span<const std::uint8_t> d, const std::string& from) {
    a.emplace_back(as_text(d));
    sender = from;
  });
  UdpReceiver rb(
      io, [&](std::span<const std::uint8_t> d, const std::string&) { b.emplace_back(as_text(d)); });
  REQUIRE(ra.open("127.0.0.1", 0).ok());
  REQUIRE(rb.open("127.0.0.1", 0).ok());
  UdpSender tx(io);
  REQUIRE(tx.open({{"127.0.0.1", ra.port()}, {"127.0.0.1", rb.port()}}).ok());
  for (const char* m : {"one", "two", "three"}) CHECK(tx.send(make_shared_bytes(m)));
  REQUIRE(run_until(io, [&] { return a.size() == 3 && b.size() == 3; }));
  // Loopback keeps order here; the sync buffer itself never relies on it.
  CHECK(a == std::vector<std::string>{"one", "two", "three"});
  CHECK(b == a);
  CHECK(sender.rfind("127.0.0.1:", 0) == 0);
  CHECK_FALSE(tx.send(make_shared_bytes(std::vector<std::uint8_t>(kMaxDatagramBytes + 1, 0))));
  CHECK(tx.send_errors() == 0);
}

TEST_CASE("udp: a multicast group on the loopback interface") {
  boost::asio::io_context io;
  std::vector<std::string> got;
  UdpReceiver rx(io, [&](std::span<const std::uint8_t> d, const std::string&) {
    got.emplace_back(as_text(d));
  });
  // Bound to the group itself and joined on 127.0.0.1: nothing leaves the host.
  REQUIRE(rx.open("239.255.77.1", 0, std::string("239.255.77.1"), "127.0.0.1").ok());
  UdpSender tx(io);
  UdpSenderOptions options;
  options.multicast_ttl = 0;
  options.multicast_interface = "127.0.0.1";
  REQUIRE(tx.open({{"239.255.77.1", rx.port()}}, options).ok());
  CHECK(tx.send(make_shared_bytes("sync 1")));
  CHECK(tx.send(make_shared_bytes("sync 2")));
  REQUIRE(run_until(io, [&] { return got.size() == 2; }));
  CHECK(got == std::vector<std::string>{"sync 1", "sync 2"});
}

TEST_CASE("udp: open errors are values") {
  boost::asio::io_context io;
  UdpSender tx(io);
  CHECK(tx.open({}).error().message() == "udp sender: no targets");
  CHECK(tx.open({{"1.2.3", 5}}).error().message().rfind("udp sender: bad address '1.2.3': ", 0) ==
        0);
  CHECK(tx.open({{"127.0.0.1", 5}, {"::1", 5}}).error().message() ==
        "udp sender: targets mix IPv4 and IPv6");
  UdpReceiver rx(io, nullptr);
  CHECK(rx.open("0.0.0.0", 0, std::string("10.0.0.1")).error().message() ==
        "udp receiver: '10.0.0.1' is not a multicast group");
  CHECK_FALSE(tx.send(make_shared_bytes("x")));  // never opened
}
