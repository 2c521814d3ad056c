#include <arpa/inet.h>
#include <doctest/doctest.h>
#include <netinet/in.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <unistd.h>

#include <thread>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "protocol/snapshot_blob.h"
#include "publish/archive.h"
#include "publish/follower.h"
#include "publish/nats_stream.h"
#include "publish/publisher.h"
#include "replica/scene.h"
#include "tests/support/child_process.h"

using namespace imc;

namespace {

// A nats-server -js on loopback with a temporary store; port() is 0 when none started.
class NatsServer {
 public:
  explicit NatsServer(int port = -1) {
    const std::string server = IMC_NATS_SERVER;
    if (server.empty() || server.find("NOTFOUND") != std::string::npos) return;
    char dir[] = "/tmp/imc-publish-test.XXXXXX";
    if (mkdtemp(dir) == nullptr) return;
    dir_ = dir;
    child_ = std::make_unique<test::ChildProcess>(
        server,
        std::vector<std::string>{"-js", "-a", "127.0.0.1", "-p", std::to_string(port), "-sd", dir_},
        test::ChildOptions{.merge_stderr = true, .drop_env = {}});
    const std::string marker = "Listening for client connections on 127.0.0.1:";
    for (int i = 0; i < 100 && port_ == 0; ++i) {
      const std::string line = child_->read_out(true, std::chrono::milliseconds(5000));
      if (line.empty()) break;
      const auto at = line.find(marker);
      if (at != std::string::npos) port_ = std::stoi(line.substr(at + marker.size()));
    }
  }
  ~NatsServer() {
    child_.reset();
    if (!dir_.empty()) std::filesystem::remove_all(dir_);
  }
  [[nodiscard]] int port() const { return port_; }
  [[nodiscard]] std::string url() const { return "nats://127.0.0.1:" + std::to_string(port_); }

 private:
  std::string dir_;
  std::unique_ptr<test::ChildProcess> child_;
  int port_ = 0;
};

// A loopback TCP port free right now.
int free_port() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  int port = 0;
  if (bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0)
    port = ntohs(a.sin_port);
  close(fd);
  return port;
}

// Replicated commands with their check data, applied to `scene` as the master would.
protocol::Command next_color(replica::Scene& scene, std::uint64_t seq) {
  const float v = static_cast<float>(seq % 17) / 16.0f;
  protocol::Command c = protocol::SetColor{0, {v, 1.0f - v, 0.5f, 1.0f}, 0};
  protocol::set_check_data(c, seq, scene.hash());
  REQUIRE(scene.apply(c));
  return c;
}

protocol::Bytes snapshot_of(const replica::Scene& scene) {
  protocol::SnapshotContents s;
  s.seq = scene.last_seq();
  s.state_hash = scene.hash();
  scene.to_bytes_into(s.raw);
  return protocol::encode_snapshot(s);
}

publish::PublisherOptions publisher_for(const NatsServer& server, const std::string& session) {
  publish::PublisherOptions o;
  o.servers = {server.url()};
  o.names = publish::stream_names(session).value();
  return o;
}

publish::FollowOptions follower_for(const NatsServer& server, const std::string& session) {
  publish::FollowOptions o;
  o.servers = {server.url()};
  o.names = publish::stream_names(session).value();
  o.exit_after_s = 20.0;
  return o;
}

}  // namespace

TEST_CASE("stream names and NATS URLs: the documented names, exact errors") {
  const auto names = publish::stream_names("cave-2_a").value();
  CHECK(names.stream == "IMC_cave-2_a");
  CHECK(names.command_subject == "imc.cave-2_a.cmd");
  CHECK(names.keyframe_subject == "imc.cave-2_a.key");
  CHECK(publish::stream_names("a.b").error().message() ==
        "session name 'a.b': expected 1 to 64 of A-Z a-z 0-9 _ -");
  CHECK(!publish::stream_names(std::string(65, 'x')));
  const auto one = publish::parse_nats_url("nats://127.0.0.1:4222/s1").value();
  CHECK(one.servers == std::vector<std::string>{"nats://127.0.0.1:4222"});
  CHECK(one.session == "s1");
  const auto three = publish::parse_nats_url("nats://a:1,nats://b:2,nats://c:3").value();
  CHECK(three.servers.size() == 3);
  CHECK(three.session.empty());
  CHECK(publish::parse_nats_url("127.0.0.1:4222").error().message() ==
        "NATS URL '127.0.0.1:4222': expected nats://HOST:PORT[/SESSION]");
  CHECK(publish::parse_nats_url("nats://a:1,b:2").error().message() ==
        "NATS URL 'nats://a:1,b:2': expected nats://HOST:PORT, got 'b:2'");
  CHECK(publish::parse_nats_url("nats://a:1/bad.name").error().message() ==
        "session name 'bad.name': expected 1 to 64 of A-Z a-z 0-9 _ -");
}

