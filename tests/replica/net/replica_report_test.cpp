// What imc-replica prints at exit: the final line every instance prints alike, and the
// --json object the end-to-end scripts read field by field.
#include <doctest/doctest.h>

#include "replica/net/replica_link.h"

using namespace imc::replica::net;

TEST_CASE("replica report: the final line and the JSON counters") {
  ReplicaLinkResult r;
  r.seq = 1832;
  r.hash = 0x00ab0000000000cdull;
  r.counters.applied = 1830;
  r.counters.rejected = 2;
  r.counters.resyncs = 1;
  r.counters.snapshot_failures = 0;
  r.counters.discarded = 7;
  r.counters.stream_errors = 3;
  r.connections = 2;
  r.corrupted = true;
  r.sync_accepted = 400;
  r.sync_rejected = 5;
  r.stop_reason = "SERVER_SHUTDOWN";
  CHECK(final_line(r) == "final seq=1832 hash=0x00ab0000000000cd");
  CHECK(json_report(r, "front", "left") ==
        "{\"seq\":1832,\"hash\":\"0x00ab0000000000cd\",\"screen\":\"front\",\"eye\":\"left\","
        "\"applied\":1830,\"rejected\":2,\"resyncs\":1,\"snapshot_failures\":0,\"discarded\":7,"
        "\"stream_errors\":3,\"connections\":2,\"corrupted\":true,\"sync_accepted\":400,"
        "\"sync_rejected\":5,\"stop_reason\":\"SERVER_SHUTDOWN\"}");
  const ReplicaLinkResult empty;
  CHECK(final_line(empty) == "final seq=0 hash=0x0000000000000000");
  CHECK(json_report(empty, "floor", "right").find("\"corrupted\":false,") != std::string::npos);
}
