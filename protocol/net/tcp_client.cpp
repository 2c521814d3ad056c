#include "protocol/net/tcp_client.h"

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/write.hpp>

#include <deque>
#include <vector>

#include "protocol/net/address.h"

namespace imc::protocol::net {

namespace asio = boost::asio;
using asio::ip::tcp;

// Every connection attempt gets a new generation; handlers of an older one do nothing.
struct TcpClient::Impl : std::enable_shared_from_this<TcpClient::Impl> {
  Impl(asio::io_context& io, ClientOptions o, ClientHandlers h)
      : io(io),
        socket(io),
        timer(io),
        options(std::move(o)),
        handlers(std::move(h)),
        buffer(std::max<std::size_t>(1, options.read_chunk_bytes)) {}

  void connect();
  void read(std::uint64_t gen);
  void write(std::uint64_t gen);
  void lost(const std::string& reason);
  void close_socket() {
    boost::system::error_code ignored;
    socket.shutdown(tcp::socket::shutdown_both, ignored);
    socket.close(ignored);
  }

  asio::io_context& io;
  tcp::socket socket;
  asio::steady_timer timer;
  ClientOptions options;
  ClientHandlers handlers;
  tcp::endpoint endpoint;
  std::vector<std::uint8_t> buffer;
  std::deque<SharedBytes> queue;  // the front is in flight while `writing`
  std::size_t queued_bytes = 0;
  std::uint64_t generation = 0;
  std::uint32_t attempt = 0;
  std::uint64_t connections = 0;
  bool connected = false;
  bool writing = false;
  bool running = false;
};

void TcpClient::Impl::connect() {
  const std::uint64_t gen = ++generation;
  socket = tcp::socket(io);
  // SO_RCVBUF goes on before connect(): Linux picks the window scale and the first
  // advertised window from it at the SYN (man 7 tcp). Set after the handshake, the peer
  // keeps the default buffer's window (and segments of half of it) in mind against the
  // small buffer: it overruns it, backs off its retransmissions, and then moves data
  // only by zero-window probes, one window each (a resync stalled for seconds; issue 16).
  // If open() fails here, async_connect opens again and reports the error.
  boost::system::error_code opened;
  socket.open(endpoint.protocol(), opened);
  if (!opened && options.receive_buffer_bytes > 0)
    socket.set_option(asio::socket_base::receive_buffer_size(options.receive_buffer_bytes), opened);
  socket.async_connect(endpoint, [self = shared_from_this(), gen](boost::system::error_code ec) {
    if (!self->running || gen != self->generation) return;
    if (ec) {
      self->lost("connect " + endpoint_text(self->endpoint.address(), self->endpoint.port()) +
                 ": " + ec.message());
      return;
    }
    boost::system::error_code ignored;
    if (self->options.no_delay) self->socket.set_option(tcp::no_delay(true), ignored);
    self->connected = true;
    self->attempt = 0;
    ++self->connections;
    if (self->handlers.on_connect) self->handlers.on_connect();
    if (self->running && gen == self->generation) self->read(gen);
  });
}

void TcpClient::Impl::read(std::uint64_t gen) {
  socket.async_read_some(asio::buffer(buffer), [self = shared_from_this(), gen](
                                                   boost::system::error_code ec, std::size_t n) {
    if (!self->running || gen != self->generation) return;
    if (ec) {
      self->lost(ec == asio::error::eof ? "server closed the connection"
                                        : "read error: " + ec.message());
      return;
    }
    if (self->handlers.on_data)
      self->handlers.on_data(std::span<const std::uint8_t>(self->buffer.data(), n));
    if (self->running && gen == self->generation) self->read(gen);
  });
}

void TcpClient::Impl::write(std::uint64_t gen) {
  writing = true;
  const SharedBytes front = queue.front();
  asio::async_write(
      socket, asio::buffer(front->data(), front->size()),
      [self = shared_from_this(), gen, front](boost::system::error_code ec, std::size_t) {
        if (gen != self->generation) return;  // the queue was reset with the connection
        self->writing = false;
        if (!self->running) return;
        if (ec) {
          self->lost("write error: " + ec.message());
          return;
        }
        self->queued_bytes -= front->size();
        self->queue.pop_front();
        if (!self->queue.empty()) self->write(gen);
      });
}

// A connection or an attempt ended: drop what was queued, schedule the next attempt.
void TcpClient::Impl::lost(const std::string& reason) {
  connected = false;
  writing = false;
  queue.clear();
  queued_bytes = 0;
  close_socket();
  ++generation;
  const auto delay = backoff_delay(options.backoff, attempt);
  if (attempt < UINT32_MAX) ++attempt;
  if (handlers.on_disconnect) handlers.on_disconnect(reason, delay.count());
  if (!running) return;
  const std::uint64_t gen = generation;
  timer.expires_after(delay);
  timer.async_wait([self = shared_from_this(), gen](boost::system::error_code ec) {
    if (ec || !self->running || gen != self->generation) return;
    self->connect();
  });
}

TcpClient::TcpClient(asio::io_context& io, ClientOptions options, ClientHandlers handlers)
    : impl_(std::make_shared<Impl>(io, std::move(options), std::move(handlers))) {}

TcpClient::~TcpClient() {
  impl_->running = false;
  ++impl_->generation;
  impl_->timer.cancel();
  impl_->close_socket();
}

base::Status TcpClient::start(const std::string& address, std::uint16_t port) {
  auto ip = parse_address(address);
  if (!ip) return std::move(ip).error().within("connect");
  impl_->endpoint = tcp::endpoint(*ip, port);
  impl_->running = true;
  impl_->attempt = 0;
  impl_->connect();
  return base::Ok{};
}

void TcpClient::stop() {
  if (!impl_->running) return;
  impl_->running = false;
  impl_->timer.cancel();
  const bool was_connected = impl_->connected;
  impl_->connected = false;
  impl_->queue.clear();
  impl_->queued_bytes = 0;
  impl_->writing = false;
  ++impl_->generation;
  impl_->close_socket();
  if (was_connected && impl_->handlers.on_disconnect)
    impl_->handlers.on_disconnect("client stopped", -1);
}

bool TcpClient::send(const SharedBytes& bytes) {
  Impl& c = *impl_;
  if (!c.connected || !bytes) return false;
  if (c.queued_bytes + bytes->size() > c.options.write_queue_limit_bytes) {
    c.lost("write queue limit: " + std::to_string(c.queued_bytes) + " bytes queued + " +
           std::to_string(bytes->size()) + " would exceed " +
           std::to_string(c.options.write_queue_limit_bytes));
    return false;
  }
  c.queue.push_back(bytes);
  c.queued_bytes += bytes->size();
  if (!c.writing) c.write(c.generation);
  return true;
}

bool TcpClient::is_connected() const {
  return impl_->connected;
}
std::uint32_t TcpClient::failed_attempts() const {
  return impl_->attempt;
}
std::uint64_t TcpClient::connections() const {
  return impl_->connections;
}

}  // namespace imc::protocol::net
