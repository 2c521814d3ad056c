// imc-tracksim's servers, run to their end on the calling thread: a motion (script or
// recording) answered by time to any number of clients, or a capture's replies in
// lockstep (capture_server.h). Each listens, reports its port (on_listening: the
// program prints the line scripts wait on), and runs until SIGINT/SIGTERM or
// exit_after_s, then logs its counters. One io_context, on the caller's thread. Not on
// the replicated path.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "base/error.h"
#include "protocol/net/udp.h"
#include "tracksim/dtrack_stream.h"
#include "tracksim/motion.h"

namespace imc::tracksim::net {

struct ServeOptions {
  std::string bind = "127.0.0.1";
  std::uint16_t port = 0;     // 0: a free port
  double exit_after_s = 0.0;  // 0: until SIGINT/SIGTERM
  // Called once listening, before the first request is served.
  std::function<void(const std::string& bind, std::uint16_t port)> on_listening;
};

// Serves `motion` (served_motion: from the start or from the first request; the end
// logged once). `name` names it in the log ("the default script", a path). An error
// when it cannot listen.
[[nodiscard]] base::Status serve_motion(const ServeOptions& options, const Motion& motion,
                                        const std::string& name, bool from_first_request);

// Reads the capture at `capture_path` and serves its replies in lockstep; a capture
// damaged after its header serves the events before the damage (logged). Errors: the
// file, its header, its replies, or listening.
[[nodiscard]] base::Status serve_capture(const ServeOptions& options,
                                         const std::string& capture_path);

// imc-tracksim --dtrack (docs/dtrack.md): the motion as ART DTrack datagrams to a host or
// a multicast group (dtrack_sender.h), from its start; no requests, nothing answered.
struct DtrackServeOptions {
  std::string host = "127.0.0.1";  // a host or a multicast group
  std::uint16_t port = 5000;
  DtrackStreamOptions stream;
  protocol::net::UdpSenderOptions udp;
  double exit_after_s = 0.0;  // 0: until SIGINT/SIGTERM
  // Called once the socket is open, before the first datagram.
  std::function<void(const std::string& host, std::uint16_t port)> on_sending;
};

// Sends `motion` until a signal or exit_after_s, logging the motion's end once it went
// out (`the motion's end (N s) served`, as serve_motion) and the counters at the end.
// An error when the socket cannot be opened.
[[nodiscard]] base::Status serve_dtrack(const DtrackServeOptions& options, const Motion& motion,
                                        const std::string& name);

}  // namespace imc::tracksim::net
