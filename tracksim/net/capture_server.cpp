#include "tracksim/net/capture_server.h"

#include <spdlog/spdlog.h>

#include "protocol/net/shared_bytes.h"
#include "protocol/net/tracking_server.h"

namespace imc::tracksim::net {

namespace {
constexpr std::size_t kMaxRequestLine = 64;
}

CaptureServer::CaptureServer(boost::asio::io_context& io,
                             std::vector<record::LockstepReply> replies)
    : replies_(std::move(replies)),
      server_(io, protocol::net::tracking_server_options(),
              protocol::net::ServerHandlers{
                  [this](protocol::net::SessionId id, const std::string& peer) {
                    ++stats_.sessions;
                    readers_.emplace(id, protocol::LineReader(kMaxRequestLine));
                    spdlog::info("tracking: session {} from {} (capture playback)", id, peer);
                  },
                  [this](protocol::net::SessionId id, std::span<const std::uint8_t> bytes) {
                    on_data(id, bytes);
                  },
                  [this](protocol::net::SessionId id, const std::string& reason) {
                    readers_.erase(id);
                    spdlog::info("tracking: session {} closed: {}", id, reason);
                  }}) {}

base::Status CaptureServer::start(const std::string& address, std::uint16_t port) {
  return server_.listen(address, port);
}

void CaptureServer::on_data(protocol::net::SessionId id, std::span<const std::uint8_t> bytes) {
  auto it = readers_.find(id);
  if (it == readers_.end()) return;
  it->second.feed(protocol::net::as_text(bytes));
  std::string line;
  for (;;) {
    it = readers_.find(id);  // answering may have closed the session
    if (it == readers_.end()) return;
    const auto status = it->second.next(line);
    if (status == protocol::LineReader::Status::none) return;
    if (status == protocol::LineReader::Status::overlong) {
      ++stats_.bad_requests;
      spdlog::warn("tracking: session {}: {}", id, line);
      continue;
    }
    answer(id, line);
  }
}

void CaptureServer::answer(protocol::net::SessionId id, const std::string& line) {
  const auto request = protocol::parse_request(line);
  if (!request.ok() || !request->id) {
    ++stats_.bad_requests;
    spdlog::warn("tracking: session {}: {}", id,
                 request.ok()
                     ? std::string("capture playback needs 'GET <tick>' (imc-master --lockstep)")
                     : request.error().message());
    return;
  }
  ++stats_.requests;
  const record::LockstepReply* r = record::lockstep_reply_at_or_after(replies_, *request->id);
  if (!r) {
    ++stats_.ended;
    server_.disconnect(id, "the capture ended after tick " +
                               std::to_string(replies_.empty() ? 0 : replies_.back().tick));
    return;
  }
  auto reply = protocol::write_reply(r->frame);
  if (!reply.ok()) {
    spdlog::error("tracking: cannot write the reply of tick {}: {}", r->tick,
                  reply.error().message());
    return;
  }
  if (server_.send(id, protocol::net::make_shared_bytes(reply.value()))) ++stats_.replies;
}

}  // namespace imc::tracksim::net
