// master/net over real loopback sockets, in one process and one io_context: the
// Broadcaster's handshake refusal, server-only disconnect, the bounded queue that drops
// a replica that never reads (the others keep receiving everything), snapshots on
// request, STATUS / DIVERGENCE_REPORT in the client table; the TrackingClient's tick
// timestamps and its handling of malformed replies. Bounded by run_until deadlines.
#include <doctest/doctest.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/write.hpp>

#include <string>
#include <vector>

#include "master/net/broadcaster.h"
#include "master/net/tracking_client.h"
#include "protocol/frame.h"
#include "protocol/net/clock.h"
#include "protocol/net/tcp_client.h"
#include "protocol/net/tcp_server.h"
#include "protocol/net/tracking_server.h"
#include "tests/support/net_test_util.h"

using namespace imc;
using namespace std::chrono_literals;
using imc::protocol::net::test::run_until;

namespace {

// A replica stand-in: a TcpClient that decodes what the master sends.
struct Peer {
  Peer(boost::asio::io_context& io, std::uint16_t version = protocol::kProtocolVersion)
      : policy{protocol::kApplicationId, version, "test"},
        client(io, {},
               {[this] { send(protocol::make_hello(policy)); },
                [this](std::span<const std::uint8_t> b) {
                  decoder.feed(b);
                  while (auto f = decoder.next()) {
                    if (!f->ok()) return;
                    auto c = protocol::decode_command(f->value(), protocol::Limits{},
                                                      protocol::Peer::server);
                    if (c) received.push_back(std::move(c.value()));
                  }
                },
                [this](const std::string& why, std::int64_t) {
                  ++disconnects;
                  last_reason = why;
                }}) {}
  void send(const protocol::Command& c) {
    client.send(protocol::net::make_shared_bytes(protocol::encode_frame(c)));
  }
  template <class T>
  std::size_t count() const {
    std::size_t n = 0;
    for (const auto& c : received) n += std::holds_alternative<T>(c) ? 1 : 0;
    return n;
  }
  protocol::HandshakePolicy policy;
  protocol::FrameDecoder decoder;
  std::vector<protocol::Command> received;
  int disconnects = 0;
  std::string last_reason;
  protocol::net::TcpClient client;
};

struct Master {
  explicit Master(boost::asio::io_context& io, master::net::BroadcasterOptions o = {})
      : broadcaster(io, o,
                    {[] {
                       return protocol::Bytes{1, 2, 3};
                     },
                     [](std::uint64_t seq) { return std::optional<std::uint64_t>(seq * 10); },
                     [this](const std::string& line) { log.push_back(line); },
                     {}}) {
    REQUIRE(broadcaster.listen("127.0.0.1", 0).ok());
  }
  bool logged(const std::string& part) const {
    for (const auto& l : log)
      if (l.find(part) != std::string::npos) return true;
    return false;
  }
  std::vector<std::string> log;
  master::net::Broadcaster broadcaster;
};

// Text that does not deflate (frames of at least 512 bytes are compressed).
protocol::Command message(std::uint64_t seq, std::size_t bytes) {
  protocol::InfoMessage m;
  m.seq = seq;
  std::uint64_t x = seq * 0x9E3779B97F4A7C15ull + 1;
  for (std::size_t i = 0; i < bytes; ++i) {
    x = x * 6364136223846793005ull + 1442695040888963407ull;
    m.text.push_back(static_cast<char>('!' + (x >> 58)));
  }
  return m;
}

}  // namespace

TEST_CASE("broadcaster: another protocol version is refused with the reason, and counted") {
  boost::asio::io_context io;
  Master m(io);
  Peer old(io, protocol::kProtocolVersion + 1);
  REQUIRE(old.client.start("127.0.0.1", m.broadcaster.port()).ok());
  REQUIRE(run_until(io, [&] { return old.count<protocol::Reject>() == 1 && old.disconnects > 0; }));
  const auto& reject = std::get<protocol::Reject>(old.received.front());
  CHECK(reject.protocol_version == protocol::kProtocolVersion);
  CHECK(reject.reason.find("protocol version") != std::string::npos);
  CHECK(reject.reason.find("got " + std::to_string(protocol::kProtocolVersion + 1)) !=
        std::string::npos);
  CHECK(m.broadcaster.stats().rejected_handshakes == 1);
  CHECK(m.logged("handshake refused: " + reject.reason));
  CHECK(m.broadcaster.admitted_count() == 0);
  old.client.stop();
}

TEST_CASE(
    "broadcaster: a client sending a server-only command is disconnected; the others are served") {
  boost::asio::io_context io;
  Master m(io);
  Peer good(io), bad(io);
  REQUIRE(good.client.start("127.0.0.1", m.broadcaster.port()).ok());
  REQUIRE(bad.client.start("127.0.0.1", m.broadcaster.port()).ok());
  REQUIRE(run_until(io, [&] { return m.broadcaster.admitted_count() == 2; }));
  bad.send(protocol::ServerShutdown{});
  REQUIRE(run_until(io, [&] { return m.broadcaster.admitted_count() == 1; }));
  CHECK(m.logged("sent a server-only command"));
  CHECK(m.broadcaster.stats().protocol_violations == 1);
  bad.client.stop();
  m.broadcaster.send(message(1, 10));
  REQUIRE(run_until(io, [&] { return good.count<protocol::InfoMessage>() == 1; }));
  CHECK(good.disconnects == 0);
  good.client.stop();
}

