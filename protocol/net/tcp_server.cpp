#include "protocol/net/tcp_server.h"

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/write.hpp>

#include <deque>
#include <map>
#include <vector>

#include "protocol/net/address.h"

namespace imc::protocol::net {

namespace asio = boost::asio;
using asio::ip::tcp;

namespace {

class Session;

}  // namespace

struct TcpServer::Core : std::enable_shared_from_this<TcpServer::Core> {
  Core(asio::io_context& io, ServerOptions o, ServerHandlers h)
      : io(io), acceptor(io), retry_timer(io), options(std::move(o)), handlers(std::move(h)) {}

  void accept();
  void drop(SessionId id, const std::string& reason, bool notify);

  asio::io_context& io;
  tcp::acceptor acceptor;
  asio::steady_timer retry_timer;  // after an accept error (e.g. out of descriptors)
  ServerOptions options;
  ServerHandlers handlers;
  std::map<SessionId, std::shared_ptr<Session>> sessions;
  SessionId next_id = 1;
  std::uint64_t rejected = 0;
  bool open = false;
};

namespace {

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(SessionId id, tcp::socket socket, std::weak_ptr<TcpServer::Core> core, std::size_t chunk,
          std::size_t limit)
      : id_(id),
        socket_(std::move(socket)),
        core_(std::move(core)),
        buffer_(chunk),
        limit_(limit) {}

  void start() { read(); }

  // Queues or refuses; a refusal past the limit closes the session (reported by the core).
  enum class Queued { yes, closed, over_limit };
  Queued queue(const SharedBytes& bytes) {
    if (closed_) return Queued::closed;
    if (queued_bytes_ + bytes->size() > limit_) return Queued::over_limit;
    queued_bytes_ += bytes->size();
    queue_.push_back(bytes);
    if (!writing_) write();
    return Queued::yes;
  }

  void close() {
    if (closed_) return;
    closed_ = true;
    boost::system::error_code ignored;
    socket_.shutdown(tcp::socket::shutdown_both, ignored);
    socket_.close(ignored);
    // The queue stays until the aborted write's handler has run: the buffer in flight
    // must outlive the operation.
  }

  std::size_t queued_bytes() const { return queued_bytes_; }

 private:
  void read() {
    socket_.async_read_some(asio::buffer(buffer_), [self = shared_from_this()](
                                                       boost::system::error_code ec,
                                                       std::size_t n) {
      if (self->closed_) return;
      auto core = self->core_.lock();
      if (!core) return;
      if (ec) {
        core->drop(
            self->id_,
            ec == asio::error::eof ? "peer closed the connection" : "read error: " + ec.message(),
            true);
        return;
      }
      if (core->handlers.on_data)
        core->handlers.on_data(self->id_, std::span<const std::uint8_t>(self->buffer_.data(), n));
      if (!self->closed_) self->read();
    });
  }

  void write() {
    writing_ = true;
    const SharedBytes& front = queue_.front();
    asio::async_write(socket_, asio::buffer(front->data(), front->size()),
                      [self = shared_from_this()](boost::system::error_code ec, std::size_t) {
                        self->writing_ = false;
                        if (self->closed_) return;
                        auto core = self->core_.lock();
                        if (!core) return;
                        if (ec) {
                          core->drop(self->id_, "write error: " + ec.message(), true);
                          return;
                        }
                        self->queued_bytes_ -= self->queue_.front()->size();
                        self->queue_.pop_front();
                        if (!self->queue_.empty()) self->write();
                      });
  }

  SessionId id_;
  tcp::socket socket_;
  std::weak_ptr<TcpServer::Core> core_;
  std::vector<std::uint8_t> buffer_;
  std::size_t limit_;
  std::deque<SharedBytes> queue_;
  std::size_t queued_bytes_ = 0;
  bool writing_ = false;
  bool closed_ = false;
};

}  // namespace

void TcpServer::Core::accept() {
  acceptor.async_accept(
      [self = shared_from_this()](boost::system::error_code ec, tcp::socket socket) {
        if (!self->open) return;
        if (ec) {
          if (ec == asio::error::operation_aborted) return;
          // E.g. too many open files: keep serving the sessions we have, try again shortly
          // (at once would spin while the condition lasts).
          self->retry_timer.expires_after(std::chrono::milliseconds(100));
          self->retry_timer.async_wait([self](boost::system::error_code timer_ec) {
            if (!timer_ec && self->open) self->accept();
          });
          return;
        }
        if (self->sessions.size() >= self->options.max_sessions) {
          ++self->rejected;
          boost::system::error_code ignored;
          socket.close(ignored);
          self->accept();
          return;
        }
        boost::system::error_code ignored;
        if (self->options.no_delay) socket.set_option(tcp::no_delay(true), ignored);
        if (self->options.send_buffer_bytes > 0)
          socket.set_option(asio::socket_base::send_buffer_size(self->options.send_buffer_bytes),
                            ignored);
        const auto remote = socket.remote_endpoint(ignored);
        const SessionId id = self->next_id++;
        auto session = std::make_shared<Session>(
            id, std::move(socket), self, std::max<std::size_t>(1, self->options.read_chunk_bytes),
            self->options.write_queue_limit_bytes);
        self->sessions.emplace(id, session);
        if (self->handlers.on_accept)
          self->handlers.on_accept(id, endpoint_text(remote.address(), remote.port()));
        if (self->sessions.count(id)) session->start();  // on_accept may have disconnected it
        self->accept();
      });
}