TEST_CASE("no server: the backlog stays within its bound, drops, then wants a keyframe") {
  publish::PublisherOptions o;
  o.servers = {"nats://127.0.0.1:9"};  // the discard port: nobody answers
  o.names = publish::stream_names("down").value();
  o.backlog_limit_bytes = 4096;
  o.publish_timeout_ms = 100;
  o.drain_timeout_ms = 200;
  auto p = publish::Publisher::start(o);
  REQUIRE(p.ok());
  replica::Scene scene;
  for (std::uint64_t seq = 1; seq <= 400; ++seq) p.value()->command(next_color(scene, seq));
  CHECK(p.value()->keyframe_wanted() == false);  // full: no room for a keyframe yet
  const auto stats = p.value()->finish();
  CHECK(stats.commands == 0);
  CHECK(stats.dropped_commands > 0);
  CHECK(stats.max_backlog_bytes <= 4096);
  CHECK(stats.left_unpublished + stats.dropped_commands == 400);
}

TEST_CASE("publisher -> JetStream -> follower: late join from the keyframe, bit-identical") {
  NatsServer server;
  if (server.port() == 0) {
    MESSAGE("nats-server not available: skipped");
    return;
  }
  replica::Scene scene;
  auto p = publish::Publisher::start(publisher_for(server, "t1")).value();
  for (std::uint64_t seq = 1; seq <= 100; ++seq) p->command(next_color(scene, seq));
  const protocol::Bytes key = snapshot_of(scene);
  p->keyframe(key, 100);
  for (std::uint64_t seq = 101; seq <= 200; ++seq) p->command(next_color(scene, seq));
  protocol::Command stop = protocol::ServerShutdown{};
  protocol::set_check_data(stop, 201, scene.hash());
  REQUIRE(scene.apply(stop));
  p->command(stop);
  const auto stats = p->finish();
  CHECK(stats.commands == 201);
  CHECK(stats.keyframes == 1);
  CHECK(stats.dropped_commands == 0);

  auto link = publish::NatsLink::connect({server.url()}, false, "test").value();
  const auto newest = publish::newest_keyframe(*link, publish::stream_names("t1").value()).value();
  REQUIRE(newest.has_value());
  CHECK(newest->seq == 100);
  CHECK(newest->blob == key);
  CHECK(newest->last_stream_seq == 101);  // after the first 100 commands

  const auto r = publish::run_follow(follower_for(server, "t1")).value();
  CHECK(r.seq == 201);
  CHECK(r.hash == scene.content_hash());
  CHECK(r.shut_down);
  CHECK(r.keyframe_starts == 1);
  CHECK(r.counters.applied == 101);
  CHECK(r.counters.rejected == 0);
}

TEST_CASE("a refused keyframe and a diverging command are both resolved from the stream") {
  NatsServer server;
  if (server.port() == 0) {
    MESSAGE("nats-server not available: skipped");
    return;
  }
  replica::Scene scene;
  auto p = publish::Publisher::start(publisher_for(server, "t2")).value();
  for (std::uint64_t seq = 1; seq <= 160; ++seq) {
    protocol::Command c = next_color(scene, seq);
    if (seq == 150) protocol::set_check_data(c, seq, 0x1234);  // a wrong pre-state hash
    p->command(c);
  }
  p->keyframe(snapshot_of(scene), 160);
  for (std::uint64_t seq = 161; seq <= 180; ++seq) p->command(next_color(scene, seq));
  protocol::Command stop = protocol::ServerShutdown{};
  protocol::set_check_data(stop, 181, scene.hash());
  REQUIRE(scene.apply(stop));
  p->command(stop);
  (void)p->finish();

  // The first keyframe read is corrupted: refused, so the follower starts from the first
  // command, is rejected at 150, and resyncs from the keyframe at 160.
  auto o = follower_for(server, "t2");
  o.corrupt_first_keyframe = true;
  const auto r = publish::run_follow(o).value();
  CHECK(r.keyframes_refused == 1);
  CHECK(r.stream_starts == 1);
  CHECK(r.divergences == 1);
  CHECK(r.keyframe_starts == 1);
  CHECK(r.counters.snapshot_failures == 1);
  CHECK(r.counters.rejected == 1);
  CHECK(r.seq == 181);
  CHECK(r.hash == scene.content_hash());
}

