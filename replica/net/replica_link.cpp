#include "replica/net/replica_link.h"

#include <spdlog/spdlog.h>
#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <optional>
#include <thread>

#include "protocol/bytes.h"
#include "protocol/frame.h"
#include "protocol/net/address.h"
#include "protocol/net/large_buffers.h"
#include "protocol/net/shared_bytes.h"
#include "protocol/net/tcp_client.h"
#include "protocol/net/udp.h"
#include "protocol/sync_buffer.h"

namespace imc::replica::net {

namespace asio = boost::asio;

namespace {

// Clocks here time the network side only (STATUS period, reconnect backoff, the key
// handshake's timeout, the frame pacing); nothing of them reaches the Scene's apply,
// which sees only the commands in their order (docs/architecture.md §4).
constexpr auto kStatusPeriod = std::chrono::milliseconds(100);

std::chrono::steady_clock::duration seconds(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(s));
}

class ReplicaLink {
 public:
  ReplicaLink(const ReplicaLinkOptions& o, ReplicaLinkResult& result)
      : o_(o),
        result_(result),
        signals_(io_, SIGINT, SIGTERM),
        status_timer_(io_),
        exit_timer_(io_),
        stall_timer_(io_),
        key_timer_(io_),
        frame_timer_(io_),
        sync_(io_, [this](std::span<const std::uint8_t> d, const std::string&) { on_sync(d); }),
        client_(
            io_, client_options(o),
            protocol::net::ClientHandlers{
                [this] { on_connect(); }, [this](std::span<const std::uint8_t> b) { on_data(b); },
                [this](const std::string& why, std::int64_t retry_ms) {
                  welcomed_ = false;
                  if (key_ && answered_ && !stopping_) {
                    refuse(
                        "the master closed the link after our session key answer (another "
                        "key?): " +
                        why);
                    return;
                  }
                  if (retry_ms >= 0)
                    spdlog::info("imc-replica: master link: {}; retry in {} ms", why, retry_ms);
                }}) {}

  base::Status run() {
    protocol::net::keep_large_buffers();  // restores reuse their multi-MB buffers (see
                                          // large_buffers.h)
    if (!o_.sync_host.empty()) {
      // A multicast group (the thesis' sync buffer, §3.6.2.2) is bound and joined.
      std::optional<std::string> group;
      if (auto ip = protocol::net::parse_address(o_.sync_host); ip && ip->is_multicast())
        group = o_.sync_host;
      if (auto opened = sync_.open(o_.sync_host, o_.sync_port, group, o_.sync_interface); !opened)
        spdlog::warn("sync buffer: {}", opened.error().message());
      else if (group)
        spdlog::info("imc-replica: sync buffer: joined multicast group {}:{}", o_.sync_host,
                     o_.sync_port);
    }
    if (auto started = client_.start(o_.master_host, o_.master_port); !started)
      return started.error();
    signals_.async_wait([this](const boost::system::error_code& ec, int sig) {
      if (!ec) stop(sig == SIGINT ? "SIGINT" : "SIGTERM");
    });
    if (o_.exit_after_s > 0.0) {
      exit_timer_.expires_after(seconds(o_.exit_after_s));
      exit_timer_.async_wait([this](const boost::system::error_code& ec) {
        if (!ec) stop("--exit-after");
      });
    }
    if (o_.stall_at_s >= 0.0 && o_.stall_for_s > 0.0) {
      stall_timer_.expires_after(seconds(o_.stall_at_s));
      stall_timer_.async_wait([this](const boost::system::error_code& ec) {
        if (ec) return;
        spdlog::warn("imc-replica: test stall: not reading for {} s", o_.stall_for_s);
        std::this_thread::sleep_for(
            seconds(o_.stall_for_s));  // the loop (and the socket) stand still
      });
    }
    status_tick();
    if (o_.on_frame) frame_tick();
    io_.run();
    if (o_.on_frame)
      (void)o_.on_frame(core_.scene(), filter_.has_pose() ? &filter_.newest() : nullptr, true);
    result_.seq = core_.scene().last_seq();
    result_.hash = core_.scene().content_hash();  // the `final` line (no undo history)
    result_.counters = core_.counters();
    result_.connections = client_.connections();
    return base::Ok{};
  }

 private:
  static protocol::net::ClientOptions client_options(const ReplicaLinkOptions& o) {
    protocol::net::ClientOptions c;
    c.receive_buffer_bytes = o.receive_buffer_bytes;
    c.backoff.initial = std::chrono::milliseconds(50);
    c.backoff.max = std::chrono::milliseconds(1000);
    return c;
  }

  void send(const protocol::Command& c) {
    if (client_.is_connected())
      client_.send(protocol::net::make_shared_bytes(protocol::encode_frame(c)));
  }

