// libFuzzer target: ART DTrack's ASCII datagrams (protocol/dtrack.h, docs/wire/dtrack.md).
// The input is one datagram. Properties: parse_dtrack never fails but for size, every
// skipped line has a message; a parsed frame (its ignored kinds aside) is written back
// by write_dtrack into a datagram that parses to the same frame without skipped lines;
// and its mapping onto the room gives a tracking frame the thesis writer accepts.
#include <cstdlib>
#include <string>

#include "protocol/dtrack.h"
#include "protocol/dtrack_room.h"
#include "protocol/tracking.h"

using namespace imc::protocol;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view in(reinterpret_cast<const char*>(data), size);
  imc::base::Result<DtrackDatagram> parsed = parse_dtrack(in);
  if (!parsed.ok()) {
    if (size <= DtrackLimits{}.max_datagram_bytes) std::abort();
    return 0;
  }
  for (const auto& e : parsed->skipped_lines)
    if (e.message().empty() || !e.where().offset() || *e.where().offset() > size) std::abort();
  DtrackFrame f = parsed->frame;
  f.ignored.clear();
  imc::base::Result<std::string> written = write_dtrack(f);
  if (!written.ok()) std::abort();
  imc::base::Result<DtrackDatagram> again = parse_dtrack(written.value());
  if (!again.ok() || !again->skipped_lines.empty() || !(again->frame == f)) std::abort();
  DtrackMapping mapping;
  mapping.rotation = {1, 0, 0, 0, 0, 1, 0, -1, 0};
  mapping.cursor_axis = 1;
  const TrackingFrame t = dtrack_to_tracking(mapping, f);
  if (!write_reply(t).ok()) std::abort();
  return 0;
}
