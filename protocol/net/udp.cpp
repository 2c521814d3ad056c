#include "protocol/net/udp.h"

#include <boost/asio/ip/multicast.hpp>
#include <boost/asio/ip/udp.hpp>

#include "protocol/net/address.h"

namespace imc::protocol::net {

namespace asio = boost::asio;
using asio::ip::udp;

struct UdpSender::Impl {
  explicit Impl(asio::io_context& io) : socket(io) {}
  udp::socket socket;
  std::vector<udp::endpoint> targets;
  std::uint64_t errors = 0;
};

UdpSender::UdpSender(asio::io_context& io) : impl_(std::make_shared<Impl>(io)) {}

UdpSender::~UdpSender() {
  boost::system::error_code ignored;
  impl_->socket.close(ignored);
}

base::Status UdpSender::open(const std::vector<UdpTarget>& targets,
                             const UdpSenderOptions& options) {
  auto fail = [](std::string why) {
    return base::Error{base::ErrorKind::io, "udp sender", {}, std::move(why)};
  };
  if (targets.empty()) return fail("no targets");
  std::vector<udp::endpoint> endpoints;
  for (const auto& t : targets) {
    auto ip = parse_address(t.address);
    if (!ip) return std::move(ip).error().within("udp sender");
    if (!endpoints.empty() && endpoints.front().protocol() != udp::endpoint(*ip, t.port).protocol())
      return fail("targets mix IPv4 and IPv6");
    endpoints.emplace_back(*ip, t.port);
  }
  boost::system::error_code ec;
  impl_->socket.open(endpoints.front().protocol(), ec);
  if (ec) return fail("open: " + ec.message());
  for (const auto& e : endpoints) {
    if (!e.address().is_multicast()) continue;
    impl_->socket.set_option(asio::ip::multicast::hops(options.multicast_ttl), ec);
    if (!ec)
      impl_->socket.set_option(asio::ip::multicast::enable_loopback(options.multicast_loopback),
                               ec);
    if (ec) return fail("multicast options: " + ec.message());
    if (!options.multicast_interface.empty()) {
      auto iface = parse_address(options.multicast_interface);
      if (!iface) return std::move(iface).error().within("udp sender: multicast interface");
      if (!iface->is_v4() || !e.address().is_v4()) return fail("a multicast interface needs IPv4");
      impl_->socket.set_option(asio::ip::multicast::outbound_interface(iface->to_v4()), ec);
      if (ec) return fail("multicast interface: " + ec.message());
    }
    break;
  }
  impl_->targets = std::move(endpoints);
  return base::Ok{};
}

bool UdpSender::send(const SharedBytes& bytes) {
  if (!bytes || !impl_->socket.is_open() || bytes->size() > kMaxDatagramBytes) return false;
  for (const auto& target : impl_->targets) {
    impl_->socket.async_send_to(asio::buffer(bytes->data(), bytes->size()), target,
                                [impl = impl_, bytes](boost::system::error_code ec, std::size_t) {
                                  if (ec && ec != asio::error::operation_aborted) ++impl->errors;
                                });
  }
  return true;
}

std::uint64_t UdpSender::send_errors() const {
  return impl_->errors;
}

struct UdpReceiver::Impl : std::enable_shared_from_this<UdpReceiver::Impl> {
  Impl(asio::io_context& io, Handler h)
      : socket(io), handler(std::move(h)), buffer(kMaxDatagramBytes) {}
  void receive() {
    socket.async_receive_from(
        asio::buffer(buffer), sender,
        [self = shared_from_this()](boost::system::error_code ec, std::size_t n) {
          if (!self->open) return;
          if (!ec && self->handler)
            self->handler(std::span<const std::uint8_t>(self->buffer.data(), n),
                          endpoint_text(self->sender.address(), self->sender.port()));
          if (ec == asio::error::operation_aborted || !self->open) return;
          self->receive();  // also after an error such as ICMP refusal
        });
  }
  udp::socket socket;
  Handler handler;
  std::vector<std::uint8_t> buffer;
  udp::endpoint sender;
  bool open = false;
};

UdpReceiver::UdpReceiver(asio::io_context& io, Handler handler)
    : impl_(std::make_shared<Impl>(io, std::move(handler))) {}

UdpReceiver::~UdpReceiver() {
  close();
}

base::Status UdpReceiver::open(const std::string& address, std::uint16_t port,
                               const std::optional<std::string>& group,
                               const std::string& interface) {
  auto refuse = [](std::string why) {
    return base::Error{base::ErrorKind::invalid_argument, "udp receiver", {}, std::move(why)};
  };
  auto ip = parse_address(address);
  if (!ip) return std::move(ip).error().within("udp receiver");
  std::optional<asio::ip::address> group_ip;
  if (group) {
    auto parsed = parse_address(*group);
    if (!parsed) return std::move(parsed).error().within("udp receiver");
    group_ip = *parsed;
    if (!group_ip->is_multicast()) return refuse("'" + *group + "' is not a multicast group");
  }
  std::optional<asio::ip::address> iface;
  if (!interface.empty()) {
    auto parsed = parse_address(interface);
    if (!parsed) return std::move(parsed).error().within("udp receiver: multicast interface");
    iface = *parsed;
    if (!iface->is_v4() || !group_ip || !group_ip->is_v4())
      return refuse("a multicast interface needs an IPv4 group and address");
  }
  const udp::endpoint endpoint(*ip, port);
  boost::system::error_code ec;
  auto fail = [&](const char* what) {
    boost::system::error_code ignored;
    impl_->socket.close(ignored);
    return base::Error{base::ErrorKind::io,
                       "udp receiver " + endpoint_text(*ip, port),
                       {},
                       std::string(what) + ": " + ec.message()};
  };
  impl_->socket.open(endpoint.protocol(), ec);
  if (ec) return fail("open");
  impl_->socket.set_option(asio::socket_base::reuse_address(true), ec);
  if (ec) return fail("reuse_address");
  impl_->socket.bind(endpoint, ec);
  if (ec) return fail("bind");
  if (group_ip) {
    if (iface)
      impl_->socket.set_option(asio::ip::multicast::join_group(group_ip->to_v4(), iface->to_v4()),
                               ec);
    else
      impl_->socket.set_option(asio::ip::multicast::join_group(*group_ip), ec);
    if (ec) return fail("join multicast group");
  }
  impl_->open = true;
  impl_->receive();
  return base::Ok{};
}

std::uint16_t UdpReceiver::port() const {
  boost::system::error_code ec;
  const auto e = impl_->socket.local_endpoint(ec);
  return ec ? 0 : e.port();
}

void UdpReceiver::close() {
  impl_->open = false;
  boost::system::error_code ignored;
  impl_->socket.close(ignored);
}

}  // namespace imc::protocol::net
