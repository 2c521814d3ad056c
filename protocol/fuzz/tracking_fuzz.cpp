// libFuzzer target: the ASCII tracking protocol (protocol/tracking.h, DESIGN.md §6).
// The input is a byte stream split into lines by LineReader; every line goes through
// parse_reply and parse_request. Property: a reply that parses is written back by
// write_reply into a line that parses again.
#include <cstdlib>
#include <string>

#include "protocol/tracking.h"

using namespace imc::protocol;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t chunk = 1 + data[0] % 13;
  const std::string_view in(reinterpret_cast<const char*>(data) + 1, size - 1);
  LineReader reader(4096);
  std::string line;
  for (std::size_t at = 0; at < in.size(); at += chunk) {
    reader.feed(in.substr(at, chunk));
    while (reader.next(line) == LineReader::Status::line) {
      (void)parse_request(line);
      imc::base::Result<TrackingFrame> reply = parse_reply(line);
      if (!reply.ok()) continue;
      imc::base::Result<std::string> written = write_reply(reply.value());
      if (!written.ok()) std::abort();
      if (!parse_reply(written.value()).ok()) std::abort();
    }
  }
  return 0;
}
