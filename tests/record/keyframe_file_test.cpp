// Keyframe files of a session folder: round trip and the errors of a damaged file.
#include <doctest/doctest.h>

#include "protocol/bytes.h"
#include "record/keyframe_file.h"

using namespace imc::record;

TEST_CASE("keyframe file: round trip, name, damage named by chunk and offset") {
  const Keyframe k{1234, 0xabcdef0123456789ull, Bytes(5000, 9)};
  const Bytes file = encode_keyframe_file(k);
  auto back = read_keyframe_file(file);
  REQUIRE(back.ok());
  CHECK(back.value() == k);
  CHECK(keyframe_file_name(1234) == "keyframe-000000001234.snap");

  Bytes cut = file;
  cut.resize(cut.size() - 3);  // into the END. chunk (16 bytes of payload, stored compressed)
  auto torn = read_keyframe_file(cut);
  REQUIRE_FALSE(torn.ok());
  const std::size_t second = kFileHeaderBytes + kChunkHeaderBytes +
                             imc::protocol::load_u32(file.data() + kFileHeaderBytes + 8);
  CHECK(torn.error().message().rfind(
            "keyframe chunk 1 at offset " + std::to_string(second) + ": truncated body: ", 0) == 0);
  Bytes empty_tail(file.begin(), file.begin() + static_cast<std::ptrdiff_t>(second));
  auto no_end = read_keyframe_file(empty_tail);
  REQUIRE_FALSE(no_end.ok());
  CHECK(no_end.error().message() ==
        "keyframe chunk 1 at offset " + std::to_string(second) +
            ": truncated header: need 24 bytes for chunk header, 0 left");
}
