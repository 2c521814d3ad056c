// UDP datagrams for the view-only sync buffer: a sender to a multicast group or a
// list of unicast targets, and a receiver (optionally joined to a multicast group)
// that hands each datagram to a callback. Lossy by design; nothing is retried.
// Threading: not thread-safe; create, call and destroy on the io_context's thread.
// Not on the replicated path.
#pragma once

#include <boost/asio/io_context.hpp>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "base/error.h"
#include "protocol/net/shared_bytes.h"

namespace imc::protocol::net {

inline constexpr std::size_t kMaxDatagramBytes = 65507;  // IPv4 UDP payload

struct UdpTarget {
  std::string address;  // numeric; a multicast group (224.0.0.0/4, ff00::/8) or a host
  std::uint16_t port = 0;
};

struct UdpSenderOptions {
  int multicast_ttl = 1;            // stay on the room's LAN
  bool multicast_loopback = true;   // local simulations receive their own datagrams
  std::string multicast_interface;  // IPv4 address of the outgoing interface; "": the OS's choice
};

class UdpSender {
 public:
  explicit UdpSender(boost::asio::io_context& io);
  ~UdpSender();
  UdpSender(const UdpSender&) = delete;
  UdpSender& operator=(const UdpSender&) = delete;

  base::Status open(const std::vector<UdpTarget>& targets, const UdpSenderOptions& options = {});
  // Sends one datagram to every target (asynchronously; `bytes` is kept alive until
  // sent). False when not open or larger than kMaxDatagramBytes.
  bool send(const SharedBytes& bytes);
  std::uint64_t send_errors() const;

  struct Impl;

 private:
  std::shared_ptr<Impl> impl_;
};

class UdpReceiver {
 public:
  using Handler =
      std::function<void(std::span<const std::uint8_t> datagram, const std::string& sender)>;

  UdpReceiver(boost::asio::io_context& io, Handler handler);
  ~UdpReceiver();
  UdpReceiver(const UdpReceiver&) = delete;
  UdpReceiver& operator=(const UdpReceiver&) = delete;

  // Binds address:port (port 0: a free port) and, when `group` is given (a multicast
  // address), joins it on `interface` (an IPv4 address; "": the OS's choice); bind
  // "0.0.0.0" or the group itself to receive the group's datagrams.
  base::Status open(const std::string& address, std::uint16_t port,
                    const std::optional<std::string>& group = std::nullopt,
                    const std::string& interface = "");
  std::uint16_t port() const;
  void close();

  struct Impl;

 private:
  std::shared_ptr<Impl> impl_;
};

}  // namespace imc::protocol::net