  void on_connect() {
    decoder_.reset(0);
    welcomed_ = false;
    first_bytes_ = true;
    if (o_.session_key) {
      key_.emplace(*o_.session_key, protocol::net::random_key_nonce());
      key_timer_.expires_after(std::chrono::milliseconds(o_.key_timeout_ms));
      key_timer_.async_wait([this](const boost::system::error_code& ec) {
        if (!ec && key_ && !stopping_)
          refuse("the master sent no key challenge within " + std::to_string(o_.key_timeout_ms) +
                 " ms (is [network] key_file set on the master?)");
      });
      return;  // HELLO once the master proved the key
    }
    send(protocol::make_hello(o_.policy));
  }

  // The session key exchange; true once it is done and `bytes` (what followed it) are
  // the session's frames.
  bool key_exchange(std::span<const std::uint8_t>& bytes, std::vector<std::uint8_t>& rest) {
    using State = protocol::net::KeyClient::State;
    const State now = key_->feed(bytes);
    if (now == State::refused) {
      refuse("session key: " + key_->why());
      return false;
    }
    if (!answered_ && (now == State::answered || now == State::verified)) {
      client_.send(protocol::net::make_shared_bytes(key_->answer()));
      answered_ = true;
    }
    if (now != State::verified) return false;
    key_timer_.cancel();
    rest = key_->rest();
    key_.reset();
    answered_ = false;
    spdlog::info("imc-replica {}:{}: session key verified", o_.screen, o_.eye);
    send(protocol::make_hello(o_.policy));
    bytes = rest;
    return true;
  }

  void on_welcome(const protocol::Welcome& w) {
    if (auto bad = protocol::check_welcome(w, o_.policy); !bad) {
      refuse("WELCOME refused: " + bad.error().message());
      return;
    }
    welcomed_ = true;
    spdlog::info("imc-replica {}:{}: admitted as client {} (master build {})", o_.screen, o_.eye,
                 w.client_id, w.build_id);
    // Whatever the old connection left in the outbox is moot: the snapshot decides.
    (void)core_.take_outbox();
    if (core_.phase() != ReplicaPhase::shut_down) core_.request_snapshot();
    flush_outbox();
    if (o_.send_server_only && !sent_server_only_) {
      sent_server_only_ = true;
      spdlog::warn("imc-replica: test: sending a server-only command (SERVER_SHUTDOWN)");
      send(protocol::ServerShutdown{});
    }
  }

  void refuse(const std::string& why) {
    result_.refused = true;
    result_.refusal = why;
    spdlog::error("imc-replica {}:{}: {}", o_.screen, o_.eye, why);
    stop("refused");
  }

  void on_data(std::span<const std::uint8_t> bytes) {
    if (stopping_) return;
    if (first_bytes_ && !o_.session_key && protocol::net::looks_like_key_challenge(bytes)) {
      refuse("the master requires a session key: set [network] key_file (docs/network_lab.md)");
      return;
    }
    first_bytes_ = false;
    std::vector<std::uint8_t> after_key;
    if (key_ && !key_exchange(bytes, after_key)) return;
    decoder_.feed(bytes);
    while (auto next = decoder_.next()) {
      if (!next->ok()) {
        spdlog::error("imc-replica: broken stream from the master: {}; reconnecting",
                      next->error().message());
        client_.stop();
        if (auto started = client_.start(o_.master_host, o_.master_port); !started)
          stop(started.error().message());
        return;
      }
      auto command =
          protocol::decode_command(next->value(), protocol::Limits{}, protocol::Peer::server);
      if (!command) {
        spdlog::error("imc-replica: undecodable command: {}", command.error().message());
        continue;
      }
      if (const auto* w = std::get_if<protocol::Welcome>(&command.value())) {
        on_welcome(*w);
      } else if (const auto* r = std::get_if<protocol::Reject>(&command.value())) {
        refuse("refused by the master (it speaks protocol version " +
               std::to_string(r->protocol_version) + "): " + r->reason);
      } else {
        core_.receive(std::move(command.value()));
      }
      if (stopping_) return;
    }
    apply();
  }

  // One frame's worth: everything that arrived, one command at a time.
  void apply() {
    while (core_.step()) {
      if (o_.on_applied) o_.on_applied(core_.scene());
      if (o_.corrupt_at && !result_.corrupted && core_.phase() == ReplicaPhase::running &&
          core_.scene().last_seq() == o_.corrupt_at->seq) {
        const auto done =
            corrupt(core_.mutable_scene_for_corruption(), o_.corrupt_at->kind, o_.corrupt_at->seq);
        result_.corrupted = done.ok();
        if (done) {
          spdlog::warn("imc-replica: test: corrupted {} after seq {}",
                       corruption_name(o_.corrupt_at->kind), o_.corrupt_at->seq);
        } else {
          spdlog::warn("imc-replica: test: cannot corrupt {}: {}",
                       corruption_name(o_.corrupt_at->kind), done.error().message());
        }
      }
    }
    for (const auto& line : core_.take_log())
      spdlog::warn("imc-replica {}:{}: {}", o_.screen, o_.eye, line);
    flush_outbox();
    if (core_.phase() == ReplicaPhase::shut_down) {
      send(core_.status());
      stop("SERVER_SHUTDOWN");
    }
  }

