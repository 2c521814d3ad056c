#include "master/net/broadcaster.h"

#include <spdlog/spdlog.h>

#include <variant>

#include "protocol/bytes.h"
#include "protocol/net/large_buffers.h"
#include "protocol/net/shared_bytes.h"

namespace imc::master::net {

namespace {
constexpr auto kWatchPeriod = std::chrono::milliseconds(100);
constexpr auto kLingerPoll = std::chrono::milliseconds(10);
constexpr int kLingerPolls = 100;  // at most 1 s to flush a REJECT before closing
}  // namespace

Broadcaster::Broadcaster(boost::asio::io_context& io, BroadcasterOptions options,
                         BroadcasterHooks hooks)
    : options_(std::move(options)),
      hooks_(std::move(hooks)),
      watch_timer_(io),
      linger_timer_(io),
      server_(
          io, options_.server,
          protocol::net::ServerHandlers{
              [this](protocol::net::SessionId id, const std::string& peer) { on_accept(id, peer); },
              [this](protocol::net::SessionId id, std::span<const std::uint8_t> b) {
                on_data(id, b);
              },
              [this](protocol::net::SessionId id, const std::string& why) {
                on_disconnect(id, why);
              }}) {
  protocol::net::keep_large_buffers();  // snapshots: reuse multi-MB buffers instead of faulting in
                                        // fresh pages
}

base::Status Broadcaster::listen(const std::string& host, std::uint16_t port) {
  if (auto listening = server_.listen(host, port); !listening) return listening;
  watch();
  return base::Ok{};
}

void Broadcaster::log(const std::string& line, bool warn) {
  if (warn) {
    spdlog::warn("{}", line);
  } else {
    spdlog::info("{}", line);
  }
  if (hooks_.on_log) hooks_.on_log(line);
}

void Broadcaster::on_accept(protocol::net::SessionId id, const std::string& peer) {
  auto [it, added] = sessions_.emplace(
      id,
      Session{
          protocol::FrameDecoder(options_.limits), false, false, std::nullopt, std::nullopt, {}});
  table_.add(static_cast<std::uint32_t>(id), peer);
  if (options_.key) {
    it->second.key.emplace(*options_.key, protocol::net::random_key_nonce());
    it->second.accepted_at = std::chrono::steady_clock::now();
    server_.send(id, protocol::net::make_shared_bytes(it->second.key->challenge()));
    log("client " + std::to_string(id) + " " + peer +
        ": connected, awaiting its session key proof");
    return;
  }
  log("client " + std::to_string(id) + " " + peer + ": connected, awaiting HELLO");
}

void Broadcaster::on_disconnect(protocol::net::SessionId id, const std::string& reason) {
  sessions_.erase(id);
  if (ClientEntry* e = table_.find(static_cast<std::uint32_t>(id))) {
    e->state = ClientState::offline;
    e->last_reason = reason;
  }
  log("client " + std::to_string(id) + ": offline: " + reason);
}

void Broadcaster::on_data(protocol::net::SessionId id, std::span<const std::uint8_t> bytes) {
  auto it = sessions_.find(id);
  if (it == sessions_.end() || it->second.closing) return;
  Session& s = it->second;
  stats_.rx_bytes += bytes.size();
  std::vector<std::uint8_t> after_key;
  if (s.key) {
    switch (s.key->feed(bytes)) {
      case protocol::net::KeyServer::State::waiting:
        return;
      case protocol::net::KeyServer::State::refused:
        refuse_key(id, "its session key proof does not verify (no key or another key)");
        return;
      case protocol::net::KeyServer::State::verified:
        break;
    }
    server_.send(id, protocol::net::make_shared_bytes(s.key->proof()));
    after_key = s.key->rest();
    s.key.reset();
    log("client " + std::to_string(id) + ": session key verified, awaiting HELLO");
    bytes = after_key;
  }
  s.decoder.feed(bytes);
  while (auto next = s.decoder.next()) {
    if (!next->ok()) {
      ++stats_.protocol_violations;
      close_after_flush(id, "broken stream: " + next->error().message());
      return;
    }
    auto command = protocol::decode_command(next->value(), options_.limits, protocol::Peer::client);
    if (!command) {
      ++stats_.protocol_violations;
      const bool server_only = command.error().kind() == base::ErrorKind::server_only;
      close_after_flush(id,
                        (server_only ? "sent a server-only command: " : "undecodable command: ") +
                            command.error().message());
      return;
    }
    handle(id, s, command.value());
    if (!sessions_.count(id) || s.closing) return;
  }
}

void Broadcaster::handle(protocol::net::SessionId id, Session& s, protocol::Command& command) {
  ClientEntry* entry = table_.find(static_cast<std::uint32_t>(id));
  const std::string who = "client " + std::to_string(id);
  if (!s.admitted) {
    const auto* hello = std::get_if<protocol::Hello>(&command);
    if (!hello) {
      ++stats_.protocol_violations;
      close_after_flush(
          id, "expected HELLO first, got " + std::string(protocol::command_name(command)));
      return;
    }
    auto answer = protocol::answer_hello(*hello, options_.policy, static_cast<std::uint32_t>(id));
    if (auto* reject = std::get_if<protocol::Reject>(&answer)) {
      ++stats_.rejected_handshakes;
      send_to(id, *reject);
      close_after_flush(id, "handshake refused: " + reject->reason);
      return;
    }
    s.admitted = true;
    ++stats_.admitted;
    if (entry) {
      entry->build_id = hello->build_id;
      entry->state = ClientState::online;
    }
    send_to(id, std::get<protocol::Welcome>(answer));
    log(who + ": admitted (build " + hello->build_id + ")");
    return;
  }
  if (std::holds_alternative<protocol::SnapshotRequest>(command)) {
    const auto& req = std::get<protocol::SnapshotRequest>(command);
    if (!hooks_.snapshot) return;
    const protocol::Command snapshot = protocol::Snapshot{hooks_.snapshot()};
    const auto bytes =
        protocol::net::make_shared_bytes(protocol::encode_frame(snapshot, options_.frames));
    if (bytes->size() > options_.server.write_queue_limit_bytes) {
      log(who + ": snapshot of " + std::to_string(bytes->size()) +
              " bytes exceeds the per-replica queue limit of " +
              std::to_string(options_.server.write_queue_limit_bytes) +
              " bytes; raise replica_queue_limit_bytes",
          true);
    }
    if (hooks_.last_seq && req.last_applied_seq > hooks_.last_seq()) {
      const std::uint64_t master_seq = hooks_.last_seq();
      log(who + ": replica at seq " + std::to_string(req.last_applied_seq) +
              " is ahead of the master (seq " + std::to_string(master_seq) +
              "): its snapshot takes it back " + std::to_string(req.last_applied_seq - master_seq) +
              " command(s) the master's log lost",
          true);
    }
    if (!server_.send(id, bytes)) return;  // over the bound: the server dropped the client
    ++stats_.snapshots_sent;
    if (entry) ++entry->snapshots_sent;
    log(who + ": snapshot sent (replica at seq " + std::to_string(req.last_applied_seq) + ", " +
        std::to_string(bytes->size()) + " bytes)");
    return;
  }
  if (const auto* status = std::get_if<protocol::ReplicaStatus>(&command)) {
    if (!entry) return;
    entry->applied_seq = status->applied_seq;
    entry->state_hash = status->state_hash;
    const auto expected = hooks_.hash_at ? hooks_.hash_at(status->applied_seq) : std::nullopt;
    if (expected && *expected != status->state_hash) {
      if (entry->state != ClientState::diverged) {
        log(who + ": diverged: STATUS at seq " + std::to_string(status->applied_seq) + " hash " +
                protocol::hex64(status->state_hash) + ", master has " + protocol::hex64(*expected),
            true);
      }
      entry->state = ClientState::diverged;
    } else if (expected) {
      entry->state = ClientState::online;
    }
    return;
  }
  if (const auto* report = std::get_if<protocol::DivergenceReport>(&command)) {
    ++stats_.divergence_reports;
    std::string line = who + ": divergence at seq " + std::to_string(report->seq) + " " +
                       std::string(protocol::command_name(report->command)) + ":";
    for (const auto& d : report->differences)
      line += " " + d.field + " expected " + d.expected + " found " + d.found + ";";
    log(line, true);
    if (entry) {
      entry->state = ClientState::diverged;
      ++entry->divergence_reports;
      entry->last_reason = "divergence at seq " + std::to_string(report->seq);
    }
    return;
  }
  // HELLO again, or anything else a client may send but has no meaning here.
  log(who + ": ignored " + std::string(protocol::command_name(command)));
}

void Broadcaster::send_to(protocol::net::SessionId id, const protocol::Command& command) {
  const auto bytes =
      protocol::net::make_shared_bytes(protocol::encode_frame(command, options_.frames));
  stats_.tx_bytes += bytes->size();
  server_.send(id, bytes);
}

void Broadcaster::send(const protocol::Command& command) {
  const auto bytes =
      protocol::net::make_shared_bytes(protocol::encode_frame(command, options_.frames));
  std::vector<protocol::net::SessionId> ids;
  for (const auto& [id, s] : sessions_)
    if (s.admitted && !s.closing) ids.push_back(id);
  for (protocol::net::SessionId id : ids) {
    if (!server_.send(id, bytes))
      ++stats_.dropped_stuck;  // the server disconnected it
    else
      stats_.tx_bytes += bytes->size();
  }
  if (protocol::is_replicated(command)) ++stats_.commands_sent;
}

std::size_t Broadcaster::queued_bytes() const {
  std::size_t n = 0;
  for (const auto& [id, s] : sessions_)
    if (s.admitted) n += server_.queued_bytes(id);
  return n;
}

std::size_t Broadcaster::admitted_count() const {
  std::size_t n = 0;
  for (const auto& [id, s] : sessions_) n += s.admitted && !s.closing ? 1 : 0;
  return n;
}

void Broadcaster::refuse_key(protocol::net::SessionId id, const std::string& why) {
  ++stats_.refused_keys;
  close_after_flush(id, "refused: " + why);
}

void Broadcaster::close_after_flush(protocol::net::SessionId id, const std::string& reason) {
  auto it = sessions_.find(id);
  if (it == sessions_.end()) return;
  it->second.closing = true;
  log("client " + std::to_string(id) + ": disconnecting: " + reason, true);
  if (ClientEntry* e = table_.find(static_cast<std::uint32_t>(id))) e->last_reason = reason;
  lingering_[id] = Linger{reason, 0};
  if (lingering_.size() == 1) linger();
}

void Broadcaster::linger() {
  // Closes each session once its last bytes (a REJECT, say) went to the OS, or after
  // kLingerPolls polls; the peer then reads the reason before the connection ends.
  std::vector<protocol::net::SessionId> done;
  for (auto& [id, l] : lingering_) {
    if (!sessions_.count(id)) {
      done.push_back(id);
    } else if (server_.queued_bytes(id) == 0 || ++l.polls >= kLingerPolls) {
      done.push_back(id);
      server_.disconnect(id, l.reason);
    }
  }
  for (auto id : done) lingering_.erase(id);
  if (lingering_.empty()) return;
  linger_timer_.expires_after(kLingerPoll);
  linger_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec) linger();
  });
}

