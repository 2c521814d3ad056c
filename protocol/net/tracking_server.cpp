#include "protocol/net/tracking_server.h"

#include <spdlog/spdlog.h>

namespace imc::protocol::net {

namespace {
constexpr std::size_t kMaxRequestLine = 64;
}

TrackingServer::TrackingServer(boost::asio::io_context& io, const Clock& clock, FrameSource source,
                               ServerOptions options)
    : clock_(clock),
      source_(std::move(source)),
      server_(io, options,
              ServerHandlers{
                  [this](SessionId id, const std::string& peer) {
                    ++stats_.sessions;
                    readers_.emplace(id, LineReader(kMaxRequestLine));
                    spdlog::info("tracking: session {} from {}", id, peer);
                  },
                  [this](SessionId id, std::span<const std::uint8_t> bytes) { on_data(id, bytes); },
                  [this](SessionId id, const std::string& reason) {
                    readers_.erase(id);
                    spdlog::info("tracking: session {} closed: {}", id, reason);
                  }}) {}

base::Status TrackingServer::start(const std::string& address, std::uint16_t port) {
  start_ = clock_.now();
  return server_.listen(address, port);
}

void TrackingServer::on_data(SessionId id, std::span<const std::uint8_t> bytes) {
  auto it = readers_.find(id);
  if (it == readers_.end()) return;
  it->second.feed(as_text(bytes));
  std::string line;
  for (;;) {
    // Look the reader up again: answering may disconnect the session (queue limit).
    it = readers_.find(id);
    if (it == readers_.end()) return;
    const auto status = it->second.next(line);
    if (status == LineReader::Status::none) return;
    if (status == LineReader::Status::overlong) {
      ++stats_.bad_requests;
      spdlog::warn("tracking: session {}: {}", id, line);
      continue;
    }
    answer(id, line);
  }
}

void TrackingServer::answer(SessionId id, const std::string& line) {
  const auto request = parse_request(line);
  if (!request.ok()) {
    ++stats_.bad_requests;
    spdlog::warn("tracking: session {}: {}", id, request.error().message());
    return;
  }
  ++stats_.requests;
  SimSample sample = source_(seconds_between(start_, clock_.now()));
  if (sample.skip_reply) {
    ++stats_.skipped;
    return;
  }
  sample.frame.id = request->id;
  auto reply = write_reply(sample.frame);
  if (!reply.ok()) {
    spdlog::error("tracking: cannot write the reply: {}", reply.error().message());
    return;
  }
  if (server_.send(id, make_shared_bytes(reply.value()))) ++stats_.replies;
}

}  // namespace imc::protocol::net
