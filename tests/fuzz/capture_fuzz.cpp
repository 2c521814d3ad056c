// libFuzzer target: the capture reader (record/capture.h). Property: what a complete read
// returns is written by encode_capture into a file that reads back to the same capture.
#include <cstdlib>
#include <span>

#include "record/capture.h"

using namespace imc::record;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const CaptureRead read = read_capture(std::span<const std::uint8_t>(data, size));
  if (!read.complete()) return 0;
  const CaptureRead again = read_capture(encode_capture(read.capture));
  if (!again.complete() || !(again.capture == read.capture)) std::abort();
  return 0;
}
