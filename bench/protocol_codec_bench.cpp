// Protocol codec throughput: ACTION commands (encode, decode, and through frames) in
// commands/s and bytes/s, and snapshot blobs of a few MB. Google Benchmark, JSON with
// --benchmark_format=json. Single-threaded; timings only, no pass/fail.
#include <benchmark/benchmark.h>

#include <xxhash.h>

#include "protocol/frame.h"
#include "protocol/snapshot_blob.h"

using namespace imc::protocol;

namespace {

Action action(std::uint64_t seq) {
  Action a;
  a.seq = seq;
  a.button = 1;
  a.position = {0.25f, 1.5f, -0.75f};
  a.rotation = {0.70710677f, 0.f, 0.70710677f, 0.f};
  a.radius = 0.1f;
  a.vertex_id = 1234;
  a.vertex_position = {0.1f, 0.2f, -0.3f};
  a.vertex_degree = 6;
  a.pre_state_hash = 0x0123456789abcdefULL;
  a.phase = DragPhase::move;
  a.drag_displacement = {0.01f, 0.02f, 0.f};
  return a;
}

void BM_ActionEncode(benchmark::State& state) {
  const Command c = action(1);
  Bytes out;
  out.reserve(256);
  for (auto _ : state) {
    out.clear();
    encode_into(c, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(out.size()));
}
BENCHMARK(BM_ActionEncode);

void BM_ActionDecode(benchmark::State& state) {
  const Bytes bytes = encode(action(1));
  const Limits limits;
  for (auto _ : state) {
    imc::base::Result<Command> r = decode(bytes, limits);
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(bytes.size()));
}
BENCHMARK(BM_ActionDecode);

// A stream of 1000 framed ACTIONs, fed in 1400-byte chunks (one TCP segment each).
void BM_ActionStreamDecode(benchmark::State& state) {
  Bytes stream;
  for (std::uint64_t i = 0; i < 1000; ++i) encode_frame_into(encode(action(i)), {}, stream);
  const Limits limits;
  for (auto _ : state) {
    FrameDecoder dec(limits);
    std::size_t n = 0;
    for (std::size_t at = 0; at < stream.size(); at += 1400) {
      dec.feed({stream.data() + at, std::min<std::size_t>(1400, stream.size() - at)});
      while (auto f = dec.next()) n += decode_command(f->value(), limits, Peer::server).ok();
    }
    benchmark::DoNotOptimize(n);
  }
  state.SetItemsProcessed(state.iterations() * 1000);
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(stream.size()));
}
BENCHMARK(BM_ActionStreamDecode);

Bytes scene_like(std::size_t n) {  // float-heavy, like a serialised mesh
  Bytes raw;
  raw.reserve(n);
  std::uint32_t x = 1;
  while (raw.size() < n) {
    x = x * 1664525u + 1013904223u;
    const float f = static_cast<float>(x >> 16) / 65536.0f;
    std::uint32_t bits;
    static_assert(sizeof bits == sizeof f);
    __builtin_memcpy(&bits, &f, 4);
    for (int i = 0; i < 4; ++i) raw.push_back(static_cast<std::uint8_t>(bits >> (8 * i)));
  }
  return raw;
}

void BM_SnapshotEncode(benchmark::State& state) {
  SnapshotContents s{1, 2, scene_like(static_cast<std::size_t>(state.range(0)) << 20)};
  std::size_t blob = 0;
  for (auto _ : state) {
    Bytes b = encode_snapshot(s, static_cast<int>(state.range(1)));
    blob = b.size();
    benchmark::DoNotOptimize(b.data());
  }
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(s.raw.size()));
  state.counters["blob_bytes"] = static_cast<double>(blob);
}
// Args: MiB of state, zlib level.
BENCHMARK(BM_SnapshotEncode)->Args({4, 1})->Args({4, 6})->Unit(benchmark::kMillisecond);

void BM_SnapshotDecode(benchmark::State& state) {
  SnapshotContents s{1, 0, scene_like(static_cast<std::size_t>(state.range(0)) << 20)};
  s.state_hash = XXH3_64bits(s.raw.data(), s.raw.size());
  const Bytes blob = encode_snapshot(s);
  const SnapshotHasher hasher = [](std::span<const std::uint8_t> raw) {
    return XXH3_64bits(raw.data(), raw.size());
  };
  for (auto _ : state) {
    imc::base::Result<SnapshotContents> r = decode_snapshot(blob, Limits{}, hasher);
    benchmark::DoNotOptimize(r);
  }
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(s.raw.size()));
}
BENCHMARK(BM_SnapshotDecode)->Arg(4)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
