// The connection handshake (thesis §3.6.2.3): the client opens with HELLO (application
// id, protocol version, build id); the server answers WELCOME or REJECT with a reason
// both sides log, and only identical applications speaking this protocol version are
// admitted. Pure functions over the SESSION command structs. Not replicated.
#pragma once

#include <cstdint>
#include <string>
#include <variant>

#include "base/error.h"
#include "protocol/command.h"

namespace imc::protocol {

inline constexpr std::uint32_t kApplicationId = 0x494d4331;  // "IMC1"
inline constexpr std::uint16_t kProtocolVersion = 4;  // 2: UNDO, REDO, SET_UNDO_LIMITS; 3: OBJECT;
// 4: LOAD_MESH formats ply_object and ply_room, PIPE_EDIT

struct HandshakePolicy {
  std::uint32_t application_id = kApplicationId;
  std::uint16_t protocol_version = kProtocolVersion;
  std::string build_id;             // this program's build (version + compiler)
  bool require_same_build = false;  // also refuse other builds of the same version
};

[[nodiscard]] Hello make_hello(const HandshakePolicy& self);
// Why `hello` is refused, or Ok. The message of the error is the REJECT reason.
[[nodiscard]] base::Status check_hello(const Hello& hello, const HandshakePolicy& server);
// WELCOME (carrying `client_id`) or REJECT for a client's HELLO.
[[nodiscard]] std::variant<Welcome, Reject> answer_hello(const Hello& hello,
                                                         const HandshakePolicy& server,
                                                         std::uint32_t client_id);
// The client's check of the server's WELCOME (the same rules, the other way round).
[[nodiscard]] base::Status check_welcome(const Welcome& welcome, const HandshakePolicy& client);

}  // namespace imc::protocol