void TcpServer::Core::drop(SessionId id, const std::string& reason, bool notify) {
  auto it = sessions.find(id);
  if (it == sessions.end()) return;
  auto session = it->second;
  sessions.erase(it);
  session->close();
  if (notify && handlers.on_disconnect) handlers.on_disconnect(id, reason);
}

TcpServer::TcpServer(asio::io_context& io, ServerOptions options, ServerHandlers handlers)
    : core_(std::make_shared<Core>(io, std::move(options), std::move(handlers))) {}

TcpServer::~TcpServer() {
  core_->open = false;
  core_->retry_timer.cancel();
  boost::system::error_code ignored;
  core_->acceptor.close(ignored);
  for (auto& [id, session] : core_->sessions) session->close();
  core_->sessions.clear();
}

base::Status TcpServer::listen(const std::string& address, std::uint16_t port) {
  auto ip = parse_address(address);
  if (!ip) return std::move(ip).error().within("listen");
  const tcp::endpoint endpoint(*ip, port);
  auto fail = [&](const boost::system::error_code& ec) {
    boost::system::error_code ignored;
    core_->acceptor.close(ignored);
    return base::Error{base::ErrorKind::io, "listen " + endpoint_text(*ip, port), {}, ec.message()};
  };
  boost::system::error_code ec;
  core_->acceptor.open(endpoint.protocol(), ec);
  if (ec) return fail(ec);
  core_->acceptor.set_option(tcp::acceptor::reuse_address(true), ec);
  if (ec) return fail(ec);
  core_->acceptor.bind(endpoint, ec);
  if (ec) return fail(ec);
  core_->acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) return fail(ec);
  core_->open = true;
  core_->accept();
  return base::Ok{};
}

std::uint16_t TcpServer::port() const {
  boost::system::error_code ec;
  const auto endpoint = core_->acceptor.local_endpoint(ec);
  return ec ? 0 : endpoint.port();
}

bool TcpServer::send(SessionId id, const SharedBytes& bytes) {
  auto it = core_->sessions.find(id);
  if (it == core_->sessions.end() || !bytes) return false;
  auto& session = *it->second;
  const std::size_t queued = session.queued_bytes();
  switch (session.queue(bytes)) {
    case Session::Queued::yes:
      return true;
    case Session::Queued::closed:
      return false;
    case Session::Queued::over_limit:
      core_->drop(id,
                  "write queue limit: " + std::to_string(queued) + " bytes queued + " +
                      std::to_string(bytes->size()) + " would exceed " +
                      std::to_string(core_->options.write_queue_limit_bytes),
                  true);
      return false;
  }
  return false;
}

std::size_t TcpServer::broadcast(const SharedBytes& bytes) {
  std::vector<SessionId> ids;
  ids.reserve(core_->sessions.size());
  for (const auto& entry : core_->sessions) ids.push_back(entry.first);
  std::size_t accepted = 0;
  for (SessionId id : ids) accepted += send(id, bytes) ? 1 : 0;
  return accepted;
}

void TcpServer::disconnect(SessionId id, const std::string& reason) {
  core_->drop(id, reason, true);
}

void TcpServer::close() {
  core_->open = false;
  core_->retry_timer.cancel();
  boost::system::error_code ignored;
  core_->acceptor.close(ignored);
  std::vector<SessionId> ids;
  for (const auto& entry : core_->sessions) ids.push_back(entry.first);
  for (SessionId id : ids) core_->drop(id, "server closed", true);
}

std::size_t TcpServer::session_count() const {
  return core_->sessions.size();
}

std::size_t TcpServer::queued_bytes(SessionId id) const {
  auto it = core_->sessions.find(id);
  return it == core_->sessions.end() ? 0 : it->second->queued_bytes();
}

std::uint64_t TcpServer::rejected_connections() const {
  return core_->rejected;
}

}  // namespace imc::protocol::net