  void flush_outbox() {
    for (const auto& c : core_.take_outbox()) {
      if (welcomed_) send(c);
    }
  }

  void status_tick() {
    if (stopping_) return;
    if (welcomed_) send(core_.status());
    status_timer_.expires_after(kStatusPeriod);
    status_timer_.async_wait([this](const boost::system::error_code& ec) {
      if (!ec) status_tick();
    });
  }

  void frame_tick() {
    if (stopping_) return;
    const auto t0 = std::chrono::steady_clock::now();
    if (!o_.on_frame(core_.scene(), filter_.has_pose() ? &filter_.newest() : nullptr, false)) {
      stop("window closed");
      return;
    }
    // A slow frame (software GL) must not starve the socket: pause at least as long.
    const auto took = std::chrono::steady_clock::now() - t0;
    frame_timer_.expires_after(std::max<std::chrono::steady_clock::duration>(
        std::chrono::milliseconds(std::max(1, o_.frame_interval_ms)), took));
    frame_timer_.async_wait([this](const boost::system::error_code& ec) {
      if (!ec) frame_tick();
    });
  }

  void on_sync(std::span<const std::uint8_t> datagram) {
    if (filter_.accept(datagram) == protocol::SyncVerdict::accepted) {
      ++result_.sync_accepted;
    } else {
      ++result_.sync_rejected;
    }
  }

  void stop(const std::string& why) {
    if (stopping_) return;
    stopping_ = true;
    result_.stop_reason = why;
    signals_.cancel();
    status_timer_.cancel();
    exit_timer_.cancel();
    stall_timer_.cancel();
    key_timer_.cancel();
    frame_timer_.cancel();
    sync_.close();
    // Let the last STATUS go out before the connection closes (bounded: 50 ms).
    linger_ = 5;
    finish();
  }

  void finish() {
    if (linger_-- > 0 && client_.is_connected() && !result_.refused) {
      status_timer_.expires_after(std::chrono::milliseconds(10));
      status_timer_.async_wait([this](const boost::system::error_code&) { finish(); });
      return;
    }
    client_.stop();
    io_.stop();
  }

  const ReplicaLinkOptions& o_;
  ReplicaLinkResult& result_;
  asio::io_context io_;
  ReplicaCore core_;
  protocol::FrameDecoder decoder_;
  protocol::SyncFilter filter_;
  asio::signal_set signals_;
  asio::steady_timer status_timer_;
  asio::steady_timer exit_timer_;
  asio::steady_timer stall_timer_;
  asio::steady_timer key_timer_;
  std::optional<protocol::net::KeyClient> key_;  // the session key exchange in progress
  bool first_bytes_ = true;                      // no byte from the master yet (this link)
  bool answered_ = false;                        // the key answer went out
  asio::steady_timer frame_timer_;
  protocol::net::UdpReceiver sync_;
  bool welcomed_ = false;
  bool stopping_ = false;
  bool sent_server_only_ = false;
  int linger_ = 0;
  protocol::net::TcpClient client_;  // last: its callbacks use the members above
};

}  // namespace

std::string final_line(const ReplicaLinkResult& r) {
  return "final seq=" + std::to_string(r.seq) + " hash=" + protocol::hex64(r.hash);
}

std::string json_report(const ReplicaLinkResult& r, const std::string& screen,
                        const std::string& eye) {
  const auto& c = r.counters;
  const auto n = [](std::uint64_t v) { return std::to_string(v); };
  std::string out;
  out.append("{\"seq\":").append(n(r.seq));
  out.append(",\"hash\":\"").append(protocol::hex64(r.hash)).append("\"");
  out.append(",\"screen\":\"").append(screen).append("\"");
  out.append(",\"eye\":\"").append(eye).append("\"");
  out.append(",\"applied\":").append(n(c.applied));
  out.append(",\"rejected\":").append(n(c.rejected));
  out.append(",\"resyncs\":").append(n(c.resyncs));
  out.append(",\"snapshot_failures\":").append(n(c.snapshot_failures));
  out.append(",\"discarded\":").append(n(c.discarded));
  out.append(",\"stream_errors\":").append(n(c.stream_errors));
  out.append(",\"connections\":").append(n(r.connections));
  out.append(",\"corrupted\":").append(r.corrupted ? "true" : "false");
  out.append(",\"sync_accepted\":").append(n(r.sync_accepted));
  out.append(",\"sync_rejected\":").append(n(r.sync_rejected));
  out.append(",\"stop_reason\":\"").append(r.stop_reason).append("\"}");
  return out;
}

base::Result<ReplicaLinkResult> run_replica_link(const ReplicaLinkOptions& options) {
  ReplicaLinkResult result;
  ReplicaLink link(options, result);
  if (auto ran = link.run(); !ran) return std::move(ran).error();
  return result;
}

}  // namespace imc::replica::net