void Broadcaster::watch() {
  const auto now = std::chrono::steady_clock::now();
  std::vector<std::pair<protocol::net::SessionId, std::size_t>> stuck;
  for (auto& [id, s] : sessions_) {
    const std::size_t unsent = server_.queued_bytes(id);
    if (unsent == 0) {
      s.unsent_since.reset();
    } else if (!s.unsent_since) {
      s.unsent_since = now;
    } else if (now - *s.unsent_since >= options_.stall_timeout) {
      stuck.emplace_back(id, unsent);
    }
  }
  std::vector<protocol::net::SessionId> no_proof;
  for (const auto& [id, s] : sessions_)
    if (s.key && !s.closing && now - s.accepted_at >= options_.key_timeout) no_proof.push_back(id);
  for (const auto id : no_proof)
    refuse_key(
        id, "no session key proof within " + std::to_string(options_.key_timeout.count()) + " ms");
  for (const auto& [id, unsent] : stuck) {
    ++stats_.dropped_stuck;
    server_.disconnect(id, "stuck: " + std::to_string(unsent) + " bytes unsent for " +
                               std::to_string(options_.stall_timeout.count()) + " ms");
  }
  watch_timer_.expires_after(kWatchPeriod);
  watch_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec) watch();
  });
}

void Broadcaster::close() {
  watch_timer_.cancel();
  linger_timer_.cancel();
  lingering_.clear();
  server_.close();
}

}  // namespace imc::master::net