TEST_CASE(
    "broadcaster: a replica that never reads is dropped past its queue bound; the other gets "
    "everything") {
  boost::asio::io_context io;
  master::net::BroadcasterOptions o;
  o.server.write_queue_limit_bytes = 64u << 10;
  o.server.send_buffer_bytes = 4096;
  Master m(io, o);
  Peer good(io);
  REQUIRE(good.client.start("127.0.0.1", m.broadcaster.port()).ok());
  // The stuck one: says HELLO and never reads again.
  boost::asio::ip::tcp::socket stuck(io);
  stuck.open(boost::asio::ip::tcp::v4());
  stuck.set_option(boost::asio::socket_base::receive_buffer_size(2048));
  stuck.connect({boost::asio::ip::make_address("127.0.0.1"), m.broadcaster.port()});
  const auto hello = protocol::encode_frame(protocol::make_hello({}));
  boost::asio::write(stuck, boost::asio::buffer(hello));
  REQUIRE(run_until(io, [&] { return m.broadcaster.admitted_count() == 2; }));
  constexpr int kMessages = 400;  // 400 x 3 KiB: far beyond the bound and the kernel buffers
  for (int i = 1; i <= kMessages; ++i) {
    m.broadcaster.send(message(static_cast<std::uint64_t>(i), 3000));
    io.poll();
  }
  REQUIRE(run_until(
      io, [&] { return good.count<protocol::InfoMessage>() == kMessages; }, 10000ms));
  CHECK(m.broadcaster.admitted_count() == 1);
  CHECK(m.broadcaster.stats().dropped_stuck >= 1);
  CHECK(m.logged("write queue limit"));
  CHECK(good.disconnects == 0);
  good.client.stop();
}

TEST_CASE("broadcaster: snapshot on request; STATUS and DIVERGENCE_REPORT set the client's state") {
  boost::asio::io_context io;
  Master m(io);
  Peer r(io);
  REQUIRE(r.client.start("127.0.0.1", m.broadcaster.port()).ok());
  REQUIRE(run_until(io, [&] { return r.count<protocol::Welcome>() == 1; }));
  r.send(protocol::SnapshotRequest{0});
  REQUIRE(run_until(io, [&] { return r.count<protocol::Snapshot>() == 1; }));
  CHECK(std::get<protocol::Snapshot>(r.received.back()).blob == protocol::Bytes{1, 2, 3});
  auto state = [&] { return m.broadcaster.clients().entries().front().state; };
  r.send(protocol::ReplicaStatus{4, 40});  // hash_at(4) == 40: in step
  REQUIRE(
      run_until(io, [&] { return m.broadcaster.clients().entries().front().applied_seq == 4; }));
  CHECK(state() == master::net::ClientState::online);
  r.send(protocol::ReplicaStatus{5, 51});
  REQUIRE(run_until(io, [&] { return state() == master::net::ClientState::diverged; }));
  CHECK(m.logged("diverged: STATUS at seq 5"));
  r.send(protocol::ReplicaStatus{6, 60});
  REQUIRE(run_until(io, [&] { return state() == master::net::ClientState::online; }));
  protocol::DivergenceReport report{
      7, {protocol::Category::modeller, 2}, {{"pre_state_hash", "0x1", "0x2"}}};
  r.send(report);
  REQUIRE(run_until(io, [&] { return m.broadcaster.stats().divergence_reports == 1; }));
  CHECK(state() == master::net::ClientState::diverged);
  CHECK(m.logged("divergence at seq 7 ACTION: pre_state_hash expected 0x1 found 0x2;"));
  r.client.stop();
  REQUIRE(run_until(io, [&] { return state() == master::net::ClientState::offline; }));
}

TEST_CASE(
    "tracking client: replies carry their request's tick time; malformed ones are dropped and "
    "counted") {
  boost::asio::io_context io;
  protocol::net::SteadyClock clock;
  int n = 0;
  protocol::net::TrackingServer server(io, clock, [&n](double) {
    protocol::SimSample s;
    s.frame.glasses = protocol::TrackedPose{{0.0, 1.7, static_cast<double>(n++)}, {1, 0, 0, 0}};
    return s;
  });
  REQUIRE(server.start("127.0.0.1", 0).ok());
  std::vector<std::uint64_t> ticks;
  master::net::TrackingClient client(
      io, clock, {.rate_hz = 100.0},
      {[&](std::uint64_t t, const std::string& line, const protocol::TrackingFrame& f) {
         CHECK(line.back() == '\n');
         CHECK(f.glasses.has_value());
         ticks.push_back(t);
       },
       {},
       {}});
  REQUIRE(client.start("127.0.0.1", server.port()).ok());
  REQUIRE(run_until(io, [&] { return ticks.size() >= 10; }));
  client.stop();
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    CHECK(ticks[i] % 10000 == 0);  // 100 Hz: a multiple of the period
    if (i > 0) CHECK(ticks[i] > ticks[i - 1]);
  }

  // A server that answers garbage: nothing reaches on_reply, every line is counted.
  std::optional<protocol::net::SessionId> session;
  protocol::net::TcpServer garbage(
      io, {},
      {[&](protocol::net::SessionId id, const std::string&) { session = id; },
       [&](protocol::net::SessionId id, std::span<const std::uint8_t>) {
         garbage.send(id, protocol::net::make_shared_bytes("12 not a reply\n"));
       },
       {}});
  REQUIRE(garbage.listen("127.0.0.1", 0).ok());
  int replies = 0;
  master::net::TrackingClient bad(
      io, clock, {.rate_hz = 100.0},
      {[&](std::uint64_t, const std::string&, const protocol::TrackingFrame&) { ++replies; },
       {},
       {}});
  REQUIRE(bad.start("127.0.0.1", garbage.port()).ok());
  REQUIRE(run_until(io, [&] { return bad.stats().malformed >= 3; }));
  bad.stop();
  CHECK(replies == 0);
}
