// libFuzzer target: the command log reader (record/command_log.h: the hash chain, the
// keyframes, the damage rules). Property: an ended log that reads whole is written by
// encode_command_log into a file that reads back to the same log.
#include <cstdlib>
#include <span>

#include "record/command_log.h"

using namespace imc::record;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const CommandLogRead read = read_command_log(std::span<const std::uint8_t>(data, size));
  if (!read.complete() || !read.ended) return 0;
  const CommandLogRead again = read_command_log(encode_command_log(read.log));
  if (!again.complete() || !again.ended || !(again.log == read.log)) std::abort();
  return 0;
}
