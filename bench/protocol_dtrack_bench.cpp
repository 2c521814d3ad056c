// ART DTrack input speed: datagram parse rate (datagrams/s) of a real DTrack2 datagram
// (one Flystick, two bodies) and of imc-tracksim --dtrack's, the writer's rate, and the
// master's whole DTrack input per datagram (parse, order, map, reply line).
// Run: imc-bench-protocol_dtrack --benchmark_format=json
#include <benchmark/benchmark.h>

#include <string>

#include "master/dtrack_input.h"
#include "protocol/dtrack.h"
#include "protocol/dtrack_room.h"

using namespace imc;
using namespace imc::protocol;

namespace {

const std::string kReal =
    "fr 518169\r\nts 30331.359222\r\n6dcal 3\r\n6df2 1 1 [0 1.000 6 2][-48.603 -122.146 "
    "-389.220][0.175884 0.118374 -0.977268 0.887803 0.409816 0.209422 0.425290 -0.904455 "
    "-0.033013][5 0.00 -1.00]\r\n6d 2 [0 1.000][-475.292 -567.632 -53.704 135.5743 5.7618 "
    "-3.3069][0.993291 0.111352 0.031199 0.057393 -0.708916 0.702954 0.100393 -0.696447 "
    "-0.710551] [45 0.950][-5.026 695.186 763.716 -7.7879 -10.9331 -3.3467][0.980175 -0.032183 "
    "0.195503 0.057318 0.990587 -0.124306 -0.189662 0.133047 0.972793]\r\n3d 0\r\n";

std::string simulated(std::uint32_t fr) {
  TrackingFrame t;
  t.glasses = TrackedPose{{0.123456789, 1.7013, 0.5501}, {0.98, 0.01, 0.19, 0.02}};
  t.joystick = TrackedPose{{0.2311, 1.3127, 0.0123}, {0.9, -0.1, 0.4, 0.1}};
  t.buttons = JoystickButtons{1.0, false, true, false, false};
  return write_dtrack(tracking_to_dtrack(DtrackMapping{}, t, fr, fr / 60.0)).value();
}

void parse_bench(benchmark::State& state, const std::string& d) {
  for (auto _ : state) {
    auto r = parse_dtrack(d);
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(d.size()));
  state.counters["datagram_bytes"] = static_cast<double>(d.size());
}

void BM_DtrackParseReal(benchmark::State& state) {
  parse_bench(state, kReal);
}
BENCHMARK(BM_DtrackParseReal);

void BM_DtrackParseSimulated(benchmark::State& state) {
  parse_bench(state, simulated(1000));
}
BENCHMARK(BM_DtrackParseSimulated);

void BM_DtrackWrite(benchmark::State& state) {
  const DtrackFrame f = parse_dtrack(kReal).value().frame;
  for (auto _ : state) {
    auto w = write_dtrack(f);
    benchmark::DoNotOptimize(w);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DtrackWrite);

// The master's DTrack input per datagram: parse, frame-counter order, room mapping,
// the thesis reply line. The counters go up 0..1023 and start over: the jump back is
// taken as a DTrack restart, so one datagram in 1024 is dropped (held as the candidate).
void BM_DtrackInputFeed(benchmark::State& state) {
  std::vector<std::string> datagrams;
  for (std::uint32_t i = 0; i < 1024; ++i) datagrams.push_back(simulated(i));
  master::DtrackInput input(master::DtrackInputOptions{});
  std::uint64_t n = 0;
  for (auto _ : state) {
    auto fed = input.feed(datagrams[n++ % 1024]);
    benchmark::DoNotOptimize(fed);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DtrackInputFeed);

}  // namespace

BENCHMARK_MAIN();
