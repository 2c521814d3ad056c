// Durable sessions (master/net/durable_session.h): how long `imc-master --resume` takes
// to rebuild the Scene from a session folder, at ~80k / 320k faces:
//  BM_ResumeSession: a session folder as a SIGKILLed master leaves it: the write-ahead
//    log (the sphere's two commands, then N drag ACTIONs, one chunk per command as
//    wal_flush "tick" writes them, no END chunk) and a keyframe after the sphere ->
//    resume_session(): the log read and its chain checked, the keyframe read, inflated,
//    restored and its hash checked, the N drags applied with their post hashes
//    checked. Reported with the keyframe file's size. The rest of a resume (the process
//    start, the replicas' reconnect and snapshot) is BM_Resync's (master_net_bench) and
//    the replicas' reconnect backoff.
// Run with --benchmark_format=json.
#include <benchmark/benchmark.h>

#include <stdlib.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/engine_fixtures.h"
#include "master/net/durable_session.h"
#include "record/file_io.h"
#include "record/keyframe_file.h"
#include "replica/scene.h"

using namespace imc;
using imc::bench::percentile;
using imc::bench::stamp;

namespace {

// A session folder of a ~`faces` sphere (built as bench::sphere builds it) with a
// keyframe after it and `drags` drags after the keyframe.
std::uint64_t make_session(const std::string& dir, std::int64_t faces, int drags) {
  double n = 1;
  while (20.0 * n * n < static_cast<double>(faces)) n += 1;
  replica::Scene s;
  record::CommandLogWriter log("bench", s.hash());
  (void)log.add_keyframe(s.hash(), s.to_bytes());
  auto add = [&](protocol::Command c) {
    c = stamp(s, std::move(c));
    (void)log.add(c, s.hash());
    log.flush_commands();
  };
  add(protocol::SetQuality{.edge_length_m = static_cast<float>(0.3 * 1.2 / n)});
  protocol::Create c;
  c.kind = protocol::ModellerKind::blob;
  c.shape = protocol::BlobShape::sphere;
  c.centre = {0, 1.1f, -0.3f};
  c.size_m = 0.3f;
  add(c);
  const record::Bytes kf =
      record::encode_keyframe_file(record::Keyframe{s.last_seq(), s.hash(), s.to_bytes()});
  (void)record::write_file(dir + "/" + record::keyframe_file_name(s.last_seq()), kf);
  add(protocol::Action{
      .button = 1, .radius = 0.08f, .vertex_id = 0, .phase = protocol::DragPhase::begin});
  for (int i = 1; i < drags; ++i) {
    const float d = 0.002f * static_cast<float>(i % 20 < 10 ? i % 20 : 20 - i % 20);
    add(protocol::Action{.button = 1,
                         .radius = 0.08f,
                         .vertex_id = 0,
                         .phase = protocol::DragPhase::move,
                         .drag_displacement = {0, d, d}});
  }
  (void)record::write_file(dir + "/" + master::net::kWalFileName, log.take_bytes());
  return kf.size();
}

void BM_ResumeSession(benchmark::State& state) {
  char tmpl[] = "/tmp/imc-resume-bench.XXXXXX";
  const std::string dir = ::mkdtemp(tmpl);
  const std::uint64_t keyframe_bytes =
      make_session(dir, state.range(0), static_cast<int>(state.range(1)));
  std::vector<double> ms;
  std::uint64_t faces = 0, seq = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    auto r = master::net::resume_session(dir);
    const double t =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!r) {
      state.SkipWithError(r.error().message().c_str());
      break;
    }
    faces = r.value().point->scene.mesh().face_count();
    seq = r.value().point->log.last_seq();
    ms.push_back(t);
    state.SetIterationTime(t / 1e3);
  }
  std::filesystem::remove_all(dir);
  state.counters["faces"] = static_cast<double>(faces);
  state.counters["seq"] = static_cast<double>(seq);
  state.counters["p50_ms"] = percentile(ms, 0.5);
  state.counters["max_ms"] = percentile(ms, 1.0);
  state.counters["keyframe_bytes"] = static_cast<double>(keyframe_bytes);
}
// Args(faces, drags after the keyframe): 299 is the most a keyframe_commands of 300
// leaves (5 s of dragging at 50 Hz is 250); 1 shows the keyframe's share alone.
BENCHMARK(BM_ResumeSession)
    ->Args({80000, 299})
    ->Args({320000, 299})
    ->Args({80000, 1})
    ->Args({320000, 1})
    ->Iterations(5)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
