#include "protocol/handshake.h"

#include "protocol/bytes.h"

namespace imc::protocol {

using base::ErrorKind;
namespace {

base::Status check_peer(const char* context, std::uint32_t application_id, std::uint16_t version,
                        const std::string& build_id, const HandshakePolicy& self) {
  if (application_id != self.application_id) {
    return base::Error{
        ErrorKind::bad_value, context, {}, "application_id", hex64(self.application_id),
        hex64(application_id)};
  }
  if (version != self.protocol_version) {
    return base::Error{ErrorKind::bad_version,
                       context,
                       {},
                       "protocol version",
                       std::to_string(self.protocol_version),
                       std::to_string(version)};
  }
  if (self.require_same_build && build_id != self.build_id) {
    return base::Error{ErrorKind::bad_value, context, {}, "build_id", "'" + self.build_id + "'",
                       "'" + build_id + "'"};
  }
  return base::Ok{};
}

}  // namespace

Hello make_hello(const HandshakePolicy& self) {
  return Hello{self.application_id, self.protocol_version, self.build_id};
}

base::Status check_hello(const Hello& h, const HandshakePolicy& server) {
  return check_peer("HELLO", h.application_id, h.protocol_version, h.build_id, server);
}

std::variant<Welcome, Reject> answer_hello(const Hello& hello, const HandshakePolicy& server,
                                           std::uint32_t client_id) {
  base::Status s = check_hello(hello, server);
  if (!s.ok()) return Reject{server.protocol_version, s.error().message()};
  return Welcome{server.application_id, server.protocol_version, server.build_id, client_id};
}

base::Status check_welcome(const Welcome& w, const HandshakePolicy& client) {
  return check_peer("WELCOME", w.application_id, w.protocol_version, w.build_id, client);
}

}  // namespace imc::protocol
