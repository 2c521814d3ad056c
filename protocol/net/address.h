// Numeric IP addresses for the transport ("127.0.0.1", "::1", "239.0.0.1", and the
// name "localhost"). No DNS: a room's addresses are numeric in its configuration.
// Pure; not on the replicated path.
#pragma once

#include <boost/asio/ip/address.hpp>

#include <cstdint>
#include <string>

#include "base/error.h"

namespace imc::protocol::net {

// The address, or an error reading "bad address 'x': <reason>".
base::Result<boost::asio::ip::address> parse_address(const std::string& host);

// "host:port" for logs and error messages.
std::string endpoint_text(const boost::asio::ip::address& address, std::uint16_t port);

}  // namespace imc::protocol::net
