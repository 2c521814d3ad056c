// Numeric IP addresses for the transport ("127.0.0.1", "::1", "239.0.0.1", and the
// name "localhost"). No DNS: a room's addresses are numeric in its configuration.
// Pure; not on the replicated path.
#pragma once

#include <boost/asio/ip/address.hpp>

#include <cstdint>
#include <optional>
#include <string>

namespace imc::protocol::net {

// The address, or nullopt with `error` set to "bad address 'x': <reason>".
std::optional<boost::asio::ip::address> parse_address(const std::string& host, std::string& error);

// "host:port" for logs and error messages.
std::string endpoint_text(const boost::asio::ip::address& address, std::uint16_t port);

}  // namespace imc::protocol::net
