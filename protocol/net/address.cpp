#include "protocol/net/address.h"

namespace imc::protocol::net {

// Strings are built by append: gcc 12 warns (-Wrestrict, a false positive) on some
// "literal" + std::string expressions at -O3.

base::Result<boost::asio::ip::address> parse_address(const std::string& host) {
  if (host == "localhost")
    return boost::asio::ip::address(boost::asio::ip::make_address_v4("127.0.0.1"));
  boost::system::error_code ec;
  auto address = boost::asio::ip::make_address(host, ec);
  if (ec) {
    std::string why = "bad address '";
    why.append(host).append("': ").append(ec.message());
    return base::Error{base::ErrorKind::invalid_argument, {}, {}, std::move(why)};
  }
  return address;
}

std::string endpoint_text(const boost::asio::ip::address& address, std::uint16_t port) {
  std::string text;
  if (address.is_v6())
    text.append("[").append(address.to_string()).append("]");
  else
    text.append(address.to_string());
  text.append(":").append(std::to_string(port));
  return text;
}

}  // namespace imc::protocol::net