TEST_CASE("a keyframe above the payload limit travels in chunks and reads back whole") {
  NatsServer server;
  if (server.port() == 0) {
    MESSAGE("nats-server not available: skipped");
    return;
  }
  auto p = publish::Publisher::start(publisher_for(server, "t3")).value();
  protocol::Bytes blob(static_cast<std::size_t>(2.6 * 1024 * 1024));
  std::uint64_t x = 0x9e3779b97f4a7c15ull;
  for (auto& b : blob) {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    b = static_cast<std::uint8_t>(x);
  }
  p->keyframe(blob, 7);
  const auto stats = p->finish();
  CHECK(stats.chunks == 6);  // 2.6 MiB in 512 KiB chunks
  CHECK(stats.keyframes == 1);
  auto link = publish::NatsLink::connect({server.url()}, false, "test").value();
  const auto newest = publish::newest_keyframe(*link, publish::stream_names("t3").value()).value();
  REQUIRE(newest.has_value());
  CHECK(newest->seq == 7);
  CHECK(newest->last_stream_seq == 6);
  CHECK(newest->blob == blob);
}

TEST_CASE("the server comes up late: the backlog is published, drops end in a keyframe") {
  const int port = free_port();
  REQUIRE(port > 0);
  publish::PublisherOptions o;
  o.servers = {"nats://127.0.0.1:" + std::to_string(port)};
  o.names = publish::stream_names("late").value();
  o.backlog_limit_bytes = 8192;
  auto p = publish::Publisher::start(o).value();
  replica::Scene scene;
  std::uint64_t seq = 0;
  while (seq < 600) p->command(next_color(scene, ++seq));  // beyond the bound: drops
  NatsServer server(port);
  if (server.port() == 0) {
    MESSAGE("nats-server not available: skipped");
    return;
  }
  // Once the held messages are out, the publisher asks for a keyframe (it drops until then).
  bool wanted = false;
  for (int i = 0; i < 400 && !wanted; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    wanted = p->keyframe_wanted();
  }
  REQUIRE(wanted);
  p->keyframe(snapshot_of(scene), seq);
  std::uint64_t keyframes = 1, last_keyframe = seq;
  CHECK_FALSE(p->keyframe_wanted());
  // The master's part: a keyframe whenever the publisher asks (the backlog, 8 KiB, holds
  // about one keyframe, so a slow start can fill it again), the session's commands, and
  // the shutdown once no keyframe is wanted.
  const auto keyframe_if_wanted = [&] {
    if (!p->keyframe_wanted()) return false;
    p->keyframe(snapshot_of(scene), seq);
    ++keyframes;
    last_keyframe = seq;
    return true;
  };
  while (seq < 650) {
    (void)keyframe_if_wanted();
    p->command(next_color(scene, ++seq));
  }
  for (int i = 0; i < 400; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    if (!keyframe_if_wanted() && i > 4) break;
  }
  protocol::Command stop = protocol::ServerShutdown{};
  protocol::set_check_data(stop, ++seq, scene.hash());
  REQUIRE(scene.apply(stop));
  p->command(stop);
  const auto stats = p->finish();
  CHECK(stats.dropped_commands > 0);
  CHECK(stats.commands + stats.dropped_commands == 651);
  CHECK(stats.keyframes == keyframes);
  CHECK(stats.left_unpublished == 0);
  const auto r = publish::run_follow(follower_for(server, "late")).value();
  CHECK(r.keyframe_starts == 1);
  CHECK(r.counters.applied == 651 - last_keyframe);
  CHECK(r.seq == 651);
  CHECK(r.hash == scene.content_hash());
}

TEST_CASE("the archive: the capture's pieces read back as one file, exact errors") {
  NatsServer server;
  if (server.port() == 0) {
    MESSAGE("nats-server not available: skipped");
    return;
  }
  auto p = publish::Publisher::start(publisher_for(server, "t4")).value();
  protocol::Bytes whole;
  for (int piece = 0; piece < 5; ++piece) {
    protocol::Bytes b(piece == 2 ? 700000 : 1000 + piece, static_cast<std::uint8_t>(piece));
    whole.insert(whole.end(), b.begin(), b.end());
    p->capture_bytes(std::move(b));
  }
  p->command(protocol::ServerShutdown{1, 0});  // commands beside it are not part of it
  const auto stats = p->finish();
  CHECK(stats.capture_pieces == 6);  // the 700000-byte piece in two
  const auto fetched = publish::fetch_capture(server.url() + "/t4");
  REQUIRE(fetched.ok());
  CHECK(fetched.value() == whole);
  const auto none = publish::fetch_capture(server.url() + "/none");
  REQUIRE(!none.ok());
  CHECK(none.error().message() ==
        server.url() + "/none: no session 'none': Not Found (JetStream error 10059)");
  CHECK(publish::fetch_capture(server.url()).error().message() ==
        server.url() + ": name the session: nats://HOST:PORT/SESSION");
}
